"""CORS from UNSTEADY_FRAMES_CORS_ORIGINS, and gzip of large answers only."""

from __future__ import annotations

import gzip
from collections.abc import Iterator

import orjson
import pytest
from fastapi.testclient import TestClient

from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.compression import GZIP_MINIMUM_BYTES
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

ALLOWED = "https://app.example.org"


@pytest.fixture(scope="module")
def cors_client() -> Iterator[TestClient]:
    settings = Settings(cors_origins=f" {ALLOWED} , http://localhost:3000,")
    with TestClient(create_app(settings), raise_server_exceptions=False) as client:
        yield client


def test_origins_are_split_at_commas() -> None:
    settings = Settings(cors_origins=f" {ALLOWED} , http://localhost:3000,")
    assert settings.cors_origin_list == [ALLOWED, "http://localhost:3000"]
    assert Settings().cors_origin_list == []


def test_origins_come_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("UNSTEADY_FRAMES_CORS_ORIGINS", "http://a.test,http://b.test")
    assert Settings().cors_origin_list == ["http://a.test", "http://b.test"]


def test_preflight_of_an_allowed_origin_is_answered(cors_client: TestClient) -> None:
    response = cors_client.options(
        "/v1/analyses",
        headers={
            "origin": ALLOWED,
            "access-control-request-method": "POST",
            "access-control-request-headers": "content-type",
        },
    )
    assert response.status_code == 200
    assert response.headers["access-control-allow-origin"] == ALLOWED
    assert "POST" in response.headers["access-control-allow-methods"]
    assert "content-type" in response.headers["access-control-allow-headers"].lower()


def test_preflight_of_another_origin_is_refused(cors_client: TestClient) -> None:
    response = cors_client.options(
        "/v1/analyses",
        headers={"origin": "https://evil.example", "access-control-request-method": "POST"},
    )
    assert response.status_code == 400
    assert "access-control-allow-origin" not in response.headers


def test_simple_and_error_responses_carry_the_allowed_origin(cors_client: TestClient) -> None:
    ok = cors_client.post("/v1/analyses", json=REPORT_EXAMPLE, headers={"origin": ALLOWED})
    assert ok.status_code == 200
    assert ok.headers["access-control-allow-origin"] == ALLOWED
    assert "X-Request-ID" in ok.headers["access-control-expose-headers"]
    too_large = cors_client.post(
        "/v1/analyses",
        content=b"{" + b" " * 3_000_000 + b"}",
        headers={"origin": ALLOWED, "content-type": "application/json"},
    )
    assert too_large.status_code == 413
    assert too_large.headers["access-control-allow-origin"] == ALLOWED
    other = cors_client.get("/healthz", headers={"origin": "https://evil.example"})
    assert "access-control-allow-origin" not in other.headers


def test_no_cors_by_default(client: TestClient) -> None:
    preflight = client.options(
        "/v1/analyses", headers={"origin": ALLOWED, "access-control-request-method": "POST"}
    )
    assert preflight.status_code == 405
    simple = client.get("/healthz", headers={"origin": ALLOWED})
    assert "access-control-allow-origin" not in simple.headers


def test_a_large_answer_is_gzipped_and_decodes_to_the_same_json(client: TestClient) -> None:
    plain = client.post(
        "/v1/analyses", json=REPORT_EXAMPLE, headers={"accept-encoding": "identity"}
    )
    assert "content-encoding" not in plain.headers
    # Read the raw bytes: httpx would decompress them silently.
    with client.stream(
        "POST", "/v1/analyses", json=REPORT_EXAMPLE, headers={"accept-encoding": "gzip"}
    ) as response:
        raw = b"".join(response.iter_raw())
    assert response.headers["content-encoding"] == "gzip"
    assert "Accept-Encoding" in response.headers["vary"]
    assert len(raw) < len(plain.content) / 2
    assert orjson.loads(gzip.decompress(raw)) == plain.json()


def test_small_answers_and_png_are_not_compressed(client: TestClient) -> None:
    health = client.get("/healthz", headers={"accept-encoding": "gzip"})
    assert len(health.content) < GZIP_MINIMUM_BYTES
    assert "content-encoding" not in health.headers
    problem = client.post(
        "/v1/analyses", content=b"{", headers={"content-type": "application/json"}
    )
    assert "content-encoding" not in problem.headers
    png = client.post(
        "/v1/figures/kinematics?format=png&width=400&height=300",
        json=REPORT_EXAMPLE,
        headers={"accept-encoding": "gzip"},
    )
    assert png.status_code == 200
    assert "content-encoding" not in png.headers
