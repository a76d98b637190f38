"""Every 4xx (and the 500) is an RFC 9457 problem body with the field at fault."""

from __future__ import annotations

from typing import Any

import httpx
import pytest
from fastapi.testclient import TestClient

from unsteady_frames.service.errors.catalogue import PROBLEM_TYPE_BASE
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE
from unsteady_frames.service.schemas.responses import Problem


def problem(response: httpx.Response, status: int, slug: str | None) -> dict[str, Any]:
    """Check the common shape; return the body."""
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == "application/problem+json"
    body = response.json()
    Problem.model_validate(body)
    assert body["status"] == status
    assert body["type"] == ("about:blank" if slug is None else PROBLEM_TYPE_BASE + slug)
    assert body["title"]
    assert body["detail"]
    assert body["request_id"] == response.headers["x-request-id"]
    return body


def with_body(**changes: Any) -> dict[str, Any]:
    return {**REPORT_EXAMPLE, **changes}


def test_unknown_function_is_rejected_with_its_field_and_column(client: TestClient) -> None:
    body = with_body(mav={"position": ["cos(t)", "2*sinn(t)", "cos(2*t)"]})
    error = problem(client.post("/v1/analyses", json=body), 422, "invalid-expression")
    [item] = error["errors"]
    assert item["field"] == "mav.position[1]"
    assert item["column"] == 3
    assert "sinn" in item["message"]
    assert error["detail"].startswith("mav.position[1]: ")


def test_syntax_error_in_the_mothership_names_its_component(client: TestClient) -> None:
    body = with_body(mothership={"position": ["t", "t", "(t+1"]})
    [item] = problem(client.post("/v1/analyses", json=body), 422, "invalid-expression")["errors"]
    assert item["field"] == "mothership.position[2]"
    assert isinstance(item["column"], int)


def test_parameter_shadowing_a_function_is_rejected(client: TestClient) -> None:
    body = with_body(parameters={"sin": 1.0})
    [item] = problem(client.post("/v1/analyses", json=body), 422, "invalid-expression")["errors"]
    assert item == {
        "field": "parameters",
        "message": "parameter 'sin' would shadow the function sin",
    }


def test_unknown_field_is_rejected(client: TestClient) -> None:
    body = with_body(mav={"position": list(REPORT_EXAMPLE["mav"]["position"]), "speed": 3})
    error = problem(client.post("/v1/analyses", json={**body, "colour": "red"}), 422,
                    "validation-error")  # fmt: skip
    fields = {item["field"] for item in error["errors"]}
    assert fields == {"mav.speed", "colour"}
    assert error["detail"].startswith("2 problems; the first: ")


def test_position_must_have_three_components(client: TestClient) -> None:
    body = with_body(mothership={"position": ["t", "t"]})
    [item] = problem(client.post("/v1/analyses", json=body), 422, "validation-error")["errors"]
    assert item["field"] == "mothership.position"
    assert "at least 3" in item["message"]


def test_missing_vehicle_is_named(client: TestClient) -> None:
    body = {key: value for key, value in REPORT_EXAMPLE.items() if key != "mav"}
    [item] = problem(client.post("/v1/analyses", json=body), 422, "validation-error")["errors"]
    assert item == {"field": "mav", "message": "Field required"}


@pytest.mark.parametrize(
    ("time", "field"),
    [
        ({"start": 0, "stop": 1}, "time.samples"),
        ({"start": 1, "stop": 0, "samples": 5}, "time.stop"),
        ({"start": 0, "stop": 1, "samples": 1}, "time.samples"),
        ({"values": []}, "time.values"),
        ({"values": [0, "soon"]}, "time.values[1]"),
        ({"values": [0, 1], "samples": 3}, "time.samples"),
    ],
)
def test_bad_time_grid_is_named_by_field(client: TestClient, time: Any, field: str) -> None:
    error = problem(client.post("/v1/analyses", json=with_body(time=time)), 422,
                    "validation-error")  # fmt: skip
    assert field in {item["field"] for item in error["errors"]}


def test_non_finite_numbers_are_rejected(client: TestClient) -> None:
    # Python's json accepts NaN; JSON (RFC 8259) has no such token, and neither has the service.
    content = b'{"mothership": {"position": ["t*cos(t)", "t", "t"]}, "mav": {"position": ["1", "0", "0"]}, "time": {"start": NaN, "stop": 1, "samples": 3}}'  # noqa: E501
    response = client.post(
        "/v1/analyses", content=content, headers={"content-type": "application/json"}
    )
    [item] = problem(response, 400, "malformed-json")["errors"]
    assert (item["field"], item["line"], item["column"]) == ("body", 1, content.index(b"NaN") + 1)


