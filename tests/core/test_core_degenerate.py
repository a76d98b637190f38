"""Degenerate samples are reported as intervals and masked, never NaN or garbage."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from sympy_reference import SympyTrajectory, T
from unsteady_frames.core.analysis import analyze, iter_analysis
from unsteady_frames.core.catalogue import CATALOGUE
from unsteady_frames.core.errors import GridError, NoUsableSampleError
from unsteady_frames.core.kinematics.frenet_reference import frenet_state

pytestmark = pytest.mark.usefixtures("kernels_backend")  # the kernels, then their reference

HELIX = [3 * sp.cos(T), 3 * sp.sin(T), 4 * T]
RBAR = [sp.cos(T), sp.sin(2 * T), sp.cos(2 * T)]


def _all_series(result):
    """Every series of the result with its catalogue name (a masked view)."""
    for spec in CATALOGUE:
        yield spec.name, result.series.masked(spec.name)


def _assert_no_nan(result):
    for name, value in _all_series(result):
        assert np.isfinite(np.ma.getdata(value)).all(), name


def _intervals(result, body=None):
    return [
        (i.reason, i.start, i.stop, i.samples)
        for i in result.consistency.degenerate
        if body is None or i.body == body
    ]


def test_straight_mothership_has_no_usable_sample():
    line = SympyTrajectory([T, 2 * T, 3 * T])
    with pytest.raises(NoUsableSampleError, match="zero_curvature"):
        analyze(line, SympyTrajectory(RBAR), np.linspace(0, 1, 11))


def test_stationary_mothership_has_no_usable_sample():
    still = SympyTrajectory([sp.Integer(1), sp.Integer(2), sp.Integer(3)])
    with pytest.raises(NoUsableSampleError, match="zero_speed"):
        analyze(still, SympyTrajectory(RBAR), np.linspace(0, 1, 11))


def test_inflection_point_is_reported_and_masked():
    # R'' = 0 at t = 0: the curvature vanishes there and B flips sign across it.
    curve = SympyTrajectory([T, T**3, T**4 + T])
    t = np.linspace(-1.0, 1.0, 21)
    result = analyze(curve, SympyTrajectory(RBAR), t)
    assert _intervals(result, "mothership") == [("zero_curvature", 0.0, 0.0, 1)]
    assert np.ma.getmaskarray(result.mothership.frame.binormal)[10].all()
    assert not np.ma.getmaskarray(result.mothership.frame.binormal)[9].any()
    assert np.ma.getmaskarray(result.mav.velocity.direct)[10].all()
    assert result.mothership.curvature[10] == 0.0  # kappa itself is defined: zero
    assert np.ma.is_masked(result.mothership.torsion[10])
    assert result.mothership.frame.binormal[9, 2] * result.mothership.frame.binormal[11, 2] < 0
    assert result.consistency.consistent
    assert result.consistency.velocity.samples == 20
    _assert_no_nan(result)


def test_stop_of_the_mothership_is_reported_as_zero_speed():
    curve = SympyTrajectory([T**2, T**3, T**4])
    t = np.linspace(-1.0, 1.0, 21)
    result = analyze(curve, SympyTrajectory(RBAR), t)
    assert _intervals(result, "mothership") == [("zero_speed", 0.0, 0.0, 1)]
    assert np.ma.is_masked(result.mothership.tangential_acceleration[10])
    assert result.mothership.speed[10] == 0.0
    _assert_no_nan(result)


def test_straight_relative_motion_masks_only_the_relative_frame():
    result = analyze(
        SympyTrajectory(HELIX), SympyTrajectory([T, 0 * T, 0 * T]), np.linspace(0, 3, 31)
    )
    assert _intervals(result, "mav_relative") == [("zero_curvature", 0.0, 3.0, 31)]
    assert np.ma.count_masked(result.mav_relative.frame.binormal) == 31 * 3
    assert np.ma.count_masked(result.mav.velocity.transport) == 0
    assert np.ma.count_masked(result.mav_relative.normal_acceleration) == 0
    assert result.consistency.consistent
    _assert_no_nan(result)


def test_planar_mothership_makes_the_euler_angles_singular():
    # B = k everywhere: sin(theta) = 0, phi and psi undefined; theta = 0 is defined.
    circle = SympyTrajectory([sp.cos(T), sp.sin(T), sp.Integer(0)])
    result = analyze(circle, SympyTrajectory(RBAR), np.linspace(0, 3, 31))
    assert _intervals(result, "mothership") == [("euler_singularity", 0.0, 3.0, 31)]
    fm = result.frame_motion
    assert np.ma.count_masked(fm.euler_angles.phi) == 31
    assert np.ma.count_masked(fm.euler_angles.psi) == 31
    assert np.allclose(fm.euler_angles.theta, 0.0)
    assert np.ma.count_masked(fm.euler_angles.theta) == 0
    assert np.ma.count_masked(fm.angular_velocity.euler) == 31 * 3
    assert result.consistency.angular_velocity.samples == 0
    assert any("Euler" in w for w in result.consistency.warnings)
    assert result.consistency.velocity.max_rel < 1e-12
    _assert_no_nan(result)


def test_non_finite_expression_values_are_reported_and_masked():
    rbar = SympyTrajectory([sp.log(T), sp.Integer(0), sp.Integer(1)])
    result = analyze(SympyTrajectory(HELIX), rbar, np.linspace(0, 2, 21))
    assert ("not_finite", 0.0, 0.0, 1) in _intervals(result, "mav_relative")
    assert np.ma.getmaskarray(result.mav.position)[0].all()
    assert not np.ma.getmaskarray(result.mav.position)[1:].any()
    assert result.consistency.consistent
    _assert_no_nan(result)


def test_zero_speed_threshold_is_invariant_to_units():
    # Same curve in km and hours instead of m and s: same flags, scaled values.
    t = np.linspace(-1.0, 1.0, 21)
    base = analyze(SympyTrajectory([T**2, T**3, T**4]), SympyTrajectory(RBAR), t)
    scaled_t = t * 3600.0
    u = T / 3600
    scaled = analyze(
        SympyTrajectory([1e-3 * u**2, 1e-3 * u**3, 1e-3 * u**4]),
        SympyTrajectory([1e-3 * sp.cos(u), 1e-3 * sp.sin(2 * u), 1e-3 * sp.cos(2 * u)]),
        scaled_t,
    )
    assert [(i.reason, i.samples) for i in scaled.consistency.degenerate] == [
        (i.reason, i.samples) for i in base.consistency.degenerate
    ]
    assert np.allclose(scaled.mothership.curvature * 1e-3, base.mothership.curvature, rtol=1e-9)


@pytest.mark.parametrize(
    ("grid", "message"),
    [
        (np.array([]), "nonempty"),
        (np.array([0.0, 1.0, 1.0]), "sample 2"),
        (np.array([0.0, 2.0, 1.0]), "strictly increasing"),
        (np.array([0.0, np.nan]), "finite"),
        (np.zeros((2, 2)), "1-D"),
    ],
)
def test_bad_grids_are_rejected_with_the_offending_sample(grid, message):
    with pytest.raises(GridError, match=message):
        analyze(SympyTrajectory(HELIX), SympyTrajectory(RBAR), grid)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_short_grids_keep_every_check(n):
    # The stencils are taken at t +- h from the trajectory, not from the grid.
    result = analyze(SympyTrajectory(HELIX), SympyTrajectory(RBAR), np.linspace(0.0, 2.0, n))
    report = result.consistency
    assert report.consistent
    assert report.degenerate == []
    assert report.derivatives.mav_acceleration.samples == n
    assert report.derivatives.mothership.method == "central_difference"
    assert all(c.samples == n for c in report.derivatives.mothership.orders)


def test_a_chunk_wholly_inside_a_degenerate_stretch_is_not_an_error():
    # rbar = log(t) is not finite for t <= 0: the first chunk has no usable sample.
    rbar = SympyTrajectory([sp.log(T), sp.Integer(0), sp.Integer(1)])
    t = np.linspace(-2.0, 2.0, 40)
    chunks = list(iter_analysis(SympyTrajectory(HELIX), rbar, t, chunk_size=10))
    assert chunks[0].consistency.velocity.samples == 0
    assert chunks[-1].consistency.velocity.samples == 10
    assert np.ma.count_masked(chunks[0].mav.position) == 30


SPIRAL = ["exp(t)*cos(t)", "exp(t)*sin(t)", "t"]


@pytest.mark.parametrize("stop", [300.0, 360.0, 700.0])
def test_exponential_spiral_is_judged_sample_by_sample(stop):
    # The speed spans 300 decades: no sample is a stop, none is straight; the squares
    # of e^700 overflow, the scaled norms do not.  B tends to k (the curve is planar to
    # rounding), so the Euler angles become singular: that is genuine.
    from unsteady_frames.core.expressions.trajectory import compile_trajectory

    t = np.linspace(0.0, stop, 50)
    result = analyze(compile_trajectory(SPIRAL), compile_trajectory(["cos(t)", "sin(2*t)", "1"]), t)
    report = result.consistency
    assert report.consistent
    reasons = {(i.body, i.reason) for i in report.degenerate}
    assert reasons <= {("mothership", "euler_singularity")}
    assert report.velocity.samples == 50
    assert report.position.samples == 50
    assert np.ma.count_masked(result.mothership.frame.binormal) == 0
    _assert_no_nan(result)
    speed = result.mothership.speed
    # |R'(0)| = sqrt(3), |R'(t)| -> e^t sqrt(2)
    assert speed[-1] / speed[0] == pytest.approx(np.exp(stop) * np.sqrt(2 / 3), rel=1e-12)


def test_degeneracy_is_invariant_to_units_on_a_spiral_and_an_inflection():
    t = np.linspace(-1.0, 1.0, 21)
    cases = [
        ([T, T**3, T**4 + T], RBAR),
        ([sp.exp(T) * sp.cos(3 * T), sp.exp(T) * sp.sin(3 * T), T], RBAR),
    ]
    for mothership, rbar in cases:
        base = analyze(SympyTrajectory(mothership), SympyTrajectory(rbar), t)
        u = T / 3600
        scaled = analyze(
            SympyTrajectory([1e-3 * c.subs(T, u) for c in mothership]),
            SympyTrajectory([1e-3 * c.subs(T, u) for c in rbar]),
            t * 3600.0,
        )
        assert [(i.body, i.reason, i.samples) for i in scaled.consistency.degenerate] == [
            (i.body, i.reason, i.samples) for i in base.consistency.degenerate
        ]
        assert scaled.consistency.consistent
        assert base.consistency.consistent


def test_a_near_stop_is_judged_against_the_local_step():
    # R' = 2 (t - 1e-9): at t = 0 the speed is 2e-9 while it changes by 2 dt per step;
    # the neighbours, 0.1 away, move normally.
    curve = SympyTrajectory([(T - sp.Rational(1, 10**9)) ** 2, T**3, T**4])
    result = analyze(curve, SympyTrajectory(RBAR), np.linspace(-1.0, 1.0, 21))
    assert _intervals(result, "mothership") == [("zero_speed", 0.0, 0.0, 1)]
    assert result.consistency.consistent


def test_frenet_state_of_a_speed_far_below_the_float_range_is_finite_without_warnings() -> None:
    """Kappa and tau stay finite where m2 / m1^2 overflows or |c|^2 underflows."""
    d1 = np.zeros((3, 3))
    d1[:, 2] = -5.364e-184  # scaled: m1 = 5.4e-184, X'' = 0, so m2 / m1^2 = inf
    zero = np.zeros((3, 3))
    tiny_speed = frenet_state(d1, zero, zero, scale=True)
    np.testing.assert_array_equal(tiny_speed.curvature, 0.0)
    np.testing.assert_array_equal(tiny_speed.torsion, 0.0)
    along = np.tile([1.0, 0.0, 0.0], (3, 1))
    nearly_along = np.tile([1.0, 1e-170, 0.0], (3, 1))  # |c| = 1e-170: |c|^2 underflows
    jerk = np.tile([0.0, 0.0, 1.0], (3, 1))
    collinear = frenet_state(along, nearly_along, jerk, scale=True)
    np.testing.assert_allclose(collinear.curvature, 1e-170, rtol=1e-15)
    np.testing.assert_allclose(collinear.torsion, 1e170, rtol=1e-15)
