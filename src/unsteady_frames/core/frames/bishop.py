"""The Bishop (rotation-minimising, parallel-transport) frame of the mothership's path.

e1 = T = R'/|R'|, and the normal vectors e2, e3 do not twist about T: the
frame turns with::

    omega = T x T' = (R' x R'') / |R'|^2
    alpha = omega' = (R' x R''') / |R'|^2 - 2 (R' . R'') (R' x R'') / |R'|^4

(the Frenet omega without its s tau T part), so omega . T = 0.  It is defined
wherever the speed is nonzero: through inflections and along straight legs
(omega = 0 there).  The frame itself is the solution of e2' = omega x e2
from a starting normal, so its values depend on where the integration
starts: at the grid's first sample where the mothership moves.

The starting normal is ``initial_normal`` projected onto the normal plane of
T there; left out, the Frenet N at that sample when the Frenet frame exists
there, else the projection of GS z, else (GS z along the track) of GS x.

e2 is integrated with scipy's DOP853 (order 8, dense output of order 7) at
``RTOL`` with the mothership's exact omega at every stage time (the
trajectory is evaluated between the samples, not interpolated from them).
At any time t the frame is e1 = T(t) from R'(t), e2 the integrated normal
projected onto the normal plane and normalised, e3 = e1 x e2: orthonormal to
rounding whatever the integration error, which only turns [e2 e3] about T.
That angle error is bounded by ``integration_error``: the rotation ODE is
an isometry (errors neither grow nor shrink), so the global error is at most
the sum of the steps' local errors, each held below rtol + atol by the
integrator's error control.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.expressions.trajectory import ExpressionTrajectory
from unsteady_frames.core.frames.solution import FrameSolution, disjoint_reasons
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory

RTOL = thresholds.BISHOP_RTOL
"""Relative tolerance of the integration of e2 (:data:`core.thresholds.BISHOP_RTOL`)."""
ATOL = thresholds.BISHOP_ATOL
"""Absolute tolerance of the integration of e2, per component."""
MAX_EVALUATIONS = thresholds.BISHOP_MAX_EVALUATIONS
"""Evaluations one integration may spend (:data:`core.thresholds.BISHOP_MAX_EVALUATIONS`)."""
NORMAL_SINE_TOL = thresholds.NORMAL_SINE_TOL
"""A starting normal within this sine (1 mrad) of the track is refused (given) or replaced."""

GS_X = np.array([1.0, 0.0, 0.0])
GS_Z = np.array([0.0, 0.0, 1.0])


def bishop_rates(d1: FloatArray, d2: FloatArray, d3: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Return omega and alpha of the Bishop frame, each (N, 3), GS components.

    From R', R'', R''' (each (N, 3), GS components), unit-scaled so that nothing
    leaves the float range; 0 where R' = 0 (there the frame is undefined).
    """
    u, m1 = vec.scaled(d1)
    w, m2 = vec.scaled(d2)
    z, m3 = vec.scaled(d3)
    u2 = vec.dot(u, u)
    safe = np.where(u2 > 0.0, u2, 1.0)
    uw = vec.cross(u, w)
    rate = (m2 / m1) / safe
    omega = rate[:, None] * uw
    alpha = ((m3 / m1) / safe)[:, None] * vec.cross(u, z) - (2.0 * rate * rate * vec.dot(u, w))[
        :, None
    ] * uw
    return omega, alpha


Vector = tuple[float, float, float]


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
class _Segment:
    """One integration from ``t0`` to ``t1`` (either order) and its dense output."""

    t0: float
    t1: float
    solution: Callable[[FloatArray], FloatArray]
    steps: int
    knots: FloatArray

    @property
    def lo(self) -> float:
        return min(self.t0, self.t1)

    @property
    def hi(self) -> float:
        return max(self.t0, self.t1)


