"""The attitude frame's ``fit`` over HTTP: smoothed attitude, its report and its bands."""

from __future__ import annotations

import numpy as np
import pytest
from fastapi.testclient import TestClient

import service_checks
from attitude_truth import noisy_quaternions
from unsteady_frames.service.execution.cost import analysis_cost
from unsteady_frames.service.ops.settings import get_settings
from unsteady_frames.service.schemas.requests import AnalysisRequest

T = np.arange(1000) * 0.01
"""100 Hz for 10 s."""

NOISY = {"t": T.tolist(), "q": noisy_quaternions(T, 1e-3, np.random.default_rng(7)).tolist()}
"""The closed-form attitude turned by 1e-3 rad of noise per axis."""


def _request(fit: dict | None, quaternions: dict = NOISY) -> dict:
    frame: dict = {"kind": "attitude", "quaternions": quaternions}
    if fit is not None:
        frame["fit"] = fit
    return {
        "mothership": {"position": ["10*cos(0.1*t)", "10*sin(0.1*t)", "0.5*t"]},
        "mav": {"position": ["1", "0.5", "-0.2"]},
        "frame": frame,
        "time": {"start": 1, "stop": 9, "samples": 60},
        "include": ["frame_motion", "consistency", "uncertainty"],
    }


@pytest.mark.parametrize("fit", [None, {"method": "auto"}, {"method": "smooth"}])
def test_noisy_attitude_is_smoothed_with_bands(client: TestClient, fit: dict | None) -> None:
    body = service_checks.ok(client.post("/v1/analyses", json=_request(fit)))
    report = body["consistency"]
    assert report["consistent"] is True
    attitude = report["frame"]["attitude"]
    assert attitude["fit_method"] == "smooth"
    assert attitude["requested_fit"] == (fit or {"method": "auto"})["method"]
    assert np.allclose(attitude["noise"], 1e-3, rtol=0.2)
    assert [s["component"] for s in attitude["smoothing"]] == ["x", "y", "z", "w"]
    assert attitude["bands"].startswith("from the covariance")
    for series in ("angular_velocity", "angular_acceleration"):
        values = body["uncertainty"]["frame_motion"][series]
        band = np.array(values["darboux"] if series == "angular_velocity" else values)
        assert band.shape == (60, 3)
        assert np.all(band > 0)


def test_interpolated_attitude_answers_null_bands_and_says_why(client: TestClient) -> None:
    body = service_checks.ok(client.post("/v1/analyses", json=_request({"method": "interpolate"})))
    attitude = body["consistency"]["frame"]["attitude"]
    assert attitude["fit_method"] == "interpolate"
    assert "smoothing" not in attitude
    assert attitude["bands"].startswith("null: the attitude is interpolated")
    bands = body["uncertainty"]["frame_motion"]
    assert bands["angular_velocity"]["darboux"] == [None] * 60
    assert bands["angular_acceleration"] == [None] * 60


@pytest.mark.parametrize(
    ("fit", "quaternions", "field", "slug"),
    [
        ({"method": "spline"}, NOISY, "frame.fit.method", "validation-error"),
        (
            {"method": "smooth"},
            {"t": NOISY["t"][:8], "q": NOISY["q"][:8]},
            "frame.fit.method",
            "invalid-frame",
        ),
    ],
)
def test_unusable_fit_is_a_problem_naming_it(
    client: TestClient, fit: dict, quaternions: dict, field: str, slug: str
) -> None:
    response = client.post("/v1/analyses", json=_request(fit, quaternions))
    errors = service_checks.problem(response, 422, slug)
    assert [e["field"] for e in errors] == [field]


def test_an_attitude_that_may_be_smoothed_is_a_heavy_request() -> None:
    settings = get_settings()
    small = {"t": NOISY["t"][:8], "q": NOISY["q"][:8]}
    cases = [
        (_request(None), True),
        (_request({"method": "interpolate"}), False),
        (_request(None, small), False),
        ({**_request(None), "frame": "frenet"}, False),
    ]
    for body, heavy in cases:
        request = AnalysisRequest.model_validate({**body, "include": None})  # bands are heavy
        assert analysis_cost(request, settings).heavy is heavy, body["frame"]
