"""Reference v and a of the MAV from its position r evaluated near each sample.

r = R + Q rbar is composed again at t +- h, t +- 2h (central differences,
Richardson-extrapolated) or, where a body or the frame is a spline, at
t, t + h, ..., t + 5h inside one piece (one-sided).  Shapes: v and a (N, 3),
bounds (N,), GS components, the data's length and time units.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.stencils.arithmetic import (
    EPS,
    EVALUATION_ULPS,
    FORWARD,
    FORWARD_SECOND,
    ROUGH_RTOL,
    SECOND_DERIVATIVE_STEP,
    piece_step,
    power_of_two,
    spline_knots,
    stencil_values,
    time_conditioning,
)
from unsteady_frames.core.trajectory import FloatArray, Trajectory

Orientation = Callable[[FloatArray, FloatArray], FloatArray]
"""Times (M,) and R, R', R'' there (3, M, 3) to a frame Q (M, 3, 3), GS components."""


def position_from_inputs(mothership: FloatArray, rbar: FloatArray) -> FloatArray:
    """R = R + T rbar_T + N rbar_N + B rbar_B from R, R', R'' and rbar.

    A third composition, sharing neither the transport theorem's nor the
    direct path's code.  Shapes: mothership (3, ..., 3), rbar (..., 3).
    """
    with np.errstate(all="ignore"):  # stencil times where a body is not finite: left out
        u, _ = vec.scaled(mothership[1])
        w, _ = vec.scaled(mothership[2])
        tangent = u / vec.norm(u)[..., None]
        c = vec.cross(u, w)
        binormal = c / vec.norm(c)[..., None]
        normal = vec.cross(binormal, tangent)
        return (
            mothership[0, ...]
            + rbar[..., 0:1] * tangent
            + rbar[..., 1:2] * normal
            + rbar[..., 2:3] * binormal
        )


@dataclass(frozen=True)
class MotionReference:
    """Central differences of r(t +- h), t +- 2h: v and a, shape (N, 3), with bounds (N,)."""

    velocity: FloatArray
    velocity_bound: FloatArray
    acceleration: FloatArray
    acceleration_bound: FloatArray
    valid: np.ndarray
    rough: np.ndarray | None = None
    """Where the stencil was finite but not smooth (left out of ``valid``)."""


def motion_reference(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    position: FloatArray,
    scale: FloatArray,
    *,
    orientation: Orientation | None = None,
    frame_knots: FloatArray | None = None,
) -> MotionReference:
    """V and a of the MAV from r evaluated at t +- h, t +- 2h.

    Where a body is a spline (whose higher derivatives jump at its knots),
    one-sided stencils on t, t +- h, ..., t +- 5h inside one piece instead.

    Parameters
    ----------
    mothership, mav_relative : Trajectory
    t : ndarray, shape (N,)
    position : ndarray, shape (N, 3)
        r(t) from :func:`position_from_inputs` on the consumed derivatives.
    scale : ndarray, shape (N,)
        Time scale of r at each sample; ``h = eps^(1/6) scale``.
    orientation : callable, optional
        The mothership's frame Q (M, 3, 3) at times (M,) given R, R', R'' there
        (3, M, 3); left out, the Frenet frame (:func:`position_from_inputs`).
    frame_knots : ndarray, optional
        Times where that frame is only piecewise smooth (an attitude spline's samples).
    """
    knots = [
        k
        for k in (spline_knots(mothership), spline_knots(mav_relative), frame_knots)
        if k is not None
    ]
    h = SECOND_DERIVATIVE_STEP * scale
    if knots:
        return _one_sided_motion(
            mothership, mav_relative, t, position, h, np.unique(np.concatenate(knots)), orientation
        )
    h = power_of_two(h)
    offsets = np.array([-2.0, -1.0, 1.0, 2.0])
    m2, m1, p1, p2 = _positions(
        mothership, mav_relative, t[None, :] + offsets[:, None] * h[None, :], orientation
    )
    h1 = h[:, None]
    with np.errstate(all="ignore"):
        v3 = (p1 - m1) / (2.0 * h1)
        v5 = (4.0 * v3 - (p2 - m2) / (4.0 * h1)) / 3.0
        a3 = (p1 - 2.0 * position + m1) / h1**2
        a5 = (-p2 + 16.0 * p1 - 30.0 * position + 16.0 * m1 - m2) / (12.0 * h1**2)
        magnitude = np.maximum.reduce([vec.norm(v) for v in (m2, m1, position, p1, p2)])
        rounding = EVALUATION_ULPS * EPS * magnitude + time_conditioning(t, 2.0 * h, vec.norm(v5))
        velocity_bound = 1.5 * rounding / h + vec.norm(v5 - v3) * SECOND_DERIVATIVE_STEP**2
        acceleration_bound = (64.0 / 12.0) * rounding / h**2 + vec.norm(
            a5 - a3
        ) * SECOND_DERIVATIVE_STEP**2
        rough = (vec.norm(v5 - v3) > ROUGH_RTOL * vec.norm(v5) + 10.0 * rounding / h) | (
            vec.norm(a5 - a3) > ROUGH_RTOL * vec.norm(a5) + 100.0 * rounding / h**2
        )
    return _motion(np.stack([m2, m1, p1, p2]), v5, a5, velocity_bound, acceleration_bound, rough)


