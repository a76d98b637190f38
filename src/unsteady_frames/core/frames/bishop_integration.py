"""Integrate the Bishop normal e2' = omega x e2 along the mothership's own path.

scipy's DOP853 (order 8, dense output of order 7) at :data:`RTOL` and
:data:`ATOL`, with omega = (R' x R'') / |R'|^2 from R'(t), R''(t) of the
trajectory at every stage time (GS components; the trajectory is evaluated
between the samples, not interpolated from them).  Each call spends from a
budget of :data:`MAX_EVALUATIONS` evaluations shared by one frame's segments.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from unsteady_frames.core import thresholds
from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.expressions.trajectory import ExpressionTrajectory
from unsteady_frames.core.trajectory import FloatArray, Trajectory

RTOL = thresholds.BISHOP_RTOL
"""Relative tolerance of the integration of e2 (:data:`core.thresholds.BISHOP_RTOL`)."""
ATOL = thresholds.BISHOP_ATOL
"""Absolute tolerance of the integration of e2, per component."""
MAX_EVALUATIONS = thresholds.BISHOP_MAX_EVALUATIONS
"""Evaluations one integration may spend (:data:`core.thresholds.BISHOP_MAX_EVALUATIONS`)."""

Vector = tuple[float, float, float]
"""One GS vector as plain floats."""


def _scalar_evaluator(mothership: Trajectory) -> Callable[[float], tuple[Vector, Vector]]:
    """Return R'(t) and R''(t) at one time as plain floats (the integrator asks one time at a time).

    A compiled expression's own function takes a scalar directly (25x faster
    than a one-sample array through ``derivatives``); any other trajectory is
    asked through ``derivatives``.
    """
    # the numpy function of every order, which takes a scalar t as well
    if isinstance(mothership, ExpressionTrajectory) and mothership.max_order >= 2:
        every_order = mothership.all_orders

        def expression(t: float) -> tuple[Vector, Vector]:
            v = every_order(np.asarray(t))  # order-major: X, Y, Z, X', Y', Z', ...
            return (float(v[3]), float(v[4]), float(v[5])), (float(v[6]), float(v[7]), float(v[8]))

        return expression

    def general(t: float) -> tuple[Vector, Vector]:
        d = mothership.derivatives(np.array([t]), 2)
        a, b = d[1, 0], d[2, 0]
        return (float(a[0]), float(a[1]), float(a[2])), (float(b[0]), float(b[1]), float(b[2]))

    return general


def _rhs(mothership: Trajectory, budget: list[int]) -> Callable[[float, FloatArray], FloatArray]:
    """e2' = omega(t) x e2 with omega from R'(t), R''(t) of the trajectory itself."""
    velocity_acceleration = _scalar_evaluator(mothership)

    def rhs(t: float, e2: FloatArray) -> FloatArray:
        budget[0] -= 1
        if budget[0] < 0:
            raise FrameError(
                "The Bishop frame needs more than "
                f"{MAX_EVALUATIONS} evaluations of the mothership to integrate to "
                f"rtol {RTOL:g} (stopped near t={t:.6g}): the path turns too often or too "
                "sharply over the grid.",
                field="frame",
            )
        with np.errstate(all="ignore"):
            (ux, uy, uz), (wx, wy, wz) = velocity_acceleration(t)
        m1 = max(abs(ux), abs(uy), abs(uz))
        m2 = max(abs(wx), abs(wy), abs(wz))
        if not (math.isfinite(m1) and math.isfinite(m2)) or m1 == 0.0:
            return np.zeros(3)  # R undefined or at rest here: held (those samples are flagged)
        ux, uy, uz = ux / m1, uy / m1, uz / m1
        if m2 > 0.0:
            wx, wy, wz = wx / m2, wy / m2, wz / m2
        scale = (m2 / m1) / (ux * ux + uy * uy + uz * uz)
        ox, oy, oz = (
            (uy * wz - uz * wy) * scale,
            (uz * wx - ux * wz) * scale,
            (ux * wy - uy * wx) * scale,
        )
        ex, ey, ez = float(e2[0]), float(e2[1]), float(e2[2])
        return np.array([oy * ez - oz * ey, oz * ex - ox * ez, ox * ey - oy * ex])

    return rhs


@dataclass
class Segment:
    """One integration from ``t0`` to ``t1`` (either order) and its dense output."""

    t0: float
    t1: float
    solution: Callable[[FloatArray], FloatArray]
    steps: int
    knots: FloatArray

    @property
    def lo(self) -> float:
        """Return the segment's earlier end."""
        return min(self.t0, self.t1)

    @property
    def hi(self) -> float:
        """Return the segment's later end."""
        return max(self.t0, self.t1)


def evaluation_budget() -> list[int]:
    """Return a fresh budget of :data:`MAX_EVALUATIONS`, one frame's, spent by every segment."""
    return [MAX_EVALUATIONS]


def integrate_normal(
    mothership: Trajectory, budget: list[int], t0: float, y0: FloatArray, target: float
) -> Segment:
    """Integrate e2 from ``y0`` (3,) at ``t0`` to a little beyond ``target``.

    Raises
    ------
    FrameError
        The budget runs out, or the integrator fails.
    """
    # A little beyond the target, so that stencils around it need no second extension.
    span = target - t0
    t1 = target + 0.05 * span
    result = solve_ivp(
        _rhs(mothership, budget),
        (t0, t1),
        np.asarray(y0, dtype=np.float64),
        method="DOP853",
        rtol=RTOL,
        atol=ATOL,
        dense_output=True,
    )
    if not result.success:
        raise FrameError(
            f"The Bishop frame could not be integrated from t={t0:.6g} to t={t1:.6g}: "
            f"{result.message}",
            field="frame",
        )
    return Segment(t0, t1, result.sol, int(result.t.size - 1), np.asarray(result.t))
