"""The committed OpenAPI document is the app's (never edited by hand)."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from jsonschema import Draft202012Validator

from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.api.openapi import openapi_text
from unsteady_frames.service.api.routes.analyses import ANALYSIS_MEDIA_TYPES
from unsteady_frames.service.errors.catalogue import PROBLEM_KINDS
from unsteady_frames.service.outputs.negotiation import OFFERED
from unsteady_frames.service.schemas.responses import Problem

COMMITTED = Path(__file__).resolve().parents[3] / "openapi" / "openapi.json"
COMMAND = "python scripts/export_openapi.py"
MAV_DATA = Path(__file__).resolve().parents[3] / "examples" / "mav_data.txt"


def test_committed_openapi_document_matches_the_app() -> None:
    overridden = sorted(k for k in os.environ if k.startswith("UNSTEADY_FRAMES_MAX_"))
    generated = openapi_text(create_app())
    committed = COMMITTED.read_text(encoding="utf-8") if COMMITTED.exists() else ""
    assert committed == generated, (
        f"openapi/openapi.json differs from the app's document; regenerate it with "
        f"`{COMMAND}` and commit it"
        + (f" (and unset {', '.join(overridden)}, which change the limits)" if overridden else "")
    )


# ----------------------------------------------------------------------------
# the document matches the responses, and is as strict as the server


@pytest.fixture(scope="module")
def document() -> dict[str, Any]:
    return json.loads(COMMITTED.read_text(encoding="utf-8"))


def validator(document: dict[str, Any], component: str) -> Draft202012Validator:
    """Build a JSON Schema validator of ``#/components/schemas/<component>`` of the document."""
    root = {"$ref": f"#/components/schemas/{component}", "components": document["components"]}
    return Draft202012Validator(root)


def _schemas(node: Any) -> Iterator[dict[str, Any]]:
    if isinstance(node, dict):
        yield node
        for value in node.values():
            yield from _schemas(value)
    elif isinstance(node, list):
        for value in node:
            yield from _schemas(value)


def _operations(document: dict[str, Any]) -> Iterator[tuple[str, str, dict[str, Any]]]:
    for path, item in document["paths"].items():
        for method, operation in item.items():
            yield path, method, operation


def test_no_reference_has_a_type_beside_it(document: dict[str, Any]) -> None:
    # Under OpenAPI 3.1 a sibling "type": "string" applies too: every JSON success failed it.
    both = [node["$ref"] for node in _schemas(document) if "$ref" in node and "type" in node]
    assert both == []


def test_analysis_media_types_are_declared_once_and_offered(document: dict[str, Any]) -> None:
    assert list(ANALYSIS_MEDIA_TYPES) == list(OFFERED)
    for path in ("/v1/analyses", "/v1/analyses/upload"):
        content = document["paths"][path]["post"]["responses"]["200"]["content"]
        assert sorted(content) == sorted(OFFERED), path  # the committed file sorts keys
        assert content["application/json"]["schema"] == {
            "$ref": "#/components/schemas/AnalysisResponse"
        }


def test_every_problem_response_has_examples_of_its_status(document: dict[str, Any]) -> None:
    seen = set()
    for path, method, operation in _operations(document):
        for status, response in operation["responses"].items():
            if status[0] not in "45":
                continue
            [media] = response["content"]
            assert media == "application/problem+json", (path, status)
            examples = response["content"][media]["examples"]
            assert examples, (path, method, status)
            for name, example in examples.items():
                body = example["value"]
                Problem.model_validate(body)
                validator(document, "Problem").validate(body)
                assert body["status"] == int(status), (path, status, name)
                seen.add(body["type"])
    documented = {kind.type for kind in PROBLEM_KINDS}
    assert documented <= seen | {"about:blank"}, documented - seen


def test_upload_operations_have_examples_that_answer_200(
    document: dict[str, Any], client: TestClient
) -> None:
    uploads = [
        path
        for path, _, operation in _operations(document)
        if "multipart/form-data" in operation.get("requestBody", {}).get("content", {})
    ]
    assert {"/v1/analyses/upload", "/v1/figures/{name}/upload"} <= set(uploads)
    for path in uploads:
        body = document["paths"][path]["post"]["requestBody"]
        assert body["required"] is True
        examples = body["content"]["multipart/form-data"]["examples"]
        assert len(examples) >= 2
        for example in examples.values():
            value = example["value"]
            validator(document, "UploadForm").validate(value)
            files = {
                name: (f"{name}.txt", text.encode(), "text/plain")
                for name, text in value.items()
                if name.endswith("_file")
            }
            data = {name: text for name, text in value.items() if not name.endswith("_file")}
            url = path.replace("{name}", "fit")
            response = client.post(url, files=files, data=data)
            assert response.status_code == 200, (url, response.text)