def _positions(
    mothership: Trajectory,
    mav_relative: Trajectory,
    times: FloatArray,
    orientation: Orientation | None = None,
) -> FloatArray:
    """Compose r at the stencil times (J, N), shape (J, N, 3), in the Frenet or the given frame."""
    ms = stencil_values(mothership, times, 2)  # (J, 3, N, 3)
    rb = stencil_values(mav_relative, times, 0)[:, 0]  # (J, N, 3)
    if orientation is None:
        return position_from_inputs(np.moveaxis(ms, 1, 0), rb)
    j, n = times.shape
    with np.errstate(all="ignore"):
        stack = np.moveaxis(ms, 1, 0).reshape(3, j * n, 3)
        finite = np.asarray(np.isfinite(stack).all(axis=(0, 2)), dtype=bool)
        q = orientation(times.reshape(-1), np.where(finite[None, :, None], stack, 0.0))
        r = stack[0] + vec.columns_times(q, rb.reshape(j * n, 3))
    return np.where(finite[:, None], r, np.nan).reshape(j, n, 3)


def _motion(
    values: FloatArray,
    velocity: FloatArray,
    acceleration: FloatArray,
    velocity_bound: FloatArray,
    acceleration_bound: FloatArray,
    rough: np.ndarray | None = None,
) -> MotionReference:
    stacked = np.concatenate([values, velocity[None], acceleration[None]])
    finite = np.asarray(np.isfinite(stacked).all(axis=0).all(axis=1))
    valid = finite if rough is None else finite & ~rough
    return MotionReference(
        velocity=np.where(valid[:, None], velocity, 0.0),
        velocity_bound=np.where(valid, velocity_bound, 0.0),
        acceleration=np.where(valid[:, None], acceleration, 0.0),
        acceleration_bound=np.where(valid, acceleration_bound, 0.0),
        valid=valid,
        rough=None if rough is None else finite & rough,
    )


def _one_sided_motion(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    position: FloatArray,
    h: FloatArray,
    knots: FloatArray,
    orientation: Orientation | None = None,
) -> MotionReference:
    step = piece_step(t, h, knots)
    offsets = np.arange(1.0, 6.0)
    times = t[None, :] + offsets[:, None] * step[None, :]
    values = np.concatenate(
        [position[None], _positions(mothership, mav_relative, times, orientation)]
    )
    hh = np.abs(step)
    with np.errstate(all="ignore"):
        velocity = np.tensordot(FORWARD, values[:5], axes=1) / step[:, None]
        acceleration = np.tensordot(FORWARD_SECOND, values, axes=1) / (hh**2)[:, None]
        magnitude = np.maximum.reduce([vec.norm(v) for v in values])
        rounding = EVALUATION_ULPS * EPS * magnitude + time_conditioning(
            t, 5.0 * hh, vec.norm(velocity)
        )
        velocity_bound = (128.0 / 12.0) * rounding / hh
        acceleration_bound = (640.0 / 12.0) * rounding / hh**2
    return _motion(values[1:], velocity, acceleration, velocity_bound, acceleration_bound)