def test_time_values_not_increasing_is_a_grid_problem(client: TestClient) -> None:
    body = with_body(time={"values": [0.0, 1.0, 1.0, 2.0]})
    [item] = problem(client.post("/v1/analyses", json=body), 422, "invalid-time-grid")["errors"]
    assert item["field"] == "time"
    assert "sample 2" in item["message"]


def test_straight_mothership_has_no_usable_sample(client: TestClient) -> None:
    body = with_body(mothership={"position": ["t", "2*t", "3*t"]})
    error = problem(client.post("/v1/analyses", json=body), 422, "no-usable-sample")
    assert error["errors"] == [
        {"field": "mothership.position", "message": "undefined: zero_curvature"}
    ]


def test_malformed_json_is_400(client: TestClient) -> None:
    response = client.post(
        "/v1/analyses", content=b'{"mav": ', headers={"content-type": "application/json"}
    )
    [item] = problem(response, 400, "malformed-json")["errors"]
    assert (item["field"], item["line"], item["column"]) == ("body", 1, 9)


def test_json_that_is_not_an_object_is_rejected(client: TestClient) -> None:
    response = client.post("/v1/analyses", json=[1, 2, 3])
    problem(response, 422, "validation-error")


@pytest.mark.parametrize("content_type", ["text/plain", "application/x-www-form-urlencoded", None])
def test_body_not_declared_json_is_415(client: TestClient, content_type: str | None) -> None:
    headers = {} if content_type is None else {"content-type": content_type}
    response = client.post("/v1/analyses", content=b"{}", headers=headers)
    [item] = problem(response, 415, "unsupported-media-type")["errors"]
    assert item["field"] == "header.content-type"


def test_json_with_charset_and_suffix_types_are_accepted(client: TestClient) -> None:
    import orjson

    content = orjson.dumps(with_body(include=["consistency"]))
    for content_type in ("application/json; charset=utf-8", "application/merge-patch+json"):
        response = client.post(
            "/v1/analyses", content=content, headers={"content-type": content_type}
        )
        assert response.status_code == 200, response.text


@pytest.mark.parametrize("accept", ["image/png", "application/xml, text/html", "text/csv;q=0"])
def test_unsupported_accept_is_406(client: TestClient, accept: str) -> None:
    response = client.post("/v1/analyses", json=REPORT_EXAMPLE, headers={"accept": accept})
    [item] = problem(response, 406, "not-acceptable")["errors"]
    assert item["field"] == "header.accept"


def test_unknown_path_is_404(client: TestClient) -> None:
    error = problem(client.get("/v1/nothing"), 404, None)
    assert error["title"] == "Not Found"
    assert error["instance"] == "/v1/nothing"
    assert error["errors"] == []


def test_wrong_method_is_405_with_allow(client: TestClient) -> None:
    response = client.get("/v1/analyses")
    assert problem(response, 405, None)["title"] == "Method Not Allowed"
    assert response.headers["allow"] == "POST"


def test_client_request_id_is_echoed(client: TestClient) -> None:
    response = client.get("/v1/nothing", headers={"x-request-id": "trace-42"})
    assert response.headers["x-request-id"] == "trace-42"
    assert response.json()["request_id"] == "trace-42"


def test_unsafe_client_request_id_is_replaced(client: TestClient) -> None:
    response = client.get("/healthz", headers={"x-request-id": "<script>"})
    assert response.headers["x-request-id"] != "<script>"
    assert len(response.headers["x-request-id"]) == 32


def test_unexpected_exception_is_a_500_problem_hiding_internals(
    client: TestClient, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    def explode(*args: Any, **kwargs: Any) -> None:
        raise RuntimeError("secret internal state /etc/passwd")

    monkeypatch.setattr("unsteady_frames.service.api.routes.analyses.analysis_cost", explode)
    with caplog.at_level("ERROR", logger="unsteady_frames"):
        response = client.post("/v1/analyses", json=REPORT_EXAMPLE)
    error = problem(response, 500, None)
    assert "secret" not in response.text
    assert "RuntimeError" not in response.text
    assert error["request_id"] in error["detail"]
    assert error["errors"] == []
    [record] = [r for r in caplog.records if r.name == "unsteady_frames"]
    assert error["request_id"] in record.getMessage()
    assert record.exc_info is not None
