"""The core against closed forms (helix) and an independent sympy derivation."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from sympy_reference import SympyMav, SympyTrajectory, T, relative_error
from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
from unsteady_frames.core.expressions.trajectory import compile_trajectory

pytestmark = pytest.mark.usefixtures("kernels_backend")  # the kernels, then their reference

REPORT_R = [T * sp.cos(T), T * sp.sin(2 * T), T]
REPORT_RBAR = [sp.cos(T), sp.sin(2 * T), sp.cos(2 * T)]
REPORT_GRID = np.linspace(0.0, 2.0 * np.pi, 100)


@pytest.fixture(scope="module")
def report_result(kernels_backend):
    return analyze(SympyTrajectory(REPORT_R), SympyTrajectory(REPORT_RBAR), REPORT_GRID)


@pytest.mark.parametrize(("a", "b"), [(3.0, 4.0), (1.0, 0.1), (0.5, 7.0)])
def test_helix_curvature_torsion_and_frame_rotation_match_closed_forms(a, b):
    helix = SympyTrajectory([a * sp.cos(T), a * sp.sin(T), b * T])
    rbar = SympyTrajectory([sp.Integer(1), sp.Integer(0), sp.Integer(0)])
    t = np.linspace(-2.0, 5.0, 57)
    result = analyze(helix, rbar, t)
    ms = result.mothership
    # Rounding only: every quantity is a few flops from exact derivatives.
    assert np.allclose(ms.speed, np.hypot(a, b), rtol=1e-13, atol=0)
    assert np.allclose(ms.curvature, a / (a**2 + b**2), rtol=1e-12, atol=0)
    assert np.allclose(ms.torsion, b / (a**2 + b**2), rtol=1e-12, atol=0)
    assert np.allclose(ms.tangential_acceleration, 0.0, atol=1e-13 * a)
    assert np.allclose(ms.normal_acceleration, a, rtol=1e-12)
    # The helix frame turns about k at unit rate: omega = (0, 0, 1), alpha = 0.
    omega = result.frame_motion.angular_velocity.darboux
    assert np.allclose(omega, [0.0, 0.0, 1.0], atol=1e-12)
    assert np.allclose(result.frame_motion.angular_acceleration, 0.0, atol=1e-12)
    expected_frenet = [b / np.hypot(a, b), 0.0, a / np.hypot(a, b)]
    assert np.allclose(result.frame_motion.angular_velocity_frenet, expected_frenet, atol=1e-13)
    # rbar = (1, 0, 0) sits one unit ahead along T: r = R + T.
    tangent = np.stack([-a * np.sin(t), a * np.cos(t), np.full_like(t, b)], axis=-1) / np.hypot(
        a, b
    )
    helix_r = np.stack([a * np.cos(t), a * np.sin(t), b * t], axis=-1)
    assert relative_error(result.mav.position.data, helix_r + tangent) < 1e-13


def test_helix_normal_points_to_the_axis():
    helix = SympyTrajectory([3 * sp.cos(T), 3 * sp.sin(T), 4 * T])
    t = np.linspace(0.0, 6.0, 31)
    result = analyze(helix, SympyTrajectory([sp.Integer(0)] * 3), t)
    inward = -np.stack([np.cos(t), np.sin(t), np.zeros_like(t)], axis=-1)
    assert np.allclose(result.mothership.frame.normal, inward, atol=1e-14)


def test_report_example_transport_and_direct_match_a_sympy_derivation(report_result):
    reference = SympyMav(REPORT_R, REPORT_RBAR)
    index = np.array([0, 17, 50, 74, 99])  # t = 0, near 1.08, 3.2, 4.7 (tightest turn), 2 pi
    r_ref, v_ref, a_ref = reference.evaluate(REPORT_GRID[index])
    mav = report_result.mav
    # Both approaches are exact; float64 rounding through ~100 flops: 1e-10 is generous.
    assert relative_error(mav.position.data[index], r_ref) < 1e-12
    assert relative_error(mav.velocity.transport.data[index], v_ref) < 1e-10
    assert relative_error(mav.velocity.direct.data[index], v_ref) < 1e-10
    assert relative_error(mav.acceleration.transport.data[index], a_ref) < 1e-10
    assert relative_error(mav.acceleration.direct.data[index], a_ref) < 1e-10


def test_report_example_consistency_report_is_clean(report_result):
    report = report_result.consistency
    assert report.consistent
    assert report.velocity.samples == report.acceleration.samples == 100
    assert report.velocity.max_rel < 1e-10
    assert report.acceleration.max_rel < 1e-10
    assert report.angular_velocity.max_rel < 1e-10
    assert report.orthonormality.max_deviation < 1e-14
    assert abs(report.orthonormality.det_min - 1) < 1e-14
    assert report.degenerate == []
    assert report.position.max_rel < 1e-15
    # Central differences of r at t +- h, t +- 2h, h ~ 1e-3: near 1e-10, within 1e-7.
    for check in (report.derivatives.mav_velocity, report.derivatives.mav_acceleration):
        assert check.passed
        assert check.max_rel < 1e-9
        assert check.tolerance < 3e-7
    # sympy_reference trajectories have no complex evaluation: the real 5-point stencil.
    for body in (report.derivatives.mothership, report.derivatives.mav_relative):
        assert body.method == "central_difference"
        assert all(c.passed and c.max_rel < 1e-11 and c.samples == 100 for c in body.orders)
    assert all(c.passed and c.max_rel < 1e-14 for c in report.identities.comparisons())


def test_report_example_compiled_derivatives_pass_the_complex_step_to_rounding():
    ms, mav = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    report = analyze(ms, mav, REPORT_GRID).consistency
    for body in (report.derivatives.mothership, report.derivatives.mav_relative):
        assert body.method == "complex_step"
        assert all(c.passed and c.max_rel < 1e-15 and c.samples == 100 for c in body.orders)


def test_report_example_has_no_undefined_value(report_result):
    for group in (report_result.mothership, report_result.mav_relative, report_result.mav):
        for name, value in vars(group).items():
            if isinstance(value, np.ndarray):
                assert np.ma.count_masked(value) == 0, name
                assert np.isfinite(np.ma.getdata(value)).all(), name


def test_report_example_intrinsic_mav_kinematics_agree_between_approaches(report_result):
    transport = report_result.mav.approach("transport")
    direct = report_result.mav.approach("direct")
    for name in ("speed", "tangential_acceleration", "normal_acceleration"):
        x, y = getattr(transport, name), getattr(direct, name)
        assert np.abs(x - y).max() <= 1e-10 * np.abs(y).max(), name


def test_report_example_mav_relative_is_the_curve_rbar(report_result):
    rel = report_result.mav_relative
    t = REPORT_GRID
    speed = np.sqrt(np.sin(t) ** 2 + 4 * np.cos(2 * t) ** 2 + 4 * np.sin(2 * t) ** 2)
    assert np.allclose(rel.speed, speed, rtol=1e-14)
    assert np.allclose(rel.position, np.stack([np.cos(t), np.sin(2 * t), np.cos(2 * t)], -1))
