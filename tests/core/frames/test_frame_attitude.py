"""Measured attitude: a constant-rate coning motion sampled and recovered by the spline."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from direct_checks import assert_direct_matches_transport, pipeline_paths
from unsteady_frames.core.errors import DataError
from unsteady_frames.core.expressions import compile_trajectory
from unsteady_frames.core.frames.attitude import attitude_from_euler_321, attitude_from_quaternions
from unsteady_frames.core.frames.kinds import AttitudeSpec
from unsteady_frames.core.frames.outputs import frame_step

PRECESSION, SPIN, CONE = 0.7, 2.3, 0.4  # rad/time, rad/time, rad
K = np.array([0.0, 0.0, 1.0])


def coning(t: np.ndarray, time_unit: float = 1.0) -> tuple[np.ndarray, ...]:
    """Q = R3(W t) R1(beta) R3(S t): omega_gs = W k + S e3, alpha_gs = S W k x e3."""
    u = t / time_unit
    rotation = (
        Rotation.from_euler("z", PRECESSION * u[:, None])
        * Rotation.from_euler("x", CONE)
        * Rotation.from_euler("z", SPIN * u[:, None])
    )
    q = rotation.as_matrix()
    e3 = q[:, :, 2]
    omega = (PRECESSION * K + SPIN * e3) / time_unit
    alpha = SPIN * PRECESSION * np.cross(K, e3) / time_unit**2
    return rotation.as_quat(), q, omega, alpha


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Rotation angle of a^T b for stacks of rotation matrices."""
    return Rotation.from_matrix(np.einsum("nji,njk->nik", a, b)).magnitude()


@pytest.mark.parametrize("time_unit", [1.0, 3600.0])
def test_coning_is_recovered_to_the_interpolation_error(time_unit):
    interior = []
    for samples in (41, 81):
        ts = np.linspace(0.0, 4.0, samples) * time_unit
        attitude = attitude_from_quaternions(ts, coning(ts, time_unit)[0])
        assert attitude.fit.max_residual < 1e-15 * 8  # the spline passes through the samples
        # Over the whole span (the end intervals included) the error is what the
        # every-other-sample estimate says, within a factor of 4 either way.
        t = np.linspace(0.0, 4.0, 400) * time_unit
        whole = _angle(attitude.frame(t).frame_q, coning(t, time_unit)[1]).max()
        estimate = attitude.fit.interpolation_error
        assert estimate / 4 < whole < 4 * estimate
        t = np.linspace(1.0, 3.0, 200) * time_unit
        _, q, omega, alpha = coning(t, time_unit)
        frame = attitude.frame(t)
        assert frame.valid.all()
        assert not attitude.outside(t).any()
        interior.append(
            (
                _angle(frame.frame_q, q).max(),
                np.abs(frame.omega_gs - omega).max() * time_unit,
                np.abs(frame.alpha_gs - alpha).max() * time_unit**2,
            )
        )
    (a1, w1, d1), (a2, w2, d2) = interior
    # Spacing 0.1 with rates near 2.6 rad/time: away from the ends (where scipy's spline
    # has zero angular acceleration, an O(dt^2) error) a cubic's errors, and halving the
    # spacing divides the angle's by ~2^4, the rate's by ~2^3, the acceleration's by ~2^2.
    assert a1 < 1e-6
    assert w1 < 3e-5
    assert d1 < 3e-3
    assert a1 / a2 > 12
    assert w1 / w2 > 6
    assert d1 / d2 > 3


def test_euler_321_and_scalar_first_give_the_same_frame():
    ts = np.linspace(0.0, 4.0, 21)
    quaternions, q, *_ = coning(ts)
    from_quaternions = attitude_from_quaternions(ts, quaternions)
    scalar_first = attitude_from_quaternions(ts, np.roll(quaternions, 1, axis=1), scalar_first=True)
    yaw_pitch_roll = Rotation.from_quat(quaternions).as_euler("ZYX")
    from_angles = attitude_from_euler_321(ts, yaw_pitch_roll)
    t = np.linspace(0.0, 4.0, 33)
    reference = from_quaternions.orientation(t)
    assert np.abs(scalar_first.orientation(t) - reference).max() < 1e-15
    assert np.abs(from_angles.orientation(t) - reference).max() < 1e-13
    # The body-to-GS convention: Q of the samples is the coning rotation itself.
    assert np.abs(from_quaternions.orientation(ts) - q).max() < 1e-15
    # q and -q are one rotation: flipping the sign of some samples changes nothing.
    flipped = quaternions * np.where(np.arange(21) % 3 == 0, -1.0, 1.0)[:, None]
    assert np.abs(attitude_from_quaternions(ts, flipped).orientation(t) - reference).max() < 1e-15


