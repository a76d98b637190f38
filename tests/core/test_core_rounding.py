"""The Frenet jets' rounding bounds (core/kinematics/rounding_*.py) and their tolerances."""

from __future__ import annotations

import numpy as np
import pytest

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.expressions import compile_trajectory
from unsteady_frames.core.kinematics import rounding_reference
from unsteady_frames.core.kinematics.rounding_reference import EPS
from unsteady_frames.core.kinematics.steps import frenet_rate_bounds

pytestmark = pytest.mark.usefixtures("kernels_backend")  # the kernels, then their reference

GRID = np.linspace(-2.0, 2.0, 41)
FLOOR = 1e-9
SAFETY = 10.0


def _helix(a: float, b: float, t: np.ndarray) -> np.ndarray:
    """R to R'''' of (a cos t, a sin t, b t), shape (5, N, 3)."""
    d = np.empty((5, t.size, 3))
    for k in range(5):
        d[k, :, 0] = a * np.cos(t + k * np.pi / 2)
        d[k, :, 1] = a * np.sin(t + k * np.pi / 2)
        d[k, :, 2] = b * t if k == 0 else (b if k == 1 else 0.0)
    return d


@pytest.mark.parametrize(
    "bounds",
    [
        frenet_rate_bounds,
        rounding_reference.frenet_rate_bounds,
        lambda d: frenet_rate_bounds(d, False),
    ],
    ids=["scaled", "numpy", "unscaled"],
)
@pytest.mark.parametrize("scale", [1e-50, 1.0, 1e50])
def test_helix_bounds_have_their_closed_form(bounds, scale):
    # |R'| = c, |R''| = |R'''| = |R''''| = a; |R' x R''| = |R' x R''''| = a c,
    # |R' x R'''| = a b, |R'' x R'''| = a^2 (c = sqrt(a^2 + b^2)).
    a, b = 2.0, 0.5
    c = np.hypot(a, b)
    first, second = bounds(_helix(a, b, np.linspace(0.0, 6.0, 7)) * scale)
    if scale != 1.0:  # the scaled way also far outside the float range of the products
        far = frenet_rate_bounds(_helix(a, b, np.linspace(0.0, 6.0, 7)) * scale**4)
        np.testing.assert_allclose(far, (first, second), rtol=1e-14)
    lam = a / c + b / c
    mu = a / c + (a / c + 1.0)
    np.testing.assert_allclose(first, 2.0 * EPS * lam, rtol=1e-14)
    np.testing.assert_allclose(second, EPS * (6.0 * lam**2 + 2.0 * mu), rtol=1e-14)


def _mothership_near_an_inflection(delta: float) -> list[str]:
    """Return a planar curve whose R'' passes through 0 near t = delta (the grid has t = 0)."""
    return ["0", f"(t - {delta})**3 + sin(t/4)", "t"]


@pytest.mark.parametrize("rbar", [["0", "0", "1"], ["1", "2*t", "3"]])
def test_near_an_inflection_the_exact_comparisons_pass_within_their_bound(rbar):
    # Before the bound these were "inconsistent" from 1e-4 to 3e-6 of the inflection
    # (acceleration max_rel 2.5e-9 to 8.7e-6 against a fixed 1e-9).
    worst = 0.0
    for delta in [1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6]:
        mothership = compile_trajectory(_mothership_near_an_inflection(delta))
        report = analyze(mothership, compile_trajectory(rbar), GRID).consistency
        assert report.consistent, delta
        assert report.degenerate == [] or all(d.body == "mav_relative" for d in report.degenerate)
        for agreement in (report.velocity, report.acceleration, report.angular_velocity):
            bound = (agreement.tolerance - FLOOR) / SAFETY  # max bound / max |reference|
            # within the bound itself, without the safety factor
            assert agreement.max_rel <= FLOOR / SAFETY + bound, (delta, agreement)
            worst = max(worst, agreement.max_rel / bound)
    assert worst > 0.1  # not loose: some sample comes within 10x of its bound


def test_the_bound_stays_far_below_the_floor_on_the_report_example():
    from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP

    report = analyze(
        compile_trajectory(REPORT_MOTHERSHIP),
        compile_trajectory(REPORT_MAV),
        np.linspace(0.0, 2.0 * np.pi, 100),
    ).consistency
    for agreement in (report.velocity, report.acceleration, report.angular_velocity):
        assert FLOOR < agreement.tolerance < 1.001 * FLOOR


