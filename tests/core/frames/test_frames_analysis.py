"""Every frame kind through the analysis: consistent, at two scales, flagged where undefined."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.errors import NoUsableSampleError
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
from unsteady_frames.core.expressions import compile_trajectory
from unsteady_frames.core.frames import (
    AttitudeSpec,
    BishopSpec,
    FlightPathSpec,
    attitude_from_quaternions,
)

REPORT_GRID = np.linspace(0.0, 2.0 * np.pi, 100)


def _coning(times: np.ndarray, hour: float = 1.0) -> np.ndarray:
    u = times[:, None] / hour
    rotation = (
        Rotation.from_euler("z", 0.7 * u)
        * Rotation.from_euler("x", 0.4)
        * Rotation.from_euler("z", 2.3 * u)
    )
    return rotation.as_quat()


def _specs(hour: float = 1.0):
    samples = np.linspace(-0.5, 7.0, 80) * hour
    attitude = attitude_from_quaternions(samples, _coning(samples, hour))
    return {
        "flight_path": FlightPathSpec(),
        "bishop": BishopSpec(),
        "attitude": AttitudeSpec(attitude),
    }


def _scaled(components: tuple[str, ...], length: float, hour: float) -> list[str]:
    return [f"{length!r}*({c.replace('t', f'(t/{hour!r})')})" for c in components]


@pytest.mark.parametrize("kind", ["flight_path", "bishop", "attitude"])
@pytest.mark.parametrize(("length", "hour"), [(1.0, 1.0), (1e-3, 3600.0)], ids=["m-s", "km-h"])
def test_report_example_is_consistent_in_every_frame_at_both_scales(kind, length, hour):
    mothership = compile_trajectory(_scaled(REPORT_MOTHERSHIP, length, hour))
    mav = compile_trajectory(_scaled(REPORT_MAV, length, hour))
    result = analyze(mothership, mav, REPORT_GRID * hour, frame=_specs(hour)[kind])
    report = result.consistency
    failed = [c for c in report.identities.comparisons() if not c.passed]
    assert report.consistent, (report.velocity, report.acceleration, failed)
    assert report.degenerate == []
    assert report.frame is not None
    assert report.frame.kind == kind
    exact = kind == "flight_path"
    assert report.frame.direct_method == ("jets" if exact else report.frame.direct_method)
    # Jets are exact (1e-9 and rounding); stencils within their bounds, near 1e-8 at worst.
    assert report.velocity.max_rel < (1e-13 if exact else 1e-9)
    assert report.acceleration.max_rel < (1e-13 if exact else 1e-7)
    assert report.velocity.tolerance == (1e-9 if exact else report.velocity.tolerance)
    assert report.acceleration.tolerance < 1e-5
    # The mothership's own curve kinematics do not depend on the frame (Frenet runs
    # on the compiled kernels, the other kinds on numpy: equal to rounding).
    frenet = analyze(mothership, mav, REPORT_GRID * hour)
    np.testing.assert_allclose(
        result.mothership.curvature, frenet.mothership.curvature, rtol=1e-14, atol=0.0
    )
    np.testing.assert_allclose(
        result.mothership.frame.normal, frenet.mothership.frame.normal, rtol=0.0, atol=1e-14
    )


def test_straight_and_level_flight_with_an_orbiting_mav_in_the_flight_path_frame():
    # The mothership flies along x at 50 m/s, 100 m up; the MAV circles it at 20 m,
    # 0.5 rad/s, in its forward-left-up axes.  Frenet is undefined everywhere here.
    mothership = compile_trajectory(["50*t", "0", "100"])
    mav = compile_trajectory(["20*cos(t/2)", "20*sin(t/2)", "0"])
    t = np.linspace(0.0, 10.0, 41)
    with pytest.raises(NoUsableSampleError):
        analyze(mothership, mav, t)
    result = analyze(mothership, mav, t, frame=FlightPathSpec())
    assert result.consistency.consistent
    # Level flight: e3 = k, so the 3-1-3 angles of the frame are singular (theta = 0).
    reasons = {(i.body, i.reason) for i in result.consistency.degenerate}
    assert reasons == {("mothership", "zero_curvature"), ("mothership", "euler_singularity")}
    c, s = np.cos(t / 2), np.sin(t / 2)
    expected_r = np.stack([50 * t + 20 * c, 20 * s, np.full_like(t, 100.0)], -1)
    expected_v = np.stack([50 - 10 * s, 10 * c, np.zeros_like(t)], -1)
    expected_a = np.stack([-5 * c, -5 * s, np.zeros_like(t)], -1)
    mav_gs = result.mav
    assert np.abs(mav_gs.position - expected_r).max() < 1e-12
    for way in ("transport", "direct"):
        assert np.abs(getattr(mav_gs.velocity, way) - expected_v).max() < 1e-13
        assert np.abs(getattr(mav_gs.acceleration, way) - expected_a).max() < 1e-13
    assert np.abs(result.frame_motion.angular_velocity.darboux).max() == 0.0


def test_vertical_stretch_is_flagged_for_the_flight_path_frame_only():
    # R' = (1 - t^2, 0, 1): vertical... never; R' = (t, 0, 1) is vertical at t = 0.
    mothership = compile_trajectory(["t**2/2", "0", "t"])
    mav = compile_trajectory(["1", "0", "0"])
    t = np.linspace(-1.0, 1.0, 21)
    result = analyze(mothership, mav, t, frame=FlightPathSpec())
    flagged = [(i.body, i.reason, i.start, i.stop) for i in result.consistency.degenerate]
    assert ("mothership", "vertical_track", 0.0, 0.0) in flagged
    assert np.ma.getmaskarray(result.mav.position)[10].all()
    assert not np.ma.getmaskarray(result.mav.position)[:10].any()
    assert result.consistency.consistent


def test_bishop_runs_through_an_inflection_where_frenet_is_undefined():
    mothership = compile_trajectory(["t", "t**3", "0"])  # planar, inflection at t = 0
    mav = compile_trajectory(["0", "1", "0"])
    t = np.linspace(-1.0, 1.0, 21)
    frenet = analyze(mothership, mav, t)
    flagged = [
        (i.body, i.reason) for i in frenet.consistency.degenerate if i.body != "mav_relative"
    ]
    assert ("mothership", "zero_curvature") in flagged
    assert np.ma.getmaskarray(frenet.mav.position)[10].all()
    bishop = analyze(mothership, mav, t, frame=BishopSpec(initial_normal=(0.0, 0.0, 1.0)))
    assert bishop.consistency.consistent
    assert not np.ma.getmaskarray(bishop.mav.position).any()
    # Planar curve, e2 started along the plane's normal: it stays there (omega along z).
    e2 = bishop.frame_motion.rotation[:, 1, :]  # rows of G are e1, e2, e3
    assert np.abs(e2 - [0.0, 0.0, 1.0]).max() < 1e-12
    frame = bishop.consistency.frame
    assert frame is not None
    assert frame.normal_source == "initial_normal"
    assert frame.start == -1.0


def test_attitude_outside_its_samples_is_flagged_and_warned():
    samples = np.linspace(1.0, 5.0, 41)
    attitude = AttitudeSpec(attitude_from_quaternions(samples, _coning(samples)))
    mothership = compile_trajectory(REPORT_MOTHERSHIP)
    mav = compile_trajectory(REPORT_MAV)
    result = analyze(mothership, mav, REPORT_GRID, frame=attitude)
    flagged = {(i.body, i.reason) for i in result.consistency.degenerate}
    assert flagged == {("mothership", "attitude_extrapolated")}
    assert any("attitude data's time range" in w for w in result.consistency.warnings)
    fit = result.consistency.frame.attitude
    assert fit.samples == 41
    assert fit.max_residual_angle < 1e-14
    assert fit.interpolation_error < 1e-3