def test_three_two_one_angles_are_yaw_pitch_roll_about_z_then_y_then_x():
    attitude = attitude_from_euler_321(np.array([0.0, 1.0]), np.array([[0.5, 0.0, 0.0]] * 2))
    q = attitude.orientation(np.array([0.5]))[0]
    assert np.allclose(q[:, 0], [np.cos(0.5), np.sin(0.5), 0.0], atol=1e-16)  # nose yawed left
    attitude = attitude_from_euler_321(np.array([0.0, 1.0]), np.array([[0.0, 0.3, 0.0]] * 2))
    q = attitude.orientation(np.array([0.5]))[0]
    assert np.allclose(q[:, 0], [np.cos(0.3), 0.0, -np.sin(0.3)], atol=1e-16)  # pitch about y


def test_times_outside_the_samples_are_flagged_as_extrapolated():
    ts = np.linspace(0.0, 4.0, 21)
    attitude = attitude_from_quaternions(ts, coning(ts)[0])
    assert attitude.outside(np.array([-0.1, 0.0, 4.0, 4.1])).tolist() == [True, False, False, True]


@pytest.mark.parametrize(
    ("times", "quaternions", "entry", "message"),
    [
        ([0.0], [[0, 0, 0, 1]], "quaternions.t", "at least 2"),
        ([0.0, 0.0], [[0, 0, 0, 1]] * 2, "quaternions.t[1]", "strictly increasing"),
        ([0.0, np.nan], [[0, 0, 0, 1]] * 2, "quaternions.t[1]", "finite"),
        ([0.0, 1.0], [[0, 0, 0, 1]], "quaternions.q", "2 rows of 4"),
        ([0.0, 1.0], [[0, 0, 0, 1], [0, 0, 0, 2]], "quaternions.q[1]", "unit quaternion"),
        ([0.0, 1.0], [[0, 0, 0, 1], [0, np.inf, 0, 1]], "quaternions.q[1][1]", "finite"),
    ],
)
def test_bad_attitude_samples_are_refused_at_their_entry(times, quaternions, entry, message):
    with pytest.raises(DataError, match=message) as caught:
        attitude_from_quaternions(np.array(times), np.array(quaternions, dtype=float))
    assert caught.value.entry == entry


@pytest.mark.parametrize(("length", "time_unit"), [(1.0, 1.0), (1e-3, 3600.0)])
def test_direct_stencil_agrees_with_the_transport_theorem_within_its_bound(length, time_unit):
    ts = np.linspace(0.0, 4.0, 41) * time_unit
    attitude = attitude_from_quaternions(ts, coning(ts, time_unit)[0])
    t = np.linspace(0.0, 4.0, 97) * time_unit
    u = t / time_unit
    # A mothership on a straight climb, the MAV circling it in body axes.
    climb = compile_trajectory([f"{length!r}*{k}*t/{time_unit!r}" for k in (1.0, 2.0, 0.5)])
    rbar = length * np.stack(
        [
            np.stack([np.cos(u), np.sin(u), np.full_like(u, 0.5)], -1),
            np.stack([-np.sin(u), np.cos(u), np.zeros_like(u)], -1) / time_unit,
            np.stack([-np.cos(u), -np.sin(u), np.zeros_like(u)], -1) / time_unit**2,
        ]
    )
    step = frame_step(AttitudeSpec(attitude, fit="interpolate"), climb, t)
    paths = pipeline_paths(step, climb.derivatives(t, 4), rbar, t)
    assert paths.frame.direct_method == "one_sided_stencil"
    assert_direct_matches_transport(paths, 1e-8)


@pytest.mark.parametrize("times", [[0.0, 1e-300, 2e-300], [0.0, 1e300, 2e300]])
def test_times_beyond_floating_point_are_refused_not_crashed(times):
    q = np.tile([0.0, 0.0, 0.0, 1.0], (3, 1))
    with pytest.raises(DataError, match="cannot be interpolated") as caught:
        attitude_from_quaternions(np.array(times), q)
    assert caught.value.entry == "quaternions.t"
