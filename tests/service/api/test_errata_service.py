"""POST /v1/errata, its upload form, and POST /v1/figures/errata, the way a client calls them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest
from fastapi.testclient import TestClient

import service_checks
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP, REPORT_SAMPLES
from unsteady_frames.service.schemas.errata import ErrataResponse

MAV_DATA = Path(__file__).resolve().parents[3] / "examples" / "mav_data.txt"
REPORT = {
    "mothership": {"position": list(REPORT_MOTHERSHIP)},
    "mav": {"position": list(REPORT_MAV)},
}
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def ok(response: httpx.Response) -> dict[str, Any]:
    assert response.status_code == 200, response.text
    data = response.json()
    ErrataResponse.model_validate(data)
    return dict(data)


def rows(data: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {row["label"]: row for row in data["ablation"]["rows"]}


@pytest.fixture(scope="module")
def report(client: TestClient) -> dict[str, Any]:
    return ok(client.post("/v1/errata", json=REPORT))


def test_report_example_answers_published_corrected_and_ten_rows(
    report: dict[str, Any], client: TestClient
) -> None:
    published = report["published"]
    assert len(report["time"]) == len(published["time"]) == REPORT_SAMPLES
    assert report["time"][0] == 0.0
    assert published["time"][0] == 1e-4
    assert published["first_sample_moved"] is True
    assert published["errors"] == ["transpose", "full_position", "euler_atan", "omega_components"]
    assert published["undefined"] == []
    assert len(report["ablation"]["rows"]) == 10
    assert [e["number"] for e in report["ablation"]["errors"]] == [1, 2, 3, 4]
    # The corrected block is exactly the answer of /v1/analyses.
    analysis = service_checks.ok(client.post("/v1/analyses", json=REPORT))
    assert report["corrected"] == analysis


def test_published_series_are_the_reports(report: dict[str, Any]) -> None:
    """R = R + G rbar at the moved times, and w used as GS: check r against numpy directly."""
    published = report["published"]
    t = np.array(published["time"])
    big_r = np.column_stack([t * np.cos(t), t * np.sin(2 * t), t])
    rbar = np.column_stack([np.cos(t), np.sin(2 * t), np.cos(2 * t)])
    d1 = np.column_stack(
        [np.cos(t) - t * np.sin(t), np.sin(2 * t) + 2 * t * np.cos(2 * t), 1 + 0 * t]
    )
    d2 = np.column_stack(
        [-2 * np.sin(t) - t * np.cos(t), 4 * np.cos(2 * t) - 4 * t * np.sin(2 * t), 0 * t]
    )
    tangent = d1 / np.linalg.norm(d1, axis=1)[:, None]
    c = np.cross(d1, d2)
    binormal = c / np.linalg.norm(c, axis=1)[:, None]
    normal = np.cross(binormal, tangent)
    g = np.stack([tangent, normal, binormal], axis=1)  # rows T, N, B
    expected = big_r + np.einsum("nij,nj->ni", g, rbar)
    assert np.abs(np.array(published["position"]) - expected).max() < 1e-12
    # The MATLAB's angles, atan of quotients of G's elements.
    angles = published["euler_angles"]
    assert np.allclose(angles["phi"], np.arctan(g[:, 0, 2] / -g[:, 1, 2]), rtol=0, atol=1e-12)
    theta = np.arctan(np.sqrt(1 - g[:, 2, 2] ** 2) / g[:, 2, 2])
    assert np.allclose(angles["theta"], theta, rtol=0, atol=1e-12)
    assert np.allclose(angles["psi"], np.arctan(g[:, 2, 0] / g[:, 2, 1]), rtol=0, atol=1e-12)
    assert published["angular_velocity"] == published["body_rates"]
    speed = np.linalg.norm(np.array(published["velocity"]["transport"]), axis=1)
    assert np.allclose(published["speed"]["transport"], speed, rtol=1e-14, atol=0)


def test_table_rows_carry_their_peaks(report: dict[str, Any]) -> None:
    table = rows(report)
    peak = table["published"]["acceleration"]["approaches"]
    assert peak["at_index"] == 74
    assert peak["at_time"] == pytest.approx(report["published"]["time"][74])
    assert peak["max_abs"] == pytest.approx(
        peak["max_rel"]
        * max(np.linalg.norm(report["corrected"]["mav"]["acceleration"]["direct"], axis=1)),
        rel=1e-9,
    )
    corrected = table["corrected"]
    assert corrected["first_sample_moved"] is False
    assert corrected["velocity"]["approaches"]["max_rel"] < 1e-13
    consistency = report["corrected"]["consistency"]
    assert corrected["velocity"]["approaches"]["max_rel"] == pytest.approx(
        consistency["velocity"]["max_rel"], rel=1e-6, abs=1e-15
    )


def test_include_applies_to_the_corrected_block(client: TestClient) -> None:
    data = ok(client.post("/v1/errata", json={**REPORT, "include": ["consistency"]}))
    assert set(data["corrected"]) == {"time", "consistency"}
    assert len(data["ablation"]["rows"]) == 10


@pytest.mark.parametrize(
    ("body", "status", "slug", "field"),
    [
        (
            {**REPORT, "mav": {"position": ["cos(t)", "sinn(2*t)", "cos(2*t)"]}},
            422,
            "invalid-expression",
            "mav.position[1]",
        ),
        ({**REPORT, "time": {"values": [0.0, 1.0, 0.5]}}, 422, "invalid-time-grid", "time"),
        (
            {**REPORT, "time": {"start": 0, "stop": 1, "samples": 10**9}},
            422,
            "validation-error",
            "time.samples",
        ),
        ({**REPORT, "colour": "red"}, 422, "validation-error", "colour"),
        (
            {"mothership": {"position": ["t", "2*t", "0"]}, "mav": {"position": ["1", "0", "0"]}},
            422,
            "no-usable-sample",
            "mothership.position",
        ),
    ],
)
def test_bad_input_gets_the_problems_of_analyses(
    client: TestClient, body: dict[str, Any], status: int, slug: str, field: str
) -> None:
    errors = service_checks.problem(
        client.post("/v1/errata", json=body), status, slug, "/v1/errata"
    )
    assert field in [e["field"] for e in errors]
    same = client.post("/v1/analyses", json=body)
    assert same.status_code == status
    assert same.json()["type"] == service_checks.PROBLEM_TYPE_BASE + slug


def test_malformed_json_and_wrong_media_type(client: TestClient) -> None:
    service_checks.problem(
        client.post("/v1/errata", content=b"{", headers={"content-type": "application/json"}),
        400,
        "malformed-json",
    )
    service_checks.problem(
        client.post(
            "/v1/errata", content=json.dumps(REPORT), headers={"content-type": "text/plain"}
        ),
        415,
        "unsupported-media-type",
    )


def _upload(client: TestClient, url: str, reading: str | None, **extra: str) -> httpx.Response:
    params = {} if reading is None else {"data_reading": reading}
    request = {"mothership": REPORT["mothership"], "mav": {"fit": {"degree": [4, 7, 2]}}}
    return client.post(
        url,
        params={**params, **extra},
        data={"request": json.dumps(request)},
        files={"mav_file": ("mav_data.txt", MAV_DATA.read_bytes(), "text/plain")},
    )


def test_upload_read_as_published_adds_the_data_column_error(client: TestClient) -> None:
    data = ok(_upload(client, "/v1/errata/upload", None))  # published is the default
    assert data["published"]["data_reading"] == "published"
    assert data["published"]["errors"][-1] == "data_column"
    table = rows(data)
    assert len(table) == 12
    only = table["only: data_column"]
    # Both approaches read the same wrong column, so they agree; the truth does not.
    assert only["velocity"]["approaches"]["max_rel"] < 1e-13
    assert only["velocity"]["transport_vs_truth"]["max_rel"] > 0.1
    fixed = table["fixed: data_column"]
    published = table["published"]
    assert (
        fixed["velocity"]["approaches"]["max_rel"] != published["velocity"]["approaches"]["max_rel"]
    )
    # The data's own grid: 60 samples from 0, so the first one is moved.
    assert data["published"]["time"][0] == 1e-4
    assert len(data["time"]) == 60


def test_upload_read_right_has_the_four_formula_errors(client: TestClient) -> None:
    data = ok(_upload(client, "/v1/errata/upload", "corrected"))
    assert data["published"]["data_reading"] == "corrected"
    assert "data_column" not in data["published"]["errors"]
    assert len(data["ablation"]["rows"]) == 10


def test_upload_with_an_unknown_reading_is_a_validation_problem(client: TestClient) -> None:
    errors = service_checks.problem(
        _upload(client, "/v1/errata/upload", "sideways"), 422, "validation-error"
    )
    assert any("data_reading" in e["field"] for e in errors)


def test_upload_bad_file_names_its_line(client: TestClient) -> None:
    response = client.post(
        "/v1/errata/upload",
        data={"request": json.dumps({"mothership": REPORT["mothership"]})},
        files={"mav_file": ("bad.txt", b"0 1 2 3\n1 2 abc 4\n", "text/plain")},
    )
    errors = service_checks.problem(response, 422, "invalid-data")
    assert errors[0]["field"] == "mav_file"
    assert errors[0]["line"] == 2


def test_errata_figure_is_a_png_of_the_asked_size(client: TestClient) -> None:
    response = client.post("/v1/figures/errata", json=REPORT, params={"width": 900, "height": 700})
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "image/png"
    assert response.content.startswith(PNG_SIGNATURE)
    width, height = (int.from_bytes(response.content[k : k + 4], "big") for k in (16, 20))
    assert (width, height) == (900, 700)


def test_errata_figure_svg_and_upload(client: TestClient) -> None:
    svg = client.post("/v1/figures/errata", json=REPORT, params={"format": "svg"})
    assert svg.status_code == 200
    assert svg.headers["content-type"].startswith("image/svg+xml")
    assert b"fixed: transpose" in svg.content
    upload = _upload(client, "/v1/figures/errata/upload", "published", format="svg")
    assert upload.status_code == 200, upload.text
    assert b"only: data_column" in upload.content


def test_errata_figure_bad_size_and_body(client: TestClient) -> None:
    service_checks.problem(
        client.post("/v1/figures/errata", json=REPORT, params={"width": 10}),
        422,
        "validation-error",
    )
    body = {**REPORT, "mav": {"position": ["cos(t)", "sinn(2*t)", "cos(2*t)"]}}
    service_checks.problem(client.post("/v1/figures/errata", json=body), 422, "invalid-expression")


def test_errata_is_not_taken_for_a_figure_name(client: TestClient) -> None:
    """The generic /v1/figures/{name} still rejects unknown names; errata is its own route."""
    service_checks.problem(
        client.post("/v1/figures/nonsense", json=REPORT), 422, "validation-error"
    )
