"""Resource governance in process: early refusals, streamed answers, problem shapes.

The real-server cases (budgets, disconnects, memory, SIGTERM) are in
``test_governance_live.py``.
"""

from __future__ import annotations

import io
from collections.abc import Iterator

import numpy as np
import orjson
import pytest
from fastapi.testclient import TestClient

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.errors.catalogue import PROBLEM_TYPE_BASE, ProblemKind
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.execution.cost import analysis_cost, fit_work
from unsteady_frames.service.execution.jobs import analysis_bytes, write_analysis
from unsteady_frames.service.ops import refusals
from unsteady_frames.service.ops.limits import MAX_FIT_WORK
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE
from unsteady_frames.service.schemas.fit_options import FitOptions
from unsteady_frames.service.schemas.requests import AnalysisRequest


def report_request(samples: int, **extra: object) -> AnalysisRequest:
    body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 6.283185307179586, "samples": samples}}
    return AnalysisRequest.model_validate({**body, **extra})


@pytest.fixture(scope="module")
def small_memory() -> Iterator[TestClient]:
    settings = Settings(max_request_memory_mb=20)
    with TestClient(create_app(settings), raise_server_exceptions=False) as client:
        yield client


def test_memory_estimate_over_the_limit_is_refused_naming_the_grid(
    small_memory: TestClient,
) -> None:
    body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 50_000}}
    response = small_memory.post("/v1/analyses", json=body)
    assert response.status_code == 422
    problem = response.json()
    assert problem["type"] == PROBLEM_TYPE_BASE + "computation-too-large"
    assert problem["errors"][0]["field"] == "time.samples"
    assert "UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB" in problem["errors"][0]["message"]
    assert response.headers["x-content-type-options"] == "nosniff"
    assert small_memory.post("/v1/analyses", json=REPORT_EXAMPLE).status_code == 200


def test_memory_estimate_grows_with_the_samples_and_spools_long_grids() -> None:
    settings = Settings()
    short, long = (
        analysis_cost(report_request(100), settings),
        analysis_cost(report_request(100_000), settings),
    )
    assert not short.heavy
    assert not short.spool
    assert long.heavy
    assert long.spool
    assert 50e6 < long.memory_bytes < settings.max_request_memory_mb * 1e6


def test_uncertainty_bands_take_the_heavy_lane_even_on_a_short_grid() -> None:
    bands = AnalysisRequest.model_validate(
        {**REPORT_EXAMPLE, "include": ["mav_relative", "uncertainty"]}
    )
    assert analysis_cost(bands, Settings()).heavy
    assert not analysis_cost(report_request(100), Settings()).heavy


def test_fit_work_counts_the_candidates_and_refuses_beyond_the_bound() -> None:
    auto, fixed = FitOptions(), FitOptions(degree=3)
    assert fit_work(1000, auto) == 3 * 1000 * 13 * 13
    assert fit_work(1000, fixed) == 3 * 1000 * 16
    rows = MAX_FIT_WORK // (3 * 21 * 21) + 1
    settings = Settings(max_data_rows=rows, max_request_memory_mb=100_000)
    samples = {"t": [0.0, 1.0], "position": [[0, 0, 0], [1, 1, 1]]}
    request = AnalysisRequest.model_validate(
        {
            "mothership": {"position": list(REPORT_MOTHERSHIP)},
            "mav": {"samples": samples, "fit": {"max_degree": 20}},
        }
    )
    # As many rows as the bound needs, without building them.
    big = request.mav.samples.model_copy(update={"t": range(rows)})  # type: ignore[union-attr]
    request = request.model_copy(update={"mav": request.mav.model_copy(update={"samples": big})})
    with pytest.raises(ApiProblem) as info:
        analysis_cost(request, settings)
    problem = info.value
    assert problem.kind.slug == "computation-too-large"
    assert problem.errors[0].field == "mav.fit"


def test_a_derivative_blow_up_is_computation_too_large_naming_the_component(
    client: TestClient,
) -> None:
    product = "*".join(f"sin({k}*t+{k})" for k in range(1, 40))
    body = {
        "mothership": {"position": list(REPORT_MOTHERSHIP)},
        "mav": {"position": ["cos(t)", product, "t"]},
    }
    response = client.post("/v1/analyses", json=body)
    assert response.status_code == 422, response.text
    problem = response.json()
    assert problem["type"] == PROBLEM_TYPE_BASE + "computation-too-large"
    assert problem["errors"][0]["field"] == "mav.position[1]"


def test_every_refusal_goes_through_the_hook(small_memory: TestClient) -> None:
    seen: list[ProblemKind] = []
    refusals.REFUSAL_HOOKS.append(seen.append)
    try:
        body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 50_000}}
        small_memory.post("/v1/analyses", json=body)
    finally:
        refusals.REFUSAL_HOOKS.remove(seen.append)
    assert [kind.slug for kind in seen] == ["computation-too-large"]


@pytest.mark.parametrize("media_type", ["application/json", "text/csv"])
def test_streamed_answer_equals_the_answer_built_at_once(media_type: str) -> None:
    # Long enough for several chunks and stream blocks, with undefined samples
    # (rbar = (cos t, 0, 0) stops at t = 0, pi, 2 pi) that go through Python lists.
    request = report_request(20_001, mav={"position": ["cos(t)", "0", "0"]})
    out = io.BytesIO()
    write_analysis(request, Settings(), media_type, out)
    whole = analysis_bytes(request, Settings(), media_type)
    assert out.getvalue() == whole
    if media_type == "application/json":
        document = orjson.loads(whole)
        assert len(document["time"]) == 20_001
        assert document["mav_relative"]["frame"]["tangent"][0] is None


def test_chunked_analysis_is_the_whole_grid_analysis_field_by_field() -> None:
    mothership, mav = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    t = np.linspace(0.0, 2.0 * np.pi, 1001)
    whole = analyze(mothership, mav, t, chunk_size=2000)
    chunked = analyze(mothership, mav, t, chunk_size=64)

    assert whole.series.arrays.keys() == chunked.series.arrays.keys()
    for name, a in whole.series.arrays.items():
        np.testing.assert_allclose(a, chunked.series.data(name), rtol=1e-12, err_msg=name)
        assert np.array_equal(whole.series.valid(name), chunked.series.valid(name)), name
