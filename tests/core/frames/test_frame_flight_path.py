"""The flight-path frame against a sympy derivation at 30 digits, and its degeneracies."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from direct_checks import pipeline_paths
from frame_reference import T, evaluate_motion, flight_path_frame, mav_motion
from sympy_reference import SympyTrajectory
from unsteady_frames.core import degeneracy
from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.frames.flight_path import flight_path_derivatives, unit_up
from unsteady_frames.core.frames.flight_path import flight_path_frame as core_flight_path
from unsteady_frames.core.frames.kinds import FlightPathSpec
from unsteady_frames.core.frames.outputs import frame_step

REPORT_R = [T * sp.cos(T), T * sp.sin(2 * T), T]
REPORT_RBAR = [sp.cos(T), sp.sin(2 * T), sp.cos(2 * T)]
CLIMB_R = [T + T**2 / 4, 2 * (T + T**2 / 4), (T + T**2 / 4) / 2]  # straight, accelerating
ORBIT_RBAR = [5 * sp.cos(T), 5 * sp.sin(T), sp.Integer(0)]  # the MAV circling the mothership


def _relative(x: np.ndarray, reference: np.ndarray) -> float:
    return float(np.abs(x - reference).max() / np.abs(reference).max())


def _solve(mothership, t, up=None):
    d = SympyTrajectory(mothership).derivatives(t, 4)
    k = None if up is None else unit_up(np.asarray(up, dtype=float))
    return d, core_flight_path(d, degeneracy.local_step(t), up=k)


@pytest.mark.parametrize(
    ("mothership", "up"),
    [(REPORT_R, None), (REPORT_R, (0.3, -0.2, 1.0)), (CLIMB_R, None)],
    ids=["report", "report-tilted-up", "straight-climb"],
)
def test_frame_omega_alpha_match_a_30_digit_sympy_derivation(mothership, up):
    t = np.linspace(0.0, 2.0 * np.pi, 100)
    _d, frame = _solve(mothership, t, up)
    assert frame.valid.all()
    assert frame.reasons == ()
    picks = np.array([0, 17, 50, 74, 99])
    q_ref, omega_ref, alpha_ref = flight_path_frame(mothership, up or (0, 0, 1)).evaluate(t[picks])
    # Closed forms a few dozen flops deep: rounding only.
    assert np.abs(frame.frame_q[picks] - q_ref).max() < 1e-15 * 4
    if np.abs(omega_ref).max() < 1e-30:  # the straight leg: the frame does not turn
        assert np.abs(frame.omega_gs).max() < 1e-15
        assert np.abs(frame.alpha_gs).max() < 1e-15
    else:
        assert _relative(frame.omega_gs[picks], omega_ref) < 1e-14
        assert _relative(frame.alpha_gs[picks], alpha_ref) < 1e-13


@pytest.mark.parametrize(
    ("mothership", "rbar"),
    [(REPORT_R, REPORT_RBAR), (CLIMB_R, ORBIT_RBAR)],
    ids=["report", "straight-climb-orbit"],
)
def test_transport_and_jets_give_the_sympy_motion(mothership, rbar):
    t = np.linspace(0.0, 2.0 * np.pi, 100)
    trajectory = SympyTrajectory(mothership)
    rb = SympyTrajectory(rbar).derivatives(t, 2)
    step = frame_step(FlightPathSpec(), trajectory, t)
    paths = pipeline_paths(step, trajectory.derivatives(t, 4), rb, t)
    picks = np.array([0, 17, 50, 74, 99])
    reference = evaluate_motion(
        mav_motion(mothership, rbar, flight_path_frame(mothership)), t[picks]
    )
    r_ref, v_ref, a_ref = reference
    assert paths.frame.valid.all()
    assert paths.frame.direct_method == "jets"
    assert paths.velocity_bound is None
    assert _relative(paths.direct.position_gs[picks], r_ref) < 1e-14
    for path in (paths.transport, paths.direct):
        assert _relative(path.velocity_gs[picks], v_ref) < 1e-13
        assert _relative(path.acceleration_gs[picks], a_ref) < 1e-12


def test_level_flight_axes_are_forward_left_up():
    t = np.linspace(0.0, 1.0, 5)
    _, frame = _solve([3 * T, 4 * T, sp.Integer(100)], t)
    q = frame.frame_q
    assert np.allclose(q[:, :, 0], [0.6, 0.8, 0.0], atol=1e-16)
    assert np.allclose(q[:, :, 1], [-0.8, 0.6, 0.0], atol=1e-16)  # left of the track
    assert np.allclose(q[:, :, 2], [0.0, 0.0, 1.0], atol=1e-16)  # up
    assert np.abs(frame.omega_gs).max() == 0.0


def test_an_up_vector_pointing_down_turns_the_frame_about_the_track():
    t = np.linspace(0.0, 2.0, 11)
    _, upward = _solve(REPORT_R, t)
    _, downward = _solve(REPORT_R, t, up=(0.0, 0.0, -2.0))
    assert np.allclose(downward.frame_q[:, :, 0], upward.frame_q[:, :, 0], atol=1e-16)
    assert np.allclose(downward.frame_q[:, :, 1:], -upward.frame_q[:, :, 1:], atol=1e-15)
    assert np.allclose(downward.omega_gs, upward.omega_gs, atol=1e-14)


def test_vertical_track_and_stop_are_reported():
    t = np.linspace(-1.0, 1.0, 21)
    _, vertical = _solve([sp.Integer(0), sp.Integer(1), T], t)
    assert not vertical.valid.any()
    assert [name for name, _ in vertical.reasons] == ["vertical_track"]
    # R' = (2t, 3t^2, 1 + 2t) - (0, 0, 1) ... stops at t = 0 only.
    _, stop = _solve([T**2, T**3, T**2], t)
    reasons = dict(stop.reasons)
    assert list(reasons) == ["zero_speed"]
    assert np.flatnonzero(reasons["zero_speed"]).tolist() == [10]
    assert np.isfinite(stop.frame_q).all()
    assert np.isfinite(stop.alpha_gs).all()
    assert stop.valid.sum() == 20


def test_nearly_vertical_is_judged_by_the_sine_against_up():
    # Track at 0.5 mrad from vertical: flagged; at 2 mrad: defined.
    t = np.linspace(0.0, 1.0, 3)
    _, steep = _solve([5e-4 * T, sp.Integer(0), T], t)
    _, climb = _solve([2e-3 * T, sp.Integer(0), T], t)
    assert not steep.valid.any()
    assert climb.valid.all()


@pytest.mark.parametrize("up", [(0.0, 0.0, 0.0), (np.nan, 0.0, 1.0), (1.0, 2.0)])
def test_unusable_up_vectors_are_refused(up):
    with pytest.raises(FrameError, match="up") as caught:
        unit_up(np.asarray(up, dtype=float))
    assert caught.value.field == "frame.up"


def test_frame_is_invariant_to_units_of_length_and_time():
    # The report's example in km and hours: same frame and flags, rates over 3600.
    t = np.linspace(0.0, 2.0 * np.pi, 50)
    _, base = _solve(REPORT_R, t)
    u = T / 3600
    _, scaled = _solve([1e-3 * c.subs(T, u) for c in REPORT_R], t * 3600.0)
    assert scaled.valid.all()
    assert np.abs(scaled.frame_q - base.frame_q).max() < 1e-13
    assert _relative(scaled.omega_gs * 3600.0, base.omega_gs) < 1e-12
    assert _relative(scaled.alpha_gs * 3600.0**2, base.alpha_gs) < 1e-12


def test_jets_of_the_frame_match_its_sympy_derivatives():
    t = np.linspace(0.3, 5.0, 7)
    d = SympyTrajectory(REPORT_R).derivatives(t, 4)
    q = flight_path_derivatives(d, 2)
    reference = flight_path_frame(REPORT_R)
    q_matrix = sp.Matrix.hstack(*reference.columns)
    second = sp.lambdify(T, q_matrix.diff(T, 2), "numpy")
    expected = np.stack([np.array(second(x), dtype=float) for x in t])
    assert _relative(q[2], expected) < 1e-13
