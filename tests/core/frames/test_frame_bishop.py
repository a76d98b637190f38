"""The Bishop frame: closed forms (helix), Frenet up to the twist integral, inflections."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad

from direct_checks import assert_direct_matches_transport, pipeline_paths
from sympy_reference import SympyTrajectory, T
from unsteady_frames.core import degeneracy, vec
from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.examples import REPORT_MAV
from unsteady_frames.core.expressions import compile_trajectory
from unsteady_frames.core.frames import bishop_integration
from unsteady_frames.core.frames.bishop import bishop_frame
from unsteady_frames.core.frames.kinds import BishopSpec
from unsteady_frames.core.frames.outputs import frame_step
from unsteady_frames.core.kinematics.frenet_reference import frenet_state

REPORT_R = [T * sp.cos(T), T * sp.sin(2 * T), T]


def _bishop(mothership, t, initial_normal=None):
    trajectory = SympyTrajectory(mothership)
    dt = degeneracy.local_step(t)
    frame = bishop_frame(trajectory, t, initial_normal)
    d = trajectory.derivatives(t, 4)
    return frame, frame.frame(t, d, dt), d


def _helix_frenet(a: float, b: float, t: np.ndarray) -> tuple[np.ndarray, ...]:
    c = np.hypot(a, b)
    tangent = np.stack([-a * np.sin(t), a * np.cos(t), np.full_like(t, b)], -1) / c
    normal = np.stack([-np.cos(t), -np.sin(t), np.zeros_like(t)], -1)
    binormal = np.stack([b * np.sin(t), -b * np.cos(t), np.full_like(t, a)], -1) / c
    return tangent, normal, binormal


@pytest.mark.parametrize(("a", "b"), [(3.0, 4.0), (1.0, 0.2), (2.0, -1.0)])
def test_helix_bishop_frame_turns_against_frenet_at_the_rate_s_tau(a, b):
    # Convention (math.md section 10): e2 = cos(theta) N + sin(theta) B, e3 = T x e2,
    # theta' = -s tau = -b / sqrt(a^2 + b^2), theta = 0 at the start (Frenet N there).
    t = np.linspace(-1.0, 12.0, 131)
    frame, solution, _ = _bishop([a * sp.cos(T), a * sp.sin(T), b * T], t)
    assert frame.normal_source == "frenet_normal"
    assert frame.start == t[0]
    tangent, normal, binormal = _helix_frenet(a, b, t)
    theta = -(b / np.hypot(a, b)) * (t - t[0])
    e2 = np.cos(theta)[:, None] * normal + np.sin(theta)[:, None] * binormal
    # The integration at rtol 1e-12 over ~15 rad of turning: its own bound, far below 1e-8.
    assert frame.integration_error < 1e-8
    assert np.abs(solution.frame_q[:, :, 1] - e2).max() < max(frame.integration_error, 1e-12)
    assert np.abs(solution.frame_q[:, :, 0] - tangent).max() < 1e-15
    # omega = s kappa B exactly (no twist about T), alpha = s kappa B' = -s kappa s tau N.
    c2 = a * a + b * b
    assert np.abs(solution.omega_gs - (a / np.sqrt(c2)) * binormal).max() < 1e-15
    assert np.abs(solution.alpha_gs + (a * b / c2) * normal).max() < 1e-15


def _assert_orthonormal(q: np.ndarray, tolerance: float = 1e-15 * 4) -> None:
    gram = np.einsum("nki,nkj->nij", q, q)
    assert np.abs(gram - np.eye(3)).max() < tolerance
    assert np.abs(np.linalg.det(q) - 1.0).max() < tolerance


def test_report_example_agrees_with_frenet_up_to_the_twist_integral():
    t = np.linspace(0.0, 2.0 * np.pi, 100)
    frame, solution, d = _bishop(REPORT_R, t)
    assert solution.valid.all()
    assert frame.normal_source == "frenet_normal"
    _assert_orthonormal(solution.frame_q)
    tangent = solution.frame_q[:, :, 0]
    # omega . T = 0 (no twist), and omega is T x T'.
    assert np.abs(vec.dot(solution.omega_gs, tangent)).max() < 1e-15 * 8
    # theta(t) = -int s tau from the start, by adaptive quadrature of sympy's s tau.
    r = sp.Matrix(REPORT_R)
    d1, d2, d3 = r.diff(T), r.diff(T, 2), r.diff(T, 3)
    c = d1.cross(d2)
    s_tau = sp.lambdify(T, sp.sqrt(d1.dot(d1)) * c.dot(d3) / c.dot(c), "math")
    steps = [quad(s_tau, a, b, epsabs=1e-15, epsrel=1e-14)[0] for a, b in itertools.pairwise(t)]
    theta = -np.concatenate([[0.0], np.cumsum(steps)])
    state = frenet_state(d[1], d[2], d[3])
    e2 = np.cos(theta)[:, None] * state.normal + np.sin(theta)[:, None] * state.binormal
    # The quadrature is good to ~1e-13; the integration to its bound (a few 1e-10).
    assert np.abs(solution.frame_q[:, :, 1] - e2).max() < frame.integration_error + 1e-12


def test_frame_is_continuous_through_an_inflection_where_frenet_flips():
    # R' x R'' = 0 at t = 0; Frenet's N and B flip sign there, the Bishop frame does not.
    t = np.linspace(-1.0, 1.0, 41)
    _frame, solution, d = _bishop([T, T**3, T**4 / 5], t)
    assert solution.valid.all()
    state = frenet_state(d[1], d[2], d[3])
    jump = np.linalg.norm(state.normal[21] - state.normal[19])
    assert jump > 1.9
    step = np.linalg.norm(np.diff(solution.frame_q, axis=0), axis=1).max()
    # Each column moves by at most |omega| dt (+ rounding) between samples 0.05 apart.
    omega = np.linalg.norm(solution.omega_gs, axis=1).max()
    assert step < 1.01 * omega * 0.05 + 1e-12
    _assert_orthonormal(solution.frame_q)
    assert np.abs(vec.dot(solution.omega_gs, solution.frame_q[:, :, 0])).max() < 1e-15


def test_straight_leg_keeps_its_start_and_defaults_to_gs_z_then_gs_x():
    t = np.linspace(0.0, 3.0, 7)
    frame, solution, _ = _bishop([T, 2 * T, T / 2], t)
    assert frame.normal_source == "gs_z"
    assert solution.valid.all()
    tangent = np.array([1.0, 2.0, 0.5]) / np.sqrt(5.25)
    z = np.array([0.0, 0.0, 1.0]) - 0.5 / np.sqrt(5.25) * tangent
    assert np.allclose(solution.frame_q[:, :, 1], z / np.linalg.norm(z), atol=1e-15)
    assert np.abs(solution.omega_gs).max() == 0.0
    vertical, solution, _ = _bishop([sp.Integer(1), sp.Integer(2), T], t)
    assert vertical.normal_source == "gs_x"
    assert np.allclose(solution.frame_q[:, :, 1], [1.0, 0.0, 0.0], atol=1e-16)


def test_given_initial_normal_is_projected_onto_the_normal_plane():
    t = np.linspace(0.0, 3.0, 7)
    frame, solution, _ = _bishop([T, sp.Integer(0), sp.Integer(0)], t, np.array([5.0, 0.0, 5.0]))
    assert frame.normal_source == "initial_normal"
    assert np.allclose(solution.frame_q[:, :, 1], [0.0, 0.0, 1.0], atol=1e-16)
    assert np.allclose(solution.frame_q[:, :, 2], [0.0, -1.0, 0.0], atol=1e-16)


@pytest.mark.parametrize(
    ("normal", "message"),
    [
        ((2.0, 0.0, 1e-4), "within 1 mrad"),
        ((0.0, 0.0, 0.0), "not all zero"),
        ((np.inf, 0, 1), "finite"),
    ],
)
def test_unusable_initial_normals_are_refused(normal, message):
    with pytest.raises(FrameError, match=message) as caught:
        _bishop([T, sp.Integer(0), sp.Integer(0)], np.linspace(0, 1, 3), np.array(normal))
    assert caught.value.field == "frame.initial_normal"


def test_start_is_the_first_moving_sample():
    # R' = 0 at t = 0 (a start from rest): flagged; the frame starts at the next sample.
    t = np.linspace(0.0, 2.0, 21)
    frame, solution, _ = _bishop([T**2, T**3, T**2 / 2], t)
    assert frame.start == t[1]
    assert dict(solution.reasons)["zero_speed"].tolist() == [True] + [False] * 20
    assert np.isfinite(solution.frame_q).all()


def test_integration_beyond_its_budget_is_refused(monkeypatch):
    monkeypatch.setattr(bishop_integration, "MAX_EVALUATIONS", 500)
    spin = compile_trajectory(["cos(50*t)", "sin(50*t)", "t"])
    t = np.linspace(0.0, 10.0, 11)
    frame = bishop_frame(spin, t)
    with pytest.raises(FrameError, match="more than 500 evaluations"):
        frame.orientation(t)


@pytest.mark.parametrize("units", ["m-s", "km-h"])
def test_direct_stencil_agrees_with_the_transport_theorem_within_its_bound(units):
    length, hour = (1.0, 1.0) if units == "m-s" else (1e-3, 3600.0)
    u = T / hour
    t = np.linspace(0.0, 2.0 * np.pi, 100) * hour
    mothership = SympyTrajectory([length * c.subs(T, u) for c in REPORT_R])
    mav = compile_trajectory(
        [f"{length!r}*({c.replace('t', f'(t/{hour!r})')})" for c in REPORT_MAV]
    )
    step = frame_step(BishopSpec(), mothership, t)
    paths = pipeline_paths(step, mothership.derivatives(t, 4), mav.derivatives(t, 2), t)
    assert paths.frame.direct_method == "central_stencil"
    # The integration's error (rtol 1e-12) turns the frame by a slowly varying angle:
    # a measured 1e-10 (v) and 1.4e-8 (a) relative; the bounds stay within 1e-6.
    assert_direct_matches_transport(paths, 5e-8)
    position = paths.transport.position_gs
    assert np.abs(paths.direct.position_gs - position).max() < 1e-14 * np.abs(position).max()


def test_frame_is_invariant_to_units_of_length_and_time():
    t = np.linspace(0.0, 2.0 * np.pi, 40)
    _, base, _ = _bishop(REPORT_R, t)
    u = T / 3600
    _, scaled, _ = _bishop([1e-3 * c.subs(T, u) for c in REPORT_R], t * 3600.0)
    assert scaled.valid.all()
    assert np.abs(scaled.frame_q - base.frame_q).max() < 1e-9
    assert (
        np.abs(scaled.omega_gs * 3600.0 - base.omega_gs).max() < 1e-12 * np.abs(base.omega_gs).max()
    )
