"""The ``uncertainty`` group over HTTP, the band warnings, hard uploads and banded figures."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
from fastapi.testclient import TestClient

from service_checks import ok, problem
from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.fitting.spline import fit_spline
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.uncertainty import propagate
from unsteady_frames.service.errors.catalogue import ProblemKind
from unsteady_frames.service.ops import refusals

MOTHERSHIP = {"position": ["10*cos(t/5)", "10*sin(t/5)", "t"]}


def noisy_rbar(n: int = 80, sigma: float = 1e-3, seed: int = 4) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 2.0 * math.pi, n)
    exact = np.column_stack([0.6 + 0.2 * np.sin(0.8 * t), 0.3 * np.cos(0.6 * t), 0.1 * t - 0.3])
    return t, exact + sigma * np.random.default_rng(seed).standard_normal(exact.shape)


def body(include: list[str] | None = None, **fit: Any) -> dict[str, Any]:
    t, y = noisy_rbar()
    request: dict[str, Any] = {
        "mothership": MOTHERSHIP,
        "mav": {"samples": {"t": t.tolist(), "position": y.tolist()}, "fit": fit or None},
    }
    if not fit:
        del request["mav"]["fit"]
    if include is not None:
        request["include"] = include
    return request


def test_uncertainty_is_off_by_default(client: TestClient) -> None:
    data = ok(client.post("/v1/analyses", json=body()))
    assert "uncertainty" not in data
    assert "fit" in data


def test_uncertainty_mirrors_the_groups_returned(client: TestClient) -> None:
    data = ok(client.post("/v1/analyses", json=body(["mav", "uncertainty"], method="spline")))
    assert list(data) == ["time", "mav", "uncertainty"]
    assert list(data["uncertainty"]) == ["mav"]
    bands = data["uncertainty"]["mav"]
    assert set(bands) == set(data["mav"])
    # Against the core, computed independently here from the same fit.
    t, y = noisy_rbar()
    fitted = fit_spline(Samples(t, y))
    mothership = compile_trajectory(MOTHERSHIP["position"])
    sigma = propagate(mothership, fitted, analyze(mothership, fitted, t))
    np.testing.assert_allclose(
        np.array(bands["acceleration"]["direct"]),
        np.ma.getdata(sigma.mav.acceleration.direct),
        rtol=1e-9,
    )
    assert np.all(np.array(bands["acceleration"]["direct"]) > 0)


def test_uncertainty_alone_mirrors_every_series_group_with_nulls(client: TestClient) -> None:
    # rbar at rest relative to the mothership: its tangent, a_T and curvature are undefined.
    t = np.linspace(0.0, 2.0 * math.pi, 30)
    request = {
        "mothership": MOTHERSHIP,
        "mav": {"samples": {"t": t.tolist(), "position": [[0.5, 0.2, 0.1]] * 30}},
        "include": ["uncertainty"],
    }
    data = ok(client.post("/v1/analyses", json=request))
    assert list(data["uncertainty"]) == ["mothership", "mav_relative", "mav", "frame_motion"]
    relative = data["uncertainty"]["mav_relative"]
    assert relative["tangential_acceleration"] == [None] * 30
    assert relative["frame"]["tangent"] == [None] * 30
    # Exact data, an expression for the mothership: no noise anywhere, bands exactly zero.
    assert np.all(np.array(data["uncertainty"]["mav"]["velocity"]["direct"]) == 0.0)


def test_a_noisy_fit_warns_about_its_uncertain_acceleration(client: TestClient) -> None:
    t, y = noisy_rbar(60, 3e-2, 2)
    request = {
        "mothership": MOTHERSHIP,
        "mav": {"samples": {"t": t.tolist(), "position": y.tolist()}, "fit": {"method": "spline"}},
        "include": ["consistency"],
    }
    warnings = ok(client.post("/v1/analyses", json=request))["consistency"]["warnings"]
    expected = "mav: the 1-sigma band of the fitted acceleration exceeds 10%"
    assert any(expected in w for w in warnings), warnings


def test_spline_upload_of_hard_rows_is_quick(client: TestClient) -> None:
    # Issue 8: 4 000 rows ``i, i%7, i%5, 1`` took 50 s with FITPACK's automatic smoothing.
    rows = "\n".join(f"{i} {i % 7} {i % 5} 1" for i in range(4000)).encode()
    request = {"mothership": MOTHERSHIP, "mav": {"fit": {"method": "spline"}}, "include": ["fit"]}
    response = client.post(
        "/v1/analyses/upload",
        data={"request": json.dumps(request)},
        files={"mav_file": ("mav.txt", rows, "text/plain")},
    )
    components = ok(response)["fit"]["mav"]["components"]
    assert [c["penalty"] is not None for c in components] == [True, True, False]  # 1 is exact


def test_figures_draw_bands_of_fitted_bodies(client: TestClient) -> None:
    request = body(method="spline")
    for name in ("kinematics", "comparison", "fit"):
        response = client.post(f"/v1/figures/{name}", json=request)
        assert response.status_code == 200, response.text
        assert response.content.startswith(b"\x89PNG")


def test_uncertainty_on_a_large_grid_is_refused_before_any_work(client: TestClient) -> None:
    request = body(["uncertainty"])
    request["time"] = {"start": 0.0, "stop": 6.0, "samples": 20_000}
    seen: list[ProblemKind] = []
    refusals.REFUSAL_HOOKS.append(seen.append)
    try:
        response = client.post("/v1/analyses", json=request)
    finally:
        refusals.REFUSAL_HOOKS.remove(seen.append)
    errors = problem(response, 422, "computation-too-large")
    assert errors[0]["field"] == "include"
    assert "10000 samples" in errors[0]["message"]
    assert "time.samples" in errors[0]["message"]
    assert "20000" in errors[0]["message"]
    assert [kind.slug for kind in seen] == ["computation-too-large"]  # counted as a refusal
    # The same grid without the bands is no refusal.
    assert client.post("/v1/analyses", json={**request, "include": ["mav"]}).status_code == 200
