"""Where the Bishop frame starts: the grid's first moving sample and its normal.

The starting normal is ``initial_normal`` projected onto the normal plane of
T there; left out, the Frenet N at that sample when the Frenet frame exists
there, else the projection of GS z, else (GS z along the track) of GS x.
Vectors are GS components, shape (3,).
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory

NORMAL_SINE_TOL = thresholds.NORMAL_SINE_TOL
"""A starting normal within this sine (1 mrad) of the track is refused (given) or replaced."""

GS_X = np.array([1.0, 0.0, 0.0])
GS_Z = np.array([0.0, 0.0, 1.0])


def _projection(vector: FloatArray, tangent: FloatArray) -> FloatArray | None:
    """Project ``vector`` onto the plane normal to ``tangent``, normalised; None if parallel."""
    v, _ = vec.scaled(vector[None])
    v = v[0] / float(vec.norm(v)[0])
    n = v - float(v @ tangent) * tangent
    size = float(np.sqrt(n @ n))
    return None if size <= NORMAL_SINE_TOL else n / size


def starting_normal(
    mothership: Trajectory,
    t: FloatArray,
    initial_normal: FloatArray | None = None,
) -> tuple[float, FloatArray, str]:
    """Return the start time, the unit normal there (3,) and where that normal came from.

    The parameters and errors are those of
    :func:`~unsteady_frames.core.frames.bishop.bishop_frame`.

    Returns
    -------
    tuple of (float, ndarray, str)
        The time of the grid's first moving sample (the first sample when
        none moves), e2 there, and ``initial_normal``, ``frenet_normal``,
        ``gs_z`` or ``gs_x``.
    """
    if initial_normal is not None:
        given = np.asarray(initial_normal, dtype=np.float64)
        if given.shape != (3,) or not np.isfinite(given).all() or not np.abs(given).max() > 0:
            raise FrameError(
                f"Expected `initial_normal` to be three finite numbers, not all zero; "
                f"got {initial_normal!r}.",
                field="frame.initial_normal",
            )
    start, d, dt_start = _first_moving(mothership, t)
    if d is None:  # the mothership never moves on the grid: every sample is flagged
        return float(t[0]), GS_X.copy(), "gs_x"
    u, _ = vec.scaled(d[1][None])
    tangent = u[0] / float(vec.norm(u)[0])
    if initial_normal is not None:
        normal = _projection(given, tangent)
        if normal is None:
            raise FrameError(
                "Expected `initial_normal` off the mothership's track: at the start "
                f"(t={start:.6g}) it is within 1 mrad of the tangent T.",
                field="frame.initial_normal",
            )
        return start, normal, "initial_normal"
    frenet = _frenet_normal(d, dt_start=dt_start)
    if frenet is not None:
        return start, frenet, "frenet_normal"
    z = _projection(GS_Z, tangent)
    if z is not None:
        return start, z, "gs_z"
    x = _projection(GS_X, tangent)
    assert x is not None  # T cannot be within 1 mrad of both x and z
    return start, x, "gs_x"


_SCAN = 64
"""Grid samples evaluated at a time while looking for the first moving one."""


def _first_moving(mothership: Trajectory, t: FloatArray) -> tuple[float, FloatArray | None, float]:
    """Find the grid's first sample where R is finite and moving; R's derivatives and dt there."""
    for lo in range(0, t.size, _SCAN):
        hi = min(lo + _SCAN, t.size)
        ts = t[lo:hi]
        dt = thresholds.local_step(
            ts,
            before=float(t[lo - 1]) if lo > 0 else None,
            after=float(t[hi]) if hi < t.size else None,
        )
        with np.errstate(all="ignore"):
            d = np.asarray(mothership.derivatives(ts, 3), dtype=np.float64)
        finite: BoolArray = np.asarray(np.isfinite(d).all(axis=(0, 2)))
        d = np.where(finite[None, :, None], d, 0.0)
        change = thresholds.change_over_step([vec.norm(d[2])], dt)
        moving = finite & ~thresholds.zero_speed(vec.norm(d[1]), change, vec.max_abs(d[1]))
        if moving.any():
            i = int(np.argmax(moving))
            return float(ts[i]), d[:, i], float(dt[i])
    return float(t[0]), None, 0.0


def _frenet_normal(d: FloatArray, dt_start: float) -> FloatArray | None:
    """Frenet N from R .. R''' (each (3,)) at one sample, or None where it is undefined there."""
    u, _ = vec.scaled(d[1][None])
    w, m2 = vec.scaled(d[2][None])
    c = vec.cross(u, w)
    floor = (
        thresholds.ACCELERATION_RTOL
        * thresholds.change_over_step([vec.norm(d[3][None])], np.array([dt_start]))
        / m2
    )
    if bool(np.asarray(thresholds.collinear(vec.norm(c), vec.norm(u), vec.norm(w), floor))[0]):
        return None
    tangent = u[0] / float(vec.norm(u)[0])
    binormal = c[0] / float(vec.norm(c)[0])
    return np.asarray(vec.cross(binormal, tangent))
