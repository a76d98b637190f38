"""The derivative checks on fitted data: the method each kind of fit gets, and its power."""

from __future__ import annotations

import numpy as np
import pytest

from unsteady_frames.core import analyze, fit_polynomial, fit_spline
from unsteady_frames.core.samples import validate_samples

DATA_T = np.linspace(0.0, 2.0 * np.pi, 60)
R = np.stack([DATA_T * np.cos(DATA_T), DATA_T * np.sin(2 * DATA_T), DATA_T], -1)
RBAR = np.stack([np.cos(DATA_T), np.sin(2 * DATA_T), np.cos(2 * DATA_T)], -1)
OFF_GRID = np.linspace(0.0, 2.0 * np.pi, 97)


def _fits(kind: str):  # type: ignore[no-untyped-def]
    ms, rb = validate_samples(DATA_T, R), validate_samples(DATA_T, RBAR)
    if kind == "polynomial":
        return fit_polynomial(ms, [8, 8, 1]), fit_polynomial(rb, 8)
    degree = 5 if kind == "quintic spline" else 3
    return fit_spline(ms, degree=degree), fit_spline(rb, degree=degree)


METHOD = {
    "polynomial": "complex_step",
    "quintic spline": "one_sided_difference",
    "cubic spline": "one_sided_difference",
}


@pytest.mark.parametrize("kind", METHOD)
@pytest.mark.parametrize("grid", [DATA_T, OFF_GRID], ids=["on the knots", "between"])
def test_fitted_bodies_pass_their_derivative_checks(kind, grid):
    report = analyze(*_fits(kind), grid).consistency
    assert report.consistent
    for body in (report.derivatives.mothership, report.derivatives.mav_relative):
        assert body.method == METHOD[kind]
        assert all(c.samples == grid.size for c in body.orders)
    motion = report.derivatives
    assert motion.mav_velocity.max_rel < 1e-7
    assert motion.mav_acceleration.max_rel < 1e-6


@pytest.mark.parametrize("kind", METHOD)
@pytest.mark.parametrize("order", [1, 2, 3])
def test_a_fitted_derivative_one_percent_off_is_caught(kind, order, monkeypatch):
    mothership, mav = _fits(kind)
    right = type(mothership).derivatives.__get__(mothership)

    def derivatives(t, k):  # type: ignore[no-untyped-def]
        out = right(t, k)
        if k >= order:
            out[order] *= 1.01
        return out

    monkeypatch.setattr(mothership, "derivatives", derivatives)
    report = analyze(mothership, mav, OFF_GRID).consistency
    assert not report.consistent
    assert not report.derivatives.mothership.orders[order - 1].passed


def test_a_kink_inside_a_stencil_is_left_out_with_a_warning_not_failed():
    # abs() is not analytic: real stencils; the sample at t = 3 is 1e-4 from the kink,
    # inside t +- 2h, where the two Richardson levels disagree at first order.
    from unsteady_frames.core.examples import REPORT_MAV
    from unsteady_frames.core.expressions.trajectory import compile_trajectory

    mothership = compile_trajectory(["t*cos(t)", "abs(t - 3.0001)*t", "t"])
    report = analyze(mothership, compile_trajectory(REPORT_MAV), np.linspace(0, 6, 61)).consistency
    assert report.consistent
    assert report.derivatives.mothership.method == "central_difference"
    assert report.derivatives.mothership.orders[0].samples == 60
    assert any("not smooth" in w for w in report.warnings)


@pytest.mark.parametrize(
    ("mav_relative", "grid", "largest_tolerance"),
    [
        # 1e236 at t = 1.84, overflows from t = 1.9 on: checked where finite (1e-7 before)
        (["exp(exp(exp(t)))", "0", "0"], np.linspace(0.0, 6.28, 100), 1e-4),
        # fl(3 t) alone is off by 2.4e-7 there: a second difference of r cannot check a,
        # and its tolerance says so (it passed before only on a noisy reference's size)
        (["cos(3*t)", "sin(3*t)", "0.1*t"], np.linspace(1e9, 1e9 + 6.28, 200), np.inf),
    ],
    ids=["exp(exp(exp(t)))", "t near 1e9"],
)
def test_an_ill_conditioned_correct_analysis_is_consistent(mav_relative, grid, largest_tolerance):
    """The stencils' bounds include the evaluation's conditioning in t (a false alarm before)."""
    from unsteady_frames.core.expressions.trajectory import compile_trajectory

    helix = compile_trajectory(["2*cos(t)", "2*sin(t)", "t/2"])
    report = analyze(helix, compile_trajectory(mav_relative), grid).consistency
    assert report.consistent
    acceleration = report.derivatives.mav_acceleration
    assert acceleration.samples >= 30
    assert acceleration.tolerance < largest_tolerance