@dataclass
class BishopFrame:
    """The Bishop frame of one trajectory from one start, integrated on demand.

    Build with :func:`bishop_frame`.  ``orientation`` and ``frame`` evaluate it
    at any times; times beyond what has been integrated extend the
    integration (forward or backward from the start) first.

    Attributes
    ----------
    mothership : Trajectory
    start : float
        The time of the starting normal.
    initial_normal_gs : ndarray, shape (3,)
        e2 at ``start``, unit, normal to T there; GS components.
    normal_source : str
        ``initial_normal``, ``frenet_normal``, ``gs_z`` or ``gs_x``.
    """

    mothership: Trajectory
    start: float
    initial_normal_gs: FloatArray
    normal_source: str
    _forward: list[_Segment] = field(default_factory=list)
    _backward: list[_Segment] = field(default_factory=list)
    _budget: list[int] = field(default_factory=lambda: [MAX_EVALUATIONS])

    @property
    def steps(self) -> int:
        """Integration steps taken so far."""
        return sum(s.steps for s in self._forward + self._backward)

    @property
    def knots(self) -> FloatArray:
        """Return the integrator's step boundaries so far, sorted.

        The dense output is a polynomial between two of them.
        """
        parts = [s.knots for s in self._forward + self._backward]
        return np.unique(np.concatenate(parts)) if parts else np.array([self.start])

    @property
    def drift_rate(self) -> float:
        """Estimated bound of the rate (rad/time) at which the integration error turns the frame.

        The local error bound of a step over its typical length, times 16: a
        margin over the dense output's degree (7) for the derivative of an
        interpolation error.  On the report's example the direct path's error
        stays below 0.6 of the bound it implies at rtol 1e-10 to 1e-13.
        """
        knots = self.knots
        if knots.size < 2:
            return 0.0
        typical = float(np.median(np.diff(knots)))
        return 16.0 * (RTOL + ATOL) * float(np.sqrt(3.0)) / typical

    @property
    def integration_error(self) -> float:
        """Bound of the angle (rad) by which [e2 e3] may be turned about T anywhere so far.

        The sum of the local error bounds (rtol + atol per component, times
        sqrt(3) for the norm) over the steps to the farthest time integrated.
        """
        steps = max(sum(s.steps for s in self._forward), sum(s.steps for s in self._backward), 1)
        return steps * (RTOL + ATOL) * float(np.sqrt(3.0))

    def _extend(self, chain: list[_Segment], target: float) -> None:
        t0 = chain[-1].t1 if chain else self.start
        y0 = chain[-1].solution(np.array([t0]))[:, 0] if chain else self.initial_normal_gs
        # A little beyond the target, so that stencils around it need no second extension.
        span = target - t0
        t1 = target + 0.05 * span
        result = solve_ivp(
            _rhs(self.mothership, self._budget),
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
        chain.append(_Segment(t0, t1, result.sol, int(result.t.size - 1), np.asarray(result.t)))

    def normal_raw(self, t: FloatArray) -> FloatArray:
        """Return the integrated e2 at times ``t`` (N,), shape (N, 3), before projection."""
        t = np.asarray(t, dtype=np.float64)
        out = np.empty((t.size, 3))
        ahead = t >= self.start
        for chain, side in ((self._forward, ahead), (self._backward, ~ahead)):
            if not side.any():
                continue
            times = t[side]
            target = float(times.max() if chain is self._forward else times.min())
            reach = chain[-1].t1 if chain else self.start
            if (target > reach) if chain is self._forward else (target < reach):
                self._extend(chain, target)
            values = np.empty((times.size, 3))
            for segment in chain:
                inside = (times >= segment.lo) & (times <= segment.hi)
                if inside.any():
                    values[inside] = segment.solution(times[inside]).T
            if not chain:
                values[:] = self.initial_normal_gs
            out[side] = values
        return out

    def orientation(self, t: FloatArray, velocity: FloatArray | None = None) -> FloatArray:
        """Q = [T e2 e3] at times ``t`` (shape (N,)), shape (N, 3, 3), GS components.

        ``velocity`` is R'(t) (N, 3) when the caller has it; else evaluated.
        Entries are finite; they mean nothing where R' is zero or not finite.
        """
        t = np.asarray(t, dtype=np.float64)
        if velocity is None:
            with np.errstate(all="ignore"):
                velocity = np.asarray(self.mothership.derivatives(t, 1), dtype=np.float64)[1]
            velocity = np.where(np.isfinite(velocity), velocity, 0.0)
        return _complete(velocity, self.normal_raw(t))

    def frame(
        self,
        t: FloatArray,
        mothership: FloatArray,
        dt: FloatArray,
        *,
        finite: BoolArray | None = None,
        moving: BoolArray | None = None,
    ) -> FrameSolution:
        """Return the frame, omega and alpha at the samples ``t`` and where they are defined.

        Parameters
        ----------
        t : ndarray, shape (N,)
        mothership : ndarray, shape (K + 1, N, 3), K >= 3
            R .. R''' at ``t``, GS components (non-finite samples zeroed).
        dt : ndarray, shape (N,)
            Local grid step, for the zero-speed test.
        finite : ndarray of bool, shape (N,), optional
            Where the derivatives are finite.
        moving : ndarray of bool, shape (N,), optional
            Where the speed is nonzero, when the caller has decided it.

        Returns
        -------
        FrameSolution
            Reasons ``not_finite`` and ``zero_speed``.
        """
        ok = np.ones(t.shape, dtype=bool) if finite is None else finite
        d1, d2, d3 = mothership[1], mothership[2], mothership[3]
        change = thresholds.change_over_step([vec.norm(d2)], dt)
        if moving is None:
            stopped = ok & thresholds.zero_speed(vec.norm(d1), change, vec.max_abs(d1))
        else:
            stopped = ok & ~moving
        valid = ok & ~stopped
        q = self.orientation(t, d1)
        omega, alpha = bishop_rates(d1, d2, d3)
        if not valid.all():
            q = np.where(valid[:, None, None], q, np.eye(3))
            omega = np.where(valid[:, None], omega, 0.0)
            alpha = np.where(valid[:, None], alpha, 0.0)
        return FrameSolution(
            frame_q=q,
            omega_gs=omega,
            alpha_gs=alpha,
            valid=valid,
            reasons=disjoint_reasons(("not_finite", ~ok), ("zero_speed", stopped)),
        )


def _complete(velocity: FloatArray, normal: FloatArray) -> FloatArray:
    """[T e2 e3] from R' (N, 3) and an approximate normal (N, 3): orthonormal to rounding."""
    u, _ = vec.scaled(velocity)
    u_norm = vec.norm(u)
    tangent = u / np.where(u_norm > 0.0, u_norm, 1.0)[:, None]
    e2 = normal - vec.dot(normal, tangent)[:, None] * tangent
    e2_norm = vec.norm(e2)
    e2 = e2 / np.where(e2_norm > 0.0, e2_norm, 1.0)[:, None]
    return np.stack([tangent, e2, vec.cross(tangent, e2)], axis=-1)


def _projection(vector: FloatArray, tangent: FloatArray) -> FloatArray | None:
    """Project ``vector`` onto the plane normal to ``tangent``, normalised; None if parallel."""
    v, _ = vec.scaled(vector[None])
    v = v[0] / float(vec.norm(v)[0])
    n = v - float(v @ tangent) * tangent
    size = float(np.sqrt(n @ n))
    return None if size <= NORMAL_SINE_TOL else n / size


def bishop_frame(
    mothership: Trajectory,
    t: FloatArray,
    initial_normal: FloatArray | None = None,
) -> BishopFrame:
    """Start the Bishop frame of ``mothership`` at the grid's first moving sample.

    Parameters
    ----------
    mothership : Trajectory
        R(t), GS components.
    t : ndarray, shape (N,)
        The grid (strictly increasing); only its first samples are evaluated,
        to find the start.
    initial_normal : ndarray, shape (3,), optional
        GS components of the starting normal before projection.

    Raises
    ------
    FrameError
        ``initial_normal`` is not finite, zero, or within 1 mrad of the track
        at the start.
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
        return BishopFrame(mothership, float(t[0]), GS_X.copy(), "gs_x")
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
        return BishopFrame(mothership, start, normal, "initial_normal")
    frenet = _frenet_normal(d, dt_start=dt_start)
    if frenet is not None:
        return BishopFrame(mothership, start, frenet, "frenet_normal")
    z = _projection(GS_Z, tangent)
    if z is not None:
        return BishopFrame(mothership, start, z, "gs_z")
    x = _projection(GS_X, tangent)
    assert x is not None  # T cannot be within 1 mrad of both x and z
    return BishopFrame(mothership, start, x, "gs_x")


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
