"""Limits answer 413 or 422 at once, before any trajectory or array is built."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import orjson
import pytest
from fastapi.testclient import TestClient

from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.limits import MAX_PARAMETERS
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE


@pytest.fixture
def no_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail the test if the request reaches the core."""

    def forbidden(*args: Any, **kwargs: Any) -> None:
        raise AssertionError("a rejected request reached the core")

    monkeypatch.setattr("unsteady_frames.service.compute.analysis.compile_trajectory", forbidden)
    monkeypatch.setattr("unsteady_frames.service.compute.analysis.analyze", forbidden)


@pytest.fixture(scope="module")
def small(wait_ready: Callable[[TestClient], None]) -> Iterator[TestClient]:
    """Yield an app with small limits set in code (checked by the runner, not the schema)."""
    settings = Settings(max_samples=50, max_expression_length=20, max_body_bytes=4000)
    with TestClient(create_app(settings)) as test_client:
        wait_ready(test_client)  # the warm-up is not bound by the app's limits
        yield test_client


def fields(response: Any, status: int = 422) -> list[str]:
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == "application/problem+json"
    return [item["field"] for item in response.json()["errors"]]


def test_samples_over_the_default_limit(client: TestClient, no_work: None) -> None:
    body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 100_001}}
    response = client.post("/v1/analyses", json=body)
    assert fields(response) == ["time.samples"]
    assert response.json()["errors"][0]["message"] == (
        "Input should be less than or equal to 100000 (the limit UNSTEADY_FRAMES_MAX_SAMPLES)"
    )


def test_absurd_sample_count_is_rejected_without_allocation(
    client: TestClient, no_work: None
) -> None:
    body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 10**15}}
    assert fields(client.post("/v1/analyses", json=body)) == ["time.samples"]


def test_samples_over_a_limit_set_in_code(small: TestClient, no_work: None) -> None:
    body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 51}}
    response = small.post("/v1/analyses", json=body)
    assert fields(response) == ["time.samples"]
    assert response.json()["errors"][0]["message"] == "At most 50 samples; got 51"


def test_time_values_over_the_default_limit(client: TestClient, no_work: None) -> None:
    body = {**REPORT_EXAMPLE, "time": {"values": [0.0] * 100_001}}
    response = client.post("/v1/analyses", json=body)
    assert fields(response) == ["time.values"]
    assert "UNSTEADY_FRAMES_MAX_SAMPLES" in response.json()["errors"][0]["message"]


def test_time_values_over_a_limit_set_in_code(small: TestClient, no_work: None) -> None:
    body = {**REPORT_EXAMPLE, "time": {"values": list(range(51))}}
    assert fields(small.post("/v1/analyses", json=body)) == ["time.values"]


def test_samples_at_the_limit_are_accepted(small: TestClient) -> None:
    body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 50}, "include": ["time"]}
    response = small.post("/v1/analyses", json=body)
    assert response.status_code == 200, response.text
    assert len(response.json()["time"]) == 50


def test_left_out_time_over_a_limit_set_in_code(small: TestClient, no_work: None) -> None:
    body = {key: value for key, value in REPORT_EXAMPLE.items() if key != "time"}
    assert fields(small.post("/v1/analyses", json=body)) == ["time"]


def test_expression_over_the_default_length(client: TestClient, no_work: None) -> None:
    long = "+".join(["t"] * 501)  # 1001 characters
    body = {**REPORT_EXAMPLE, "mav": {"position": [long, "0", "0"]}}
    response = client.post("/v1/analyses", json=body)
    assert fields(response) == ["mav.position[0]"]
    assert "UNSTEADY_FRAMES_MAX_EXPRESSION_LENGTH" in response.json()["errors"][0]["message"]


def test_expression_over_a_length_set_in_code(small: TestClient, no_work: None) -> None:
    body = {
        **REPORT_EXAMPLE,
        "mothership": {"position": ["t", "t*sin(2*t) + t*cos(t)", "t"]},
        "time": {"start": 0, "stop": 1, "samples": 50},
    }
    response = small.post("/v1/analyses", json=body)
    assert fields(response) == ["mothership.position[1]"]
    assert "At most 20 characters" in response.json()["errors"][0]["message"]


def test_too_many_parameters(client: TestClient, no_work: None) -> None:
    parameters = {f"p{i}": 1.0 for i in range(MAX_PARAMETERS + 1)}
    body = {**REPORT_EXAMPLE, "parameters": parameters}
    assert fields(client.post("/v1/analyses", json=body)) == ["parameters"]


def test_body_over_the_limit_by_content_length_is_413(small: TestClient, no_work: None) -> None:
    content = orjson.dumps({**REPORT_EXAMPLE, "padding": "x" * 5000})
    response = small.post(
        "/v1/analyses", content=content, headers={"content-type": "application/json"}
    )
    assert fields(response, 413) == ["body"]
    body = response.json()
    assert body["type"].endswith("/body-too-large")
    assert f"The body is {len(content)} bytes; the limit is 4000" in body["detail"]


def test_streamed_body_over_the_limit_is_413(small: TestClient, no_work: None) -> None:
    def chunks() -> Iterator[bytes]:  # no Content-Length: chunked transfer encoding
        yield b'{"mothership": {"position": ["t", "t", "t"]}, "pad": "'
        for _ in range(10):
            yield b"x" * 1000
        yield b'"}'

    response = small.post(
        "/v1/analyses", content=chunks(), headers={"content-type": "application/json"}
    )
    assert fields(response, 413) == ["body"]
    assert "over 4000 bytes" in response.json()["detail"]


def test_body_under_the_limit_passes_through_intact(small: TestClient) -> None:
    def chunks() -> Iterator[bytes]:
        text = orjson.dumps(
            {**REPORT_EXAMPLE, "time": {"values": [0, 1, 2]}, "include": ["consistency"]}
        )
        yield from (text[i : i + 37] for i in range(0, len(text), 37))

    response = small.post(
        "/v1/analyses", content=chunks(), headers={"content-type": "application/json"}
    )
    assert response.status_code == 200, response.text
    assert response.json()["consistency"]["consistent"] is True


def test_default_body_limit_is_two_megabytes(client: TestClient, no_work: None) -> None:
    content = b'{"pad": "' + b"x" * 2_000_000 + b'"}'
    response = client.post(
        "/v1/analyses", content=content, headers={"content-type": "application/json"}
    )
    assert fields(response, 413) == ["body"]
