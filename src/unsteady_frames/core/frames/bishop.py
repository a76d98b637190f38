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

The starting normal is chosen by :mod:`unsteady_frames.core.frames.bishop_start`.
e2 is integrated by :mod:`unsteady_frames.core.frames.bishop_integration`
(DOP853 at ``RTOL`` with the mothership's exact omega at every stage time).
At any time t the frame is e1 = T(t) from R'(t), e2 the integrated normal
projected onto the normal plane and normalised, e3 = e1 x e2: orthonormal to
rounding whatever the integration error, which only turns [e2 e3] about T.
That angle error is bounded by ``integration_error``: the rotation ODE is
an isometry (errors neither grow nor shrink), so the global error is at most
the sum of the steps' local errors, each held below rtol + atol by the
integrator's error control.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.frames.bishop_integration import (
    ATOL,
    RTOL,
    Segment,
    evaluation_budget,
    integrate_normal,
)
from unsteady_frames.core.frames.bishop_start import starting_normal
from unsteady_frames.core.frames.solution import FrameSolution, disjoint_reasons
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory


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
    _forward: list[Segment] = field(default_factory=list)
    _backward: list[Segment] = field(default_factory=list)
    _budget: list[int] = field(default_factory=evaluation_budget)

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

    def _extend(self, chain: list[Segment], target: float) -> None:
        t0 = chain[-1].t1 if chain else self.start
        y0 = chain[-1].solution(np.array([t0]))[:, 0] if chain else self.initial_normal_gs
        chain.append(integrate_normal(self.mothership, self._budget, t0, y0, target))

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
    tangent = vec.unit(vec.scaled(velocity)[0])
    e2 = vec.unit(normal - vec.dot(normal, tangent)[:, None] * tangent)
    return vec.right_handed(tangent, e2)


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
    start, normal, source = starting_normal(mothership, t, initial_normal)
    return BishopFrame(mothership, start, normal, source)
