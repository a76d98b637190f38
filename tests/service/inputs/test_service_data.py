"""POST /v1/analyses with a body given as samples: fits, their report, the data rules."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

from service_checks import ok, problem
from unsteady_frames.core.examples import (
    REPORT_MAV,
    REPORT_MOTHERSHIP,
    REPORT_TIME_START,
    REPORT_TIME_STOP,
)
from unsteady_frames.core.fitting.report import ComponentFitReport
from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.requests import GROUPS

MOTHERSHIP = {"position": list(REPORT_MOTHERSHIP)}
MAV = {"position": list(REPORT_MAV)}


def report_mothership(t: np.ndarray) -> np.ndarray:
    """R(t) = (t cos t, t sin 2t, t), GS components, shape (N, 3)."""
    return np.column_stack([t * np.cos(t), t * np.sin(2 * t), t])


def report_mav(t: np.ndarray) -> np.ndarray:
    """rbar(t) = (cos t, sin 2t, cos 2t), components along T, N, B, shape (N, 3)."""
    return np.column_stack([np.cos(t), np.sin(2 * t), np.cos(2 * t)])


def samples(t: np.ndarray, position: np.ndarray) -> dict[str, Any]:
    return {"t": t.tolist(), "position": position.tolist()}


def mav_samples(n: int = 40, **fit: Any) -> dict[str, Any]:
    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, n)
    body: dict[str, Any] = {"samples": samples(t, report_mav(t))}
    if fit:
        body["fit"] = fit
    return body


def post(client: TestClient, body: dict[str, Any]) -> dict[str, Any]:
    return ok(client.post("/v1/analyses", json=body))


def series(data: dict[str, Any], *path: str) -> np.ndarray:
    node: Any = data
    for key in path:
        node = node[key]
    return np.asarray(node, dtype=float)


# ----------------------------------------------------------------------------
# fits and their report


def test_mav_samples_are_fitted_and_reported(client: TestClient) -> None:
    data = post(client, {"mothership": MOTHERSHIP, "mav": mav_samples(40)})
    assert list(data) == [*GROUPS, "fit"]
    assert list(data["fit"]) == ["mav"]
    components = data["fit"]["mav"]["components"]
    assert [c["component"] for c in components] == [0, 1, 2]
    for component in components:
        assert component["method"] == "polynomial"
        assert component["selection"]["criterion"] == "AICc"
        assert component["selection"]["chosen"] == component["degree"]
        assert component["n_points"] == 40
        assert component["time_range"] == [REPORT_TIME_START, REPORT_TIME_STOP]
        assert component["r_squared"] > 0.9999  # noiseless smooth data
    assert data["consistency"]["consistent"] is True


def test_expressions_only_have_no_fit_group(client: TestClient) -> None:
    body = {"mothership": MOTHERSHIP, "mav": MAV, "include": ["consistency", "fit"]}
    assert list(post(client, body)) == ["time", "consistency"]


def test_include_selects_the_fit_group(client: TestClient) -> None:
    body = {"mothership": MOTHERSHIP, "mav": mav_samples(30), "include": ["fit"]}
    assert list(post(client, body)) == ["time", "fit"]
    body["include"] = ["mav"]
    assert list(post(client, body)) == ["time", "mav"]


def test_spline_fit_options_reach_the_fit(client: TestClient) -> None:
    mav = mav_samples(50, method="spline", spline_degree=4, smoothing=0)
    components = post(client, {"mothership": MOTHERSHIP, "mav": mav})["fit"]["mav"]["components"]
    for component in components:
        assert (component["method"], component["degree"], component["smoothing"]) == (
            "spline",
            4,
            0.0,
        )
        assert component["max_residual"] < 1e-12  # s = 0 interpolates
        assert component["n_knots"] == len(component["knots"])


def test_samples_answer_csv_too(client: TestClient) -> None:
    body = {"mothership": MOTHERSHIP, "mav": mav_samples(30), "include": ["mav"]}
    response = client.post("/v1/analyses", json=body, headers={"accept": "text/csv"})
    assert response.status_code == 200, response.text
    lines = response.text.strip().split("\r\n")
    assert lines[0].startswith("time,mav.position.x")
    assert len(lines) == 1 + 30


# ----------------------------------------------------------------------------
# the fitted mothership against the expression


@pytest.fixture(scope="module")
def fitted_and_exact(client: TestClient) -> tuple[dict[str, Any], dict[str, Any]]:
    """Analyse the report's example with R from 200 noiseless samples, and with R's expression."""
    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 200)
    fitted_body = {
        "mothership": {
            "samples": samples(t, report_mothership(t)),
            "fit": {"method": "polynomial", "degree": "auto", "max_degree": 20},
        },
        "mav": MAV,
    }
    fitted = post(client, fitted_body)  # no time: the mothership data's own times
    exact = post(client, {"mothership": MOTHERSHIP, "mav": MAV, "time": {"values": t.tolist()}})
    return fitted, exact


def test_fitted_mothership_runs_on_the_data_times(
    fitted_and_exact: tuple[dict[str, Any], dict[str, Any]],
) -> None:
    fitted, exact = fitted_and_exact
    assert fitted["time"] == exact["time"]
    assert fitted["consistency"]["degenerate"] == []  # no extrapolation on the data's own times
    # Transport theorem and direct differentiation see the same fitted R: exact agreement.
    assert fitted["consistency"]["consistent"] is True


def test_fitted_mothership_agrees_with_the_expression_within_the_fit_error(
    fitted_and_exact: tuple[dict[str, Any], dict[str, Any]],
) -> None:
    fitted, exact = fitted_and_exact
    components = fitted["fit"]["mothership"]["components"]
    e = max(c["max_residual"] for c in components)  # the fit's error at the samples (length)
    d = max(c["degree"] for c in components)
    assert 0 < e < 1e-7
    assert d >= 15
    # r = R + Q rbar.  R's error is e; Q comes from the directions of R' and R''.  A
    # degree-d error polynomial bounded by e on an interval of length L has a
    # derivative at most M e, M = 2 d^2 / L (Markov's inequality), and |rbar| <= sqrt 2,
    # so to first order |dr| <= e + sqrt(2) M e < 2 M e.
    markov = 2 * d**2 / (REPORT_TIME_STOP - REPORT_TIME_START)
    position = np.abs(series(fitted, "mav", "position") - series(exact, "mav", "position"))
    assert position.max() <= 2 * markov * e
    # v and a need R''' and R'''' (the frame's rates): each derivative may cost up to a
    # factor M (about 130 here) of accuracy; stated bounds relative to the largest value.
    for quantity, bound in (("velocity", 1e-5), ("acceleration", 1e-4)):
        got = series(fitted, "mav", quantity, "direct")
        want = series(exact, "mav", quantity, "direct")
        scale = np.linalg.norm(want, axis=1).max()
        assert np.linalg.norm(got - want, axis=1).max() <= bound * scale, quantity


# ----------------------------------------------------------------------------
# the time grid rules


def test_no_time_with_both_bodies_fitted_uses_the_mav_data_times(client: TestClient) -> None:
    t_mothership = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 120)
    body = {
        "mothership": {"samples": samples(t_mothership, report_mothership(t_mothership))},
        "mav": mav_samples(25),
        "include": ["fit"],
    }
    data = post(client, body)
    assert data["time"] == body["mav"]["samples"]["t"]
    assert list(data["fit"]) == ["mothership", "mav"]


def test_grid_beyond_the_data_is_flagged_extrapolated_not_rejected(client: TestClient) -> None:
    body = {
        "mothership": MOTHERSHIP,
        "mav": mav_samples(40),
        "time": {"start": -1.0, "stop": REPORT_TIME_STOP + 1.0, "samples": 81},
        "include": ["mav", "consistency"],
    }
    data = post(client, body)
    extrapolated = [d for d in data["consistency"]["degenerate"] if d["reason"] == "extrapolated"]
    assert [d["body"] for d in extrapolated] == ["mav_relative", "mav_relative"]
    assert extrapolated[0]["start"] == -1.0
    assert extrapolated[0]["stop"] < REPORT_TIME_START < REPORT_TIME_STOP < extrapolated[1]["start"]
    assert extrapolated[1]["stop"] == REPORT_TIME_STOP + 1.0
    outside = sum(d["samples"] for d in extrapolated)
    t = np.linspace(-1.0, REPORT_TIME_STOP + 1.0, 81)
    assert outside == np.count_nonzero((t < REPORT_TIME_START) | (t > REPORT_TIME_STOP))
    assert any(
        f"{outside} samples lie outside the mav_relative data's time range" in w
        for w in data["consistency"]["warnings"]
    )
    assert all(v is not None for v in data["mav"]["position"])  # computed, not nulled


# ----------------------------------------------------------------------------
# derivative warnings


def test_cubic_mothership_fit_is_warned_about_the_missing_4th_derivative(
    client: TestClient,
) -> None:
    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 60)
    mothership = {"samples": samples(t, report_mothership(t)), "fit": {"degree": 3}}
    data = post(client, {"mothership": mothership, "mav": MAV, "include": ["consistency"]})
    warnings = data["consistency"]["warnings"]
    for name in ("x", "y", "z"):
        assert any(
            w.startswith(f"mothership component {name}: polynomial degree 3 makes the 4th")
            and "angular acceleration" in w
            for w in warnings
        ), warnings


def test_quadratic_mav_fit_has_no_derivative_warning(client: TestClient) -> None:
    # rbar feeds derivatives up to the 2nd only.
    data = post(client, {"mothership": MOTHERSHIP, "mav": mav_samples(40, degree=[2, 2, 2])})
    warnings = data["consistency"]["warnings"]
    assert not [w for w in warnings if "derivative" in w], warnings
    # Quadratics cannot follow sin 2t and cos 2t, though: those fits are flagged as poor.
    assert [w.split(":")[0] for w in warnings if "variance" in w] == [
        "mav component N",
        "mav component B",
    ]


def test_cubic_spline_mothership_is_warned_about_jumps(client: TestClient) -> None:
    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 60)
    fit = {"method": "spline", "spline_degree": 3}
    mothership = {"samples": samples(t, report_mothership(t)), "fit": fit}
    warnings = post(client, {"mothership": mothership, "mav": MAV})["consistency"]["warnings"]
    assert any("jumps at the knots" in w for w in warnings), warnings


# ----------------------------------------------------------------------------
# schema errors


def rejected(
    client: TestClient, mav: dict[str, Any], slug: str, field: str, fragment: str
) -> dict[str, Any]:
    """Check that ``mav`` under the report's mothership is refused (422 ``slug``) for one reason.

    The reason names ``field`` and has ``fragment`` in its message; it is returned.
    """
    response = client.post("/v1/analyses", json={"mothership": MOTHERSHIP, "mav": mav})
    [error] = problem(response, 422, slug)
    assert error["field"] == field
    assert fragment in error["message"]
    return error


@pytest.mark.parametrize(
    ("mav", "field", "fragment"),
    [
        ({**MAV, **mav_samples(10)}, "mav", "got both"),
        ({}, "mav", "got neither"),
        ({**MAV, "fit": {"degree": 3}}, "mav.fit", "applies to samples"),
        (mav_samples(10, method="cubic"), "mav.fit.method", "'polynomial' or 'spline'"),
        (mav_samples(10, smoothing=0.1), "mav.fit.smoothing", "method 'spline' only"),
        (mav_samples(10, method="spline", degree=3), "mav.fit.degree", "'polynomial' only"),
        (mav_samples(10, degree=[4, 7]), "mav.fit.degree", "at least 3 items"),
        (mav_samples(10, degree=21), "mav.fit.degree", "less than or equal to 20"),
        (mav_samples(10, degree=[4, "x", 2]), "mav.fit.degree[1]", "'auto'"),
        (mav_samples(10, degree=True), "mav.fit.degree", "valid integer"),
        (mav_samples(10, method="spline", spline_degree=6), "mav.fit.spline_degree", "5"),
        (mav_samples(10, method="spline", smoothing=-1), "mav.fit.smoothing", "0"),
        (mav_samples(10, colour="red"), "mav.fit.colour", "Extra inputs"),
        ({"samples": {"t": [0, 1], "position": [[0, 0, 0], [1, 1]]}}, "mav.samples.position[1]",
         "at least 3"),
        ({"samples": {"t": [0], "position": [[0, 0, 0], [1, 1, 1]]}}, "mav.samples.t",
         "at least 2"),
    ],
)  # fmt: skip
def test_bad_body_is_rejected_naming_the_field(
    client: TestClient, mav: dict[str, Any], field: str, fragment: str
) -> None:
    rejected(client, mav, "validation-error", field, fragment)


# ----------------------------------------------------------------------------
# data errors in inline samples


def _with(body: dict[str, Any], change: Callable[[dict[str, Any]], None]) -> dict[str, Any]:
    copy = json.loads(json.dumps(body))
    change(copy["samples"])
    return copy


def _set(part: str, index: int, value: Any) -> Callable[[dict[str, Any]], None]:
    def change(data: dict[str, Any]) -> None:
        data[part][index] = value

    return change


MAV10 = mav_samples(10)


@pytest.mark.parametrize(
    ("mav", "field", "fragment"),
    [
        (_with(MAV10, _set("t", 5, MAV10["samples"]["t"][4])), "mav.samples.t[5]",
         "a duplicate time"),
        (_with(MAV10, _set("t", 5, 0.1)), "mav.samples.t[5]", "times decrease"),
        (_with(MAV10, lambda d: d["t"].pop()), "mav.samples",
         "as many positions as times"),
        ({**MAV10, "fit": {"degree": [4, 12, 2]}}, "mav.samples",
         "component 2 needs at least 13 points for degree 12, got 10"),
        ({**mav_samples(3)}, "mav.samples", "at least 4 points for an automatic degree"),
        ({**mav_samples(4, method="spline")}, "mav.samples", "at least 6 points"),
    ],
)  # fmt: skip
def test_bad_samples_are_rejected_naming_the_entry(
    client: TestClient, mav: dict[str, Any], field: str, fragment: str
) -> None:
    error = rejected(client, mav, "invalid-data", field, fragment)
    assert "line" not in error
    assert "column" not in error


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_sample_is_rejected_naming_the_entry(client: TestClient, token: str) -> None:
    text = json.dumps({"mothership": MOTHERSHIP, "mav": MAV10})
    # Python's JSON reader accepts these tokens; JSON has none of them, nor has the service.
    position = json.dumps(MAV10["samples"]["position"][4][1])
    text = text.replace(position, token, 1)
    assert token in text
    response = client.post(
        "/v1/analyses", content=text, headers={"content-type": "application/json"}
    )
    [error] = problem(response, 400, "malformed-json")
    assert (error["field"], error["line"]) == ("body", 1)
    start = text.index(token) + 1
    assert error["column"] in (start, start + 1)  # at the token, or past its sign


# ----------------------------------------------------------------------------
# limits


@pytest.fixture(scope="module")
def small(wait_ready: Callable[[TestClient], None]) -> Iterator[TestClient]:
    """Yield an app whose data-row limit (10) is set in code, below the schema's."""
    with TestClient(create_app(Settings(max_data_rows=10, max_samples=12))) as test_client:
        wait_ready(test_client)
        yield test_client


