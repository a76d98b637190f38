"""Identities of math.md that every result must satisfy."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import sympy as sp

from sympy_reference import SympyTrajectory, T
from unsteady_frames.core.analysis import analyze, check_consistency, iter_analysis
from unsteady_frames.core.catalogue import CATALOGUE
from unsteady_frames.core.kinematics.direct_reference import frame_jet

pytestmark = pytest.mark.usefixtures("kernels_backend")  # the kernels, then their reference

R_EXPR = [T * sp.cos(T), T * sp.sin(2 * T), T]
RBAR_EXPR = [sp.cos(T), sp.sin(2 * T), sp.cos(2 * T)]
GRID = np.linspace(0.0, 2.0 * np.pi, 100)


@pytest.fixture(scope="module")
def trajectories():
    return SympyTrajectory(R_EXPR), SympyTrajectory(RBAR_EXPR)


@pytest.fixture(scope="module")
def result(trajectories, kernels_backend):
    return analyze(*trajectories, GRID)


def test_frenet_serret_formulas_hold_against_exact_frame_derivatives(trajectories, result):
    # T', N', B' from jets of the frame (exact), against s kappa N, -s kappa T + s tau B, -s tau N.
    ms = result.mothership
    dq = frame_jet(trajectories[0].derivatives(GRID, 4), order=1).derivatives_q()[1]
    s_kappa = (ms.speed * ms.curvature).data[:, None]
    s_tau = (ms.speed * ms.torsion).data[:, None]
    tangent, normal, binormal = ms.frame.tangent.data, ms.frame.normal.data, ms.frame.binormal.data
    scale = np.abs(dq).max()
    assert np.abs(dq[..., 0] - s_kappa * normal).max() < 1e-13 * scale
    assert np.abs(dq[..., 1] - (-s_kappa * tangent + s_tau * binormal)).max() < 1e-13 * scale
    assert np.abs(dq[..., 2] - (-s_tau * normal)).max() < 1e-13 * scale


def test_rotation_is_orthonormal_and_proper(result):
    g = result.frame_motion.rotation.data
    assert np.abs(np.einsum("nik,njk->nij", g, g) - np.eye(3)).max() < 1e-15 * 8
    assert np.abs(np.linalg.det(g) - 1.0).max() < 1e-14


def test_rotation_rows_are_the_frame(result):
    g = result.frame_motion.rotation.data
    ms = result.mothership
    assert np.array_equal(g[:, 0], ms.frame.tangent.data)
    assert np.array_equal(g[:, 1], ms.frame.normal.data)
    assert np.array_equal(g[:, 2], ms.frame.binormal.data)


def test_darboux_vector_has_no_normal_component(result):
    omega_frenet = result.frame_motion.angular_velocity_frenet
    assert np.all(omega_frenet[:, 1] == 0.0)
    # And G omega_gs reproduces the Frenet components.
    g = result.frame_motion.rotation.data
    mapped = np.einsum("nij,nj->ni", g, result.frame_motion.angular_velocity.darboux.data)
    assert np.abs(mapped - omega_frenet.data).max() < 1e-13 * np.abs(omega_frenet).max()


def test_euler_rate_angular_velocity_equals_darboux(result):
    fm = result.frame_motion
    delta = np.linalg.norm(fm.angular_velocity.euler - fm.angular_velocity.darboux, axis=-1)
    # sin(theta) >= 0.089 on this grid: at most ~11x rounding amplification.
    assert delta.max() < 1e-12 * np.linalg.norm(fm.angular_velocity.darboux, axis=-1).max()


def test_euler_angles_rebuild_g(result):
    fm = result.frame_motion
    phi, theta, psi = fm.euler_angles.phi.data, fm.euler_angles.theta.data, fm.euler_angles.psi.data

    def r3(a):
        c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
        return np.stack(
            [np.stack([c, s, z], -1), np.stack([-s, c, z], -1), np.stack([z, z, o], -1)], -2
        )

    def r1(a):
        c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
        return np.stack(
            [np.stack([o, z, z], -1), np.stack([z, c, s], -1), np.stack([z, -s, c], -1)], -2
        )

    rebuilt = r3(psi) @ r1(theta) @ r3(phi)
    assert np.abs(rebuilt - fm.rotation.data).max() < 1e-14
    assert (theta >= 0).all()
    assert (theta <= np.pi).all()
    # math.md section 7: the smallest sin(theta) on the report grid is 0.089, at t = 2 pi.
    assert np.sin(theta).min() == pytest.approx(0.089, abs=5e-4)
    assert np.argmin(np.sin(theta)) == 99


def test_minimum_sine_between_velocity_and_acceleration_matches_math_md(trajectories):
    # math.md section 7: the smallest sine is 0.094 near t = 4.71 (on the continuous
    # curve; the 100-sample grid's nearest sample, t = 4.697, has 0.103).
    fine = np.linspace(0.0, 2.0 * np.pi, 100_001)
    d = trajectories[0].derivatives(fine, 2)
    sine = np.linalg.norm(np.cross(d[1], d[2]), axis=-1) / (
        np.linalg.norm(d[1], axis=-1) * np.linalg.norm(d[2], axis=-1)
    )
    assert sine.min() == pytest.approx(0.0945, abs=5e-4)
    assert fine[np.argmin(sine)] == pytest.approx(4.71, abs=0.01)


def test_chunked_analysis_equals_whole_grid_analysis(trajectories, result):
    chunked = analyze(*trajectories, GRID, chunk_size=7)
    for spec in CATALOGUE:
        a, b = result.series.data(spec.name), chunked.series.data(spec.name)
        assert np.array_equal(a, b), spec.name
        assert np.array_equal(result.series.valid(spec.name), chunked.series.valid(spec.name))
    for name in ("velocity", "acceleration", "position"):
        _assert_same_comparison(
            getattr(chunked.consistency, name), getattr(result.consistency, name)
        )
    derivatives = zip(
        chunked.consistency.derivatives.comparisons(),
        result.consistency.derivatives.comparisons(),
        strict=True,
    )
    for part, whole in derivatives:
        assert part.samples == whole.samples
        assert part.passed
        assert whole.passed


def _assert_same_comparison(part, whole):
    # The sums of squares are folded in another order: the rms may differ in its last bits.
    assert dataclasses.replace(part, rms=0.0) == dataclasses.replace(whole, rms=0.0)
    assert part.rms == pytest.approx(whole.rms, rel=1e-12)


def test_streamed_report_equals_the_analysis_report(trajectories, result):
    report = check_consistency(*trajectories, GRID, chunk_size=16)
    _assert_same_comparison(report.velocity, result.consistency.velocity)
    _assert_same_comparison(report.angular_velocity, result.consistency.angular_velocity)
    assert report.orthonormality == result.consistency.orthonormality
    assert report.consistent


def test_iter_analysis_yields_chunks_covering_the_grid(trajectories):
    chunks = list(iter_analysis(*trajectories, GRID, chunk_size=30))
    assert [c.time.size for c in chunks] == [30, 30, 30, 10]
    assert all(c.consistency.consistent for c in chunks)


def test_euler_body_rates_equal_the_darboux_frenet_components(result):
    fm = result.frame_motion
    scale = np.abs(fm.angular_velocity_frenet).max()
    assert np.abs(fm.euler_body_rates - fm.angular_velocity_frenet).max() < 1e-12 * scale
    mapped = np.einsum("nji,nj->ni", fm.rotation.data, fm.euler_body_rates.data)
    assert np.abs(mapped - fm.angular_velocity.euler.data).max() < 1e-13 * scale


def test_euler_rates_match_finite_differences_of_the_unwrapped_angles(trajectories):
    # Independent of the analytic rates: central differences of the angles on a fine grid.
    t = np.linspace(0.5, 5.5, 20_001)
    fm = analyze(*trajectories, t).frame_motion
    h = t[1] - t[0]
    for angle, rate in (
        (fm.euler_angles.phi, fm.euler_rates.phi),
        (fm.euler_angles.theta, fm.euler_rates.theta),
        (fm.euler_angles.psi, fm.euler_rates.psi),
    ):
        numeric = np.gradient(np.unwrap(angle.data), h)
        # O(h^2) with h = 2.5e-4: the error is below 1e-4 of the largest rate.
        assert np.abs(numeric[1:-1] - rate.data[1:-1]).max() < 1e-4 * np.abs(rate).max()
