"""The small endpoints, the docs, and the documented schema."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import pytest
from fastapi.testclient import TestClient

from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE


def test_healthz(client: TestClient) -> None:
    response = client.get("/healthz")
    assert response.status_code == 200
    assert response.json() == {"status": "ok"}
    assert response.headers["x-request-id"]


def test_readyz_after_the_warm_up(
    client: TestClient, wait_ready: Callable[[TestClient], None]
) -> None:
    wait_ready(client)
    assert client.get("/readyz").json() == {"status": "ready"}


def test_readyz_is_503_until_the_warm_up_ran() -> None:
    cold = TestClient(create_app())  # not entered: the lifespan (and warm-up) never starts
    response = cold.get("/readyz")
    assert response.status_code == 503
    assert response.headers["content-type"] == "application/problem+json"
    assert response.json()["type"].endswith("/not-ready")
    assert cold.get("/healthz").status_code == 200


def test_readyz_reports_a_failed_warm_up() -> None:
    # The report's example is analysed in the light lane's worker: there its
    # first expression (8 characters) is refused by these limits.
    app = create_app(Settings(max_expression_length=4))
    with TestClient(app) as test_client:
        assert app.state.warm_up.done.wait(60)
        response = test_client.get("/readyz")
    assert response.status_code == 503
    assert response.json()["detail"] == "The warm-up analysis failed: ApiProblem"


def test_report_example_is_ready_to_post(client: TestClient) -> None:
    response = client.get("/v1/examples/report")
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/json"
    example = response.json()
    assert example == REPORT_EXAMPLE
    assert example["mothership"]["position"] == ["t*cos(t)", "t*sin(2*t)", "t"]
    analysis = client.post("/v1/analyses", json=example)
    assert analysis.status_code == 200
    assert analysis.json()["consistency"]["consistent"] is True


def test_docs_page_is_served(client: TestClient) -> None:
    response = client.get("/docs")
    assert response.status_code == 200
    assert "swagger-ui" in response.text
    assert "/openapi.json" in response.text


@pytest.fixture(scope="module")
def document(client: TestClient) -> dict[str, Any]:
    response = client.get("/openapi.json")
    assert response.status_code == 200
    return dict(response.json())


def test_try_it_out_is_prefilled_with_the_report_example(document: dict[str, Any]) -> None:
    body = document["paths"]["/v1/analyses"]["post"]["requestBody"]["content"]["application/json"]
    first = next(iter(body["examples"]))
    assert first == "report"
    assert body["examples"]["report"]["value"] == REPORT_EXAMPLE


def test_operation_ids_are_explicit_verb_and_resource(document: dict[str, Any]) -> None:
    ids = {
        path: {method: operation["operationId"] for method, operation in item.items()}
        for path, item in document["paths"].items()
    }
    assert ids["/v1/analyses"] == {"post": "createAnalysis"}
    assert ids["/v1/analyses/upload"] == {"post": "createAnalysisUpload"}
    assert ids["/v1/examples/report"] == {"get": "getReportExample"}
    assert ids["/v1/figures/{name}"] == {"post": "createFigure"}
    assert ids["/v1/figures/{name}/upload"] == {"post": "createFigureUpload"}
    assert ids["/healthz"] == {"get": "getHealth"}
    assert ids["/readyz"] == {"get": "getReadiness"}
    every = [op for ops in ids.values() for op in ops.values()]
    assert len(every) == len(set(every))
    assert all(re.fullmatch(r"[a-z]+(?:[A-Z][a-z]*)*", op) for op in every), every


def test_errors_are_documented_as_problem_json(document: dict[str, Any]) -> None:
    responses = document["paths"]["/v1/analyses"]["post"]["responses"]
    for status in ("400", "406", "413", "415", "422", "500"):
        content = responses[status]["content"]
        assert list(content) == ["application/problem+json"], status
        assert content["application/problem+json"]["schema"] == {
            "$ref": "#/components/schemas/Problem"
        }
    assert set(responses["200"]["content"]) == {
        "application/json",
        "text/csv",
        "application/vnd.apache.arrow.stream",
    }
    assert "HTTPValidationError" not in document["components"]["schemas"]
    assert "invalid-expression" in document["components"]["schemas"]["Problem"]["description"]


RESPONSE_MODELS = (
    "AnalysisResponse", "MothershipKinematics", "RelativeKinematics", "MothershipFrame",
    "RelativeFrame", "MavKinematics", "TwoWayVectors", "TwoWayScalars", "FrameMotion",
    "AngularVelocity", "EulerAngles", "Consistency", "Comparison", "Orthonormality",
    "DegenerateInterval", "Problem", "ProblemField",
)  # fmt: skip


@pytest.mark.parametrize("name", RESPONSE_MODELS)
def test_every_response_field_is_documented(document: dict[str, Any], name: str) -> None:
    schemas = document["components"]["schemas"]
    model = schemas[name]
    assert model.get("description"), name
    for field, schema in model["properties"].items():
        ref = schema.get("$ref") or next(
            (s["$ref"] for s in schema.get("anyOf", []) if "$ref" in s), None
        )
        described = schema.get("description") or (
            ref and schemas[ref.split("/")[-1]].get("description")
        )
        assert described, f"{name}.{field} has no description"


@pytest.mark.parametrize(
    ("model", "field", "frame"),
    [
        ("MothershipKinematics", "position", "GS components"),
        ("RelativeKinematics", "position", "Frenet (T, N, B) components"),
        ("MavKinematics", "position", "GS components"),
        ("FrameMotion", "rotation", "rows T, N, B"),
        ("FrameMotion", "angular_velocity_frenet", "Frenet (T, N, B) components"),
        ("AngularVelocity", "darboux", "GS components"),
    ],
)
def test_vector_fields_name_their_frame(
    document: dict[str, Any], model: str, field: str, frame: str
) -> None:
    assert frame in document["components"]["schemas"][model]["properties"][field]["description"]


def test_request_limits_are_in_the_schema(document: dict[str, Any]) -> None:
    schemas = document["components"]["schemas"]
    assert schemas["TimeRange"]["properties"]["samples"]["maximum"] == 100_000
    assert schemas["TimeValues"]["properties"]["values"]["maxItems"] == 100_000
    position = schemas["BodyInput"]["properties"]["position"]
    assert (position["minItems"], position["maxItems"]) == (3, 3)
    assert position["items"]["maxLength"] == 1000
    assert schemas["AnalysisRequest"]["additionalProperties"] is False