def test_samples_over_the_row_limit_set_in_code(small: TestClient) -> None:
    response = small.post("/v1/analyses", json={"mothership": MOTHERSHIP, "mav": mav_samples(11)})
    errors = problem(response, 422, "validation-error")
    assert [e["field"] for e in errors] == ["mav.samples.t", "mav.samples.position"]
    assert "UNSTEADY_FRAMES_MAX_DATA_ROWS" in errors[0]["message"]


def test_samples_at_the_row_limit_pass(small: TestClient) -> None:
    data = post(small, {"mothership": MOTHERSHIP, "mav": mav_samples(10), "include": ["fit"]})
    assert len(data["time"]) == 10


def test_samples_over_the_schema_row_limit(client: TestClient) -> None:
    limit = Settings().max_data_rows
    t = [float(i) for i in range(limit + 1)]
    body = {"mothership": MOTHERSHIP, "mav": {"samples": {"t": t, "position": [[0, 0, 0]] * 2}}}
    response = client.post("/v1/analyses", json=body)
    errors = problem(response, 422, "validation-error")
    assert errors[0]["field"] == "mav.samples.t"
    assert "(the limit UNSTEADY_FRAMES_MAX_DATA_ROWS)" in errors[0]["message"]


def test_a_position_row_of_four_is_not_a_row_limit(client: TestClient) -> None:
    body = {"mothership": MOTHERSHIP, "mav": {"samples": {"t": [0, 1],
            "position": [[0, 0, 0], [1, 1, 1, 1]]}}}  # fmt: skip
    [error] = problem(client.post("/v1/analyses", json=body), 422, "validation-error")
    assert error["field"] == "mav.samples.position[1]"
    assert "UNSTEADY_FRAMES" not in error["message"]


def test_samples_and_fit_are_documented_with_their_limits(client: TestClient) -> None:
    schemas = client.get("/openapi.json").json()["components"]["schemas"]
    assert schemas["SamplesInput"]["properties"]["t"]["maxItems"] == Settings().max_data_rows
    assert schemas["FitOptions"]["additionalProperties"] is False
    assert set(schemas["FitOptions"]["properties"]) == {
        "method", "degree", "max_degree", "smoothing", "spline_degree"
    }  # fmt: skip
    assert "extrapolated" in schemas["AnalysisRequest"]["properties"]["time"]["description"]
    assert schemas["AnalysisResponse"]["properties"]["fit"]["$ref"] == "#/components/schemas/Fits"
    documented = set(schemas["ComponentFit"]["properties"])
    assert documented == set(ComponentFitReport.__dataclass_fields__)