@pytest.mark.parametrize(("error", "consistent"), [(0.0, True), (1e-3, False)])
def test_near_an_inflection_a_wrong_acceleration_is_still_caught(error, consistent, monkeypatch):
    # 3e-6 from the inflection the tolerance of a is at its widest in the sweep (4e-4
    # relative); an error of 1e-3 of |a| in the transport path's a still fails.
    import dataclasses

    from unsteady_frames.core import kernels
    from unsteady_frames.core.kinematics import transport_reference

    monkeypatch.setenv(kernels.BACKEND_VARIABLE, "numpy")  # the numpy steps, patched here
    original = transport_reference.transport_kinematics

    def transport(mothership, frame_q, rbar, rotation):  # type: ignore[no-untyped-def]
        right = original(mothership, frame_q, rbar, rotation)
        a = right.acceleration_gs
        wrong = a + error * np.linalg.norm(a, axis=-1, keepdims=True) * np.array([1.0, 0, 0])
        return dataclasses.replace(right, acceleration_gs=wrong)

    monkeypatch.setattr(transport_reference, "transport_kinematics", transport)
    mothership = compile_trajectory(_mothership_near_an_inflection(3e-6))
    report = analyze(mothership, compile_trajectory(["1", "2*t", "3"]), GRID).consistency
    assert report.acceleration.tolerance < 1e-3
    assert report.acceleration.passed is consistent
    assert report.consistent is consistent


def _inflection_at_zero(span: float):  # type: ignore[no-untyped-def]
    t = np.linspace(-span, span, 41)  # R'' = (0, 6t, 0): zero at the middle sample
    mothership = compile_trajectory(["0", "t**3 + 0.25*t", "t"])
    return analyze(mothership, compile_trajectory(["0", "0", "1"]), t).consistency


def test_a_wide_tolerance_says_where_its_bound_peaks():
    report = _inflection_at_zero(1e-3)  # |a| itself is 3e-4 at the samples next to it
    assert report.consistent
    assert 1e-5 < report.acceleration.tolerance < 1e-3
    (warning,) = [w for w in report.warnings if w.startswith("acceleration:")]
    assert "compared only to 0.00089 relative" in warning
    assert "t=-5.0000000000000023e-05" in warning  # the sample next to the inflection
    assert not any(w.startswith("velocity:") for w in report.warnings)  # 1.1e-9


def test_a_bound_that_leaves_no_digit_fails_the_check():
    # Scaled to 1e-100 in time the same curve turns at 1e100 rad per unit: float64's
    # bound on Q'' exceeds |a| itself, so nothing is verified, and the report says so.
    report = _inflection_at_zero(1e-100)
    assert not report.consistent
    for name in ("velocity", "acceleration", "angular_velocity"):
        agreement = getattr(report, name)
        assert (agreement.tolerance, agreement.passed) == (1.0, False)
        (warning,) = [w for w in report.warnings if w.startswith(f"{name}:")]
        assert "not verified (the check fails)" in warning


def test_the_largest_bound_and_its_time_survive_chunks_and_nan():
    from unsteady_frames.core.consistency import ComparisonAccumulator

    t = np.array([0.0, 1.0, 2.0])
    value = reference = np.ones((3, 3))
    valid = np.ones(3, dtype=bool)
    first, second = ComparisonAccumulator(), ComparisonAccumulator()
    first.add(t, value, reference, valid, bound=np.array([1e-12, 3e-12, 2e-12]))
    second.add(t + 3.0, value, reference, valid, bound=np.array([5e-13, 1e-12, 0.0]))
    first.merge(second)
    assert (first.bound_max, first.bound_time) == (3e-12, 1.0)
    assert first.finish_with_bound(1e-9).tolerance == pytest.approx(1e-9 + 10 * 3e-12 / np.sqrt(3))
    second.add(t, value, reference, valid, bound=np.array([0.0, np.nan, 1.0]))
    first.merge(second)
    assert np.isnan(first.bound_max)
    assert first.bound_time == 1.0
    assert first.finish_exact(1e-9).passed is False
    assert first.finish_exact(1e-9).tolerance == 1.0
