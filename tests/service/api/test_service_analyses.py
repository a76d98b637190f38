"""POST /v1/analyses: numbers against the core called directly and closed forms."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

import report_core
from unsteady_frames.core.examples import REPORT_SAMPLES, REPORT_TIME_STOP
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.service.outputs.to_json import SERIES
from unsteady_frames.service.schemas.examples import HELIX_EXAMPLE, REPORT_EXAMPLE
from unsteady_frames.service.schemas.requests import GROUPS
from unsteady_frames.service.schemas.responses import AnalysisResponse


def post(client: TestClient, body: dict[str, Any]) -> dict[str, Any]:
    response = client.post("/v1/analyses", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/json"
    data = response.json()
    AnalysisResponse.model_validate(data)  # the documented schema describes the output
    return data


def lookup(document: dict[str, Any], path: tuple[str, ...]) -> Any:
    node: Any = document
    for key in path:
        node = node[key]
    return node


def as_masked(values: list[Any], shape: tuple[int, ...]) -> np.ma.MaskedArray:
    """JSON series (null for undefined samples) as a masked float array."""
    mask = np.array([v is None for v in values])
    filled = [np.zeros(shape) if v is None else v for v in values]
    data = np.asarray(filled, dtype=float).reshape((len(values), *shape))
    return np.ma.MaskedArray(
        data, mask=np.broadcast_to(mask.reshape((-1,) + (1,) * len(shape)), data.shape)
    )


@pytest.fixture(scope="module")
def report(client: TestClient) -> dict[str, Any]:
    return post(client, REPORT_EXAMPLE)


@pytest.fixture(scope="module")
def core_report() -> AnalysisResult:
    return report_core.core_report()


def test_report_example_has_every_group(report: dict[str, Any]) -> None:
    assert list(report) == list(GROUPS)
    assert len(report["time"]) == REPORT_SAMPLES
    assert report["time"][-1] == REPORT_TIME_STOP


@pytest.mark.parametrize("series", SERIES, ids=lambda s: s.name)
def test_every_series_equals_the_core_result_exactly(
    report: dict[str, Any], core_report: AnalysisResult, series: Any
) -> None:
    # JSON floats round-trip exactly, so the service adds no error at all.
    expected = core_report.series.masked(series.name)
    got = as_masked(lookup(report, series.path), expected.shape[1:])
    np.testing.assert_array_equal(np.ma.getmaskarray(got), np.ma.getmaskarray(expected))
    np.testing.assert_array_equal(got.filled(0.0), expected.filled(0.0))


def test_consistency_matches_the_core_report(
    report: dict[str, Any], core_report: AnalysisResult
) -> None:
    consistency = report["consistency"]
    expected = core_report.consistency
    assert consistency["consistent"] is expected.consistent is True
    assert consistency["velocity"]["max_rel"] == expected.velocity.max_rel
    assert consistency["acceleration"]["samples"] == expected.acceleration.samples
    assert consistency["tolerance"] == expected.tolerance
    assert consistency["orthonormality"]["passed"] is True
    assert consistency["degenerate"] == []
    assert set(consistency["position"]) == {
        "max_abs", "max_rel", "rms", "at_time", "tolerance", "passed", "samples",
    }  # fmt: skip
    derivatives = consistency["derivatives"]
    assert derivatives["mothership"]["method"] == "complex_step"
    assert [o["order"] for o in derivatives["mothership"]["orders"]] == [1, 2, 3, 4]
    assert [o["order"] for o in derivatives["mav_relative"]["orders"]] == [1, 2, 3]
    assert derivatives["mav_acceleration"]["passed"] is True
    identities = consistency["identities"]
    assert set(identities["speed"]) == {"mothership", "mav_relative", "mav_transport", "mav_direct"}
    assert identities["euler_rotation"]["max_rel"] == expected.identities.euler_rotation.max_rel


def test_transport_and_direct_agree_in_the_response(report: dict[str, Any]) -> None:
    # math.md 8.6: with the corrections the two approaches agree to rounding.
    for quantity in ("velocity", "acceleration"):
        transport = np.array(report["mav"][quantity]["transport"])
        direct = np.array(report["mav"][quantity]["direct"])
        scale = np.abs(direct).max()
        np.testing.assert_allclose(transport, direct, rtol=0, atol=1e-12 * scale)


def test_left_out_time_is_the_reports_grid(client: TestClient, report: dict[str, Any]) -> None:
    body = {key: value for key, value in REPORT_EXAMPLE.items() if key != "time"}
    data = post(client, {**body, "include": ["mav"]})
    assert data["time"] == report["time"]
    assert data["mav"]["position"] == report["mav"]["position"]


def test_helix_matches_its_closed_form(client: TestClient) -> None:
    data = post(client, {**HELIX_EXAMPLE, "include": None})
    mothership = data["mothership"]
    # a = 3, b = 4: curvature a/(a^2+b^2), torsion b/(a^2+b^2), speed sqrt(a^2+b^2);
    # tolerances: a few ulps of the jet arithmetic.
    np.testing.assert_allclose(mothership["curvature"], 3 / 25, rtol=1e-12)
    np.testing.assert_allclose(mothership["torsion"], 4 / 25, rtol=1e-12)
    np.testing.assert_allclose(mothership["speed"], 5.0, rtol=1e-13)
    np.testing.assert_allclose(mothership["tangential_acceleration"], 0.0, atol=1e-12)
    np.testing.assert_allclose(mothership["normal_acceleration"], 3.0, rtol=1e-12)
    t = np.array(data["time"])
    normal = np.stack([-np.cos(t), -np.sin(t), np.zeros_like(t)], axis=1)
    np.testing.assert_allclose(mothership["frame"]["normal"], normal, atol=1e-14)
    # rbar = (0, 1, 0) is the unit normal: the MAV flies a helix of radius 2, speed sqrt(20).
    np.testing.assert_allclose(data["mav"]["speed"]["direct"], math.sqrt(20), rtol=1e-12)
    np.testing.assert_allclose(data["mav"]["speed"]["transport"], math.sqrt(20), rtol=1e-12)
    # omega = s tau T + s kappa B: Frenet components (s tau, 0, s kappa) = (0.8, 0, 0.6).
    np.testing.assert_allclose(
        data["frame_motion"]["angular_velocity_frenet"], [[0.8, 0.0, 0.6]] * t.size, atol=1e-13
    )


def test_parameters_are_substituted(client: TestClient) -> None:
    with_parameters = post(client, HELIX_EXAMPLE)
    literal = {
        **HELIX_EXAMPLE,
        "mothership": {"position": ["3*cos(t)", "3*sin(t)", "4*t"]},
        "parameters": {},
    }
    assert post(client, literal)["mothership"] == with_parameters["mothership"]


def test_include_limits_the_response_to_the_named_groups(client: TestClient) -> None:
    data = post(client, {**REPORT_EXAMPLE, "include": ["frame_motion", "consistency"]})
    assert list(data) == ["time", "frame_motion", "consistency"]
    assert set(data["frame_motion"]) == {
        "rotation", "angular_velocity", "angular_velocity_frenet",
        "angular_acceleration", "euler_angles", "euler_rates", "euler_body_rates",
    }  # fmt: skip
    assert np.array(data["frame_motion"]["rotation"]).shape == (REPORT_SAMPLES, 3, 3)


def test_explicit_time_values_are_used_as_given(client: TestClient) -> None:
    values = [0.0, 0.5, 1.25, 2.0, 3.5]
    data = post(client, {**REPORT_EXAMPLE, "time": {"values": values}, "include": ["mav"]})
    assert data["time"] == values
    assert len(data["mav"]["velocity"]["direct"]) == len(values)


def test_undefined_values_are_null_and_never_nan(client: TestClient) -> None:
    # R = (t, t^3, 0) has an inflection at t = 0: no normal, binormal, torsion there.
    body = {
        "mothership": {"position": ["t", "t**3", "0"]},
        "mav": {"position": ["1", "0", "0"]},
        "time": {"start": -1, "stop": 1, "samples": 5},
    }
    response = client.post("/v1/analyses", json=body)
    assert response.status_code == 200, response.text
    assert b"NaN" not in response.content
    assert b"Infinity" not in response.content
    data = response.json()
    AnalysisResponse.model_validate(data)
    middle = 2  # t = 0
    assert data["mothership"]["frame"]["normal"][middle] is None
    assert data["mothership"]["torsion"][middle] is None
    assert data["mothership"]["frame"]["tangent"][middle] == [1.0, 0.0, 0.0]
    assert data["frame_motion"]["rotation"][middle] is None
    assert all(v is not None for i, v in enumerate(data["mothership"]["curvature"]) if i != middle)
    degenerate = data["consistency"]["degenerate"]
    assert {"start": 0.0, "stop": 0.0, "reason": "zero_curvature", "body": "mothership",
            "samples": 1} in degenerate  # fmt: skip