def test_real_answers_match_the_documents_schemas(
    document: dict[str, Any], client: TestClient
) -> None:
    report = client.get("/v1/examples/report").json()
    validator(document, "AnalysisRequest").validate(report)
    answer = client.post("/v1/analyses", json=report).json()
    validator(document, "AnalysisResponse").validate(answer)
    bad = client.post("/v1/analyses", json={**report, "time": {"values": [False, True]}})
    validator(document, "Problem").validate(bad.json())


REPORT = {
    "mothership": {"position": ["t*cos(t)", "t*sin(2*t)", "t"]},
    "mav": {"position": ["cos(t)", "sin(2*t)", "cos(2*t)"]},
}
SAMPLES = {"t": [0, 1, 2, 3], "position": [[0, 0, 0], [1, 0, 0], [2, 1, 0], [3, 0, 1]]}


@pytest.mark.parametrize(
    ("body", "valid"),
    [
        (REPORT, True),
        ({**REPORT, "mav": {"samples": SAMPLES, "fit": {"degree": 2}}}, True),
        ({**REPORT, "mav": {"samples": SAMPLES}}, True),
        ({}, False),
        ({**REPORT, "mav": {}}, False),
        ({**REPORT, "mav": {**REPORT["mav"], "samples": SAMPLES}}, False),
        ({**REPORT, "mav": {**REPORT["mav"], "fit": {"degree": 2}}}, False),
        ({**REPORT, "mav": {"fit": {"degree": 2}}}, False),
        ({**REPORT, "mav": {"position": None, "samples": SAMPLES}}, False),
        ({**REPORT, "time": {"values": [False, True]}}, False),
        ({**REPORT, "time": {"start": 0, "stop": 1, "samples": True}}, False),
        ({**REPORT, "parameters": {"2x": 1.0}}, False),
        ({**REPORT, "mav": {"samples": SAMPLES, "fit": {"method": "spline", "spline_degree": 3}}},
         True),
        ({**REPORT, "mav": {"samples": SAMPLES, "fit": {"method": "spline", "degree": 3}}},
         False),
        ({**REPORT, "mav": {"samples": SAMPLES, "fit": {"smoothing": 0.1}}}, False),
        ({**REPORT, "mav": {"samples": SAMPLES, "fit": {"method": "polynomial",
                                                        "spline_degree": 3}}}, False),
    ],
)  # fmt: skip
def test_the_schema_refuses_what_the_server_refuses(
    document: dict[str, Any], client: TestClient, body: dict[str, Any], valid: bool
) -> None:
    errors = list(validator(document, "AnalysisRequest").iter_errors(body))
    assert (not errors) == valid, [error.message for error in errors]
    status = client.post("/v1/analyses", json=body).status_code
    assert (status == 200) == valid, status


@pytest.mark.parametrize(
    ("parts", "valid"),
    [
        ({"mav_file", "request"}, True),
        ({"mothership_file", "request"}, True),
        ({"mav_file", "mothership_file"}, True),
        ({"mav_file", "mothership_file", "request"}, True),
        (set(), False),
        ({"mav_file"}, False),
        ({"request"}, False),
        ({"mav_file", "request", "colour"}, False),
    ],
)
def test_the_upload_form_schema_refuses_what_the_server_refuses(
    document: dict[str, Any], client: TestClient, parts: set[str], valid: bool
) -> None:
    data_file = MAV_DATA.read_text(encoding="utf-8")
    text = {
        "mav_file": data_file,
        "mothership_file": data_file,
        "request": json.dumps(
            {body: REPORT[body] for body in REPORT if f"{body}_file" not in parts}
        ),
        "colour": "red",
    }
    form = {name: text[name] for name in parts}
    errors = list(validator(document, "UploadForm").iter_errors(form))
    assert (not errors) == valid, [error.message for error in errors]
    files = {n: (f"{n}.txt", form[n].encode(), "text/plain") for n in form if n.endswith("_file")}
    data = {n: form[n] for n in form if not n.endswith("_file")}
    if not files and not data:
        data = {"request": ""}  # an empty form still needs a multipart body
        files = {}
    response = client.post("/v1/analyses/upload", files=files or None, data=data)
    assert (response.status_code == 200) == valid, response.text
