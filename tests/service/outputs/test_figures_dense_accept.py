"""Figures of expressions show the curve (a dense grid), not the request's grid.

Accept chooses PNG or SVG; SVG text is text.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from fastapi.testclient import TestClient

from report_core import core_report
from unsteady_frames.service.compute.analysis import run_analysis
from unsteady_frames.service.errors.catalogue import NON_FINITE_RESULT
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.execution import jobs as figures_compute
from unsteady_frames.service.execution.jobs import DENSE_SAMPLES, dense_analysis
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE
from unsteady_frames.service.schemas.requests import AnalysisRequest

SMALL = "width=400&height=300"


def test_the_dense_grid_finds_the_speed_peak_the_report_grid_misses() -> None:
    request = AnalysisRequest.model_validate(REPORT_EXAMPLE)
    settings = Settings()
    result = run_analysis(request, settings)
    dense = dense_analysis(request, result, settings)
    assert dense is not None
    assert dense.time.shape == (DENSE_SAMPLES,)
    assert dense.time[0] == result.time[0]
    assert dense.time[-1] == result.time[-1]
    sampled_peak = float(result.mav.speed.direct.max())
    dense_peak = float(dense.mav.speed.direct.max())
    # The true peak, from the core on 200 001 samples: 32.55 near t = 4.721.
    fine = core_report(200_001)
    true_peak = float(fine.mav.speed.direct.max())
    assert true_peak == pytest.approx(32.55, abs=0.005)
    assert dense_peak == pytest.approx(true_peak, rel=1e-4)
    assert sampled_peak == pytest.approx(21.09, abs=0.005)  # the report's grid misses it


def test_no_dense_grid_when_the_request_is_dense_or_the_limit_is_low() -> None:
    dense_body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": DENSE_SAMPLES}}
    request = AnalysisRequest.model_validate(dense_body)
    assert dense_analysis(request, run_analysis(request, Settings()), Settings()) is None
    report = AnalysisRequest.model_validate(REPORT_EXAMPLE)
    low = Settings(max_samples=100)
    assert dense_analysis(report, run_analysis(report, low), low) is None


def test_a_dense_grid_the_core_refuses_falls_back_to_the_requested_grid(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    request = AnalysisRequest.model_validate(REPORT_EXAMPLE)
    result = run_analysis(request, Settings())

    def refuse(*_: object) -> None:
        raise ApiProblem(NON_FINITE_RESULT, "overflow between two requested samples")

    monkeypatch.setattr(figures_compute, "run_analysis", refuse)
    assert dense_analysis(request, result, Settings()) is None


def test_svg_marks_the_requested_samples_and_keeps_text_as_text(client: TestClient) -> None:
    response = client.post(f"/v1/figures/kinematics?format=svg&{SMALL}", json=REPORT_EXAMPLE)
    assert response.status_code == 200
    svg = response.text
    assert "<text" in svg
    assert "requested samples" in svg
    assert re.search(r"<text[^>]*>[^<]*speed", svg)
    # 100 dots per panel, one <use> each, on 6 panels (plus the legend's).
    assert svg.count("<use ") >= 6 * 100


@pytest.mark.parametrize(
    ("accept", "query", "media"),
    [
        (None, "", "image/png"),
        ("*/*", "", "image/png"),
        ("image/svg+xml", "", "image/svg+xml"),
        ("image/png;q=0.5, image/svg+xml", "", "image/svg+xml"),
        ("image/*", "", "image/png"),
        ("image/svg+xml", "format=png&", "image/png"),
        ("application/json", "format=svg&", "image/svg+xml"),
    ],
)
def test_accept_chooses_the_format_when_format_is_absent(
    client: TestClient, accept: str | None, query: str, media: str
) -> None:
    headers = {"accept": accept} if accept else {}
    response = client.post(
        f"/v1/figures/frames?{query}{SMALL}", json=REPORT_EXAMPLE, headers=headers
    )
    assert response.status_code == 200, response.text
    assert response.headers["content-type"].startswith(media)
    assert "Accept" in response.headers["vary"]
    signature = b"\x89PNG" if media == "image/png" else b"<?xml"
    assert response.content.startswith(signature)


def test_an_accept_without_images_is_406_naming_the_header(client: TestClient) -> None:
    response = client.post(
        f"/v1/figures/frames?{SMALL}", json=REPORT_EXAMPLE, headers={"accept": "text/csv"}
    )
    assert response.status_code == 406
    problem = response.json()
    assert problem["errors"][0]["field"] == "header.accept"
    assert "image/svg+xml" in problem["detail"]


def test_data_figures_draw_the_data_grid(client: TestClient) -> None:
    t = np.linspace(0, 2, 30)
    rows = np.stack([np.cos(t), np.sin(t), 0.1 * t], axis=1)
    body = {
        "mothership": {"position": ["t*cos(t)", "t*sin(2*t)", "t"]},
        "mav": {"samples": {"t": t.tolist(), "position": rows.tolist()}},
    }
    response = client.post(f"/v1/figures/kinematics?format=svg&{SMALL}", json=body)
    assert response.status_code == 200
    assert "requested samples" not in response.text
