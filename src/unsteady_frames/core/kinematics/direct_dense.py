"""Q' and Q'' for frames known only as a dense representation (Bishop, attitude).

The direct approach differentiates r(t) = R(t) + Q(t) rbar(t) with the
product rule, R and rbar exactly (their own derivatives) and Q by a
high-order stencil on the frame's dense representation (the integrated
Bishop normal, the attitude spline) evaluated at t + j h::

    v = R'  + Q rbar'  + Q' rbar
    a = R'' + Q rbar'' + 2 Q' rbar' + Q'' rbar

(:func:`unsteady_frames.core.kinematics.direct_reference.direct_kinematics` on the
frame step's jet, :mod:`unsteady_frames.core.frames.outputs`).

Nothing here uses the frame's omega or alpha: this is the independent check
of the transport theorem for these frames.  Q' and Q'' come from the 5-point
central stencils on t +- h, t +- 2h, or, where the representation is
piecewise (a spline's knots), the one-sided ones on t, t + h, ..., t + 5h
inside one piece.  Their error bounds, per sample:

- truncation: the difference of the two Richardson levels (h and 2h) times
  (h / T)^2, as in :mod:`unsteady_frames.core.stencils`;
- noise: ``frame_noise`` (how far the representation may wander from a
  smooth function between nearby times: the integrator's local error, or
  rounding) times |rbar| over h (for Q') or h^2 (for Q''), with the
  stencils' coefficient sums;
- drift: a frame turned by a slowly changing angle delta(t) gives
  delta' |rbar| in v and (delta'' + 2 |omega| delta') |rbar| in a;
  ``drift_rate`` bounds delta' (and delta'' by ``drift_rate / step``).

With ``h = frame_noise^(1/6) T`` the noise and truncation balance near
``frame_noise^(2/3)`` relative.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.trajectory import FloatArray

EPS = float(np.finfo(np.float64).eps)
ROUNDING = 16.0 * EPS
"""Relative rounding of one evaluation of a frame (a few dozen flops from its representation)."""
STEP = EPS ** (1.0 / 6.0)
"""h / T: balances the h^4 truncation of the second-derivative stencil and its eps / h^2
rounding."""

Orientation = Callable[[FloatArray], FloatArray]
"""Times (M,) to the frame Q (M, 3, 3), columns e1 e2 e3 in GS components."""

_FORWARD_FIRST = np.array([-25.0, 48.0, -36.0, 16.0, -3.0, 0.0]) / 12.0
"""f'(t) h = sum_j c_j f(t + j h), j = 0 .. 5; exact for polynomials of degree 4."""
_FORWARD_SECOND = np.array([45.0, -154.0, 214.0, -156.0, 61.0, -10.0]) / 12.0
"""f''(t) h^2 = sum_j c_j f(t + j h), j = 0 .. 5; error O(h^4)."""


def _piece_steps(t: FloatArray, h: FloatArray, knots: FloatArray) -> FloatArray:
    """Signed steps (N,) keeping t + j step (j <= 5) inside the piece [k_i, k_i+1) of t.

    Forward from the first half of a piece (and beyond the knots), backward
    from the second half; h at most 0.09 of the piece.
    """
    index = np.clip(np.searchsorted(knots, t, side="right"), 1, max(knots.size - 1, 1))
    lo = knots[index - 1]
    hi = knots[index]
    inside = (t >= lo) & (t < hi)
    width = np.where(inside, hi - lo, np.inf)
    step = np.minimum(h, 0.09 * width)
    return np.where(inside & (hi - t < t - lo), -step, step)


@dataclass(frozen=True)
class FrameDerivatives:
    """Q and its stencil derivatives at N samples, with error bounds.

    Attributes
    ----------
    q, first, second : ndarray, shape (N, 3, 3)
        Q, Q' (1/time) and Q'' (1/time^2), columns e1 e2 e3 in GS components.
    first_bound, second_bound : ndarray, shape (N,)
        Bounds of the errors of Q' and Q'' (largest column norm), drift included.
    method : str
        ``central_stencil`` or ``one_sided_stencil``.
    """

    q: FloatArray
    first: FloatArray
    second: FloatArray
    first_bound: FloatArray
    second_bound: FloatArray
    method: str


def frame_derivatives(
    orientation: Orientation,
    t: FloatArray,
    time_scale: FloatArray,
    *,
    frame_noise: float = ROUNDING,
    drift_rate: float = 0.0,
    omega_norm: FloatArray | None = None,
    knots: FloatArray | None = None,
) -> FrameDerivatives:
    """Differentiate Q by stencils on its dense representation (no omega used).

    Parameters
    ----------
    orientation : callable
        Q at any times (:data:`Orientation`).
    t : ndarray, shape (N,)
    time_scale : ndarray, shape (N,)
        Time scale of the frame at each sample (e.g. the smaller of 1 / |omega|
        and the mothership's own); h is ``STEP`` of it.
    frame_noise : float
        Relative wander of the representation between nearby times (>= rounding).
    drift_rate : float
        Bound of the rate (rad/time) of a smooth error rotation of the frame.
    omega_norm : ndarray, shape (N,), optional
        |omega| (for the drift's Coriolis-like term; 0 when left out).
    knots : ndarray, optional
        Sorted times where the representation is only piecewise smooth: the
        one-sided stencils inside one piece are used.
    """
    noise = max(frame_noise, ROUNDING)
    h = STEP * time_scale
    q0 = orientation(t)
    n = t.size
    if knots is None:
        h = np.exp2(np.floor(np.log2(h)))  # t + j h exact for most t
        offsets = np.array([-2.0, -1.0, 1.0, 2.0])
        times = (t[None, :] + offsets[:, None] * h[None, :]).reshape(-1)
        m2, m1, p1, p2 = orientation(times).reshape(4, n, 3, 3)
        hq = h[:, None, None]
        first_h = (p1 - m1) / (2.0 * hq)
        first_2h = (p2 - m2) / (4.0 * hq)
        first = (4.0 * first_h - first_2h) / 3.0
        second_h = (p1 - 2.0 * q0 + m1) / hq**2
        second = (-p2 + 16.0 * p1 - 30.0 * q0 + 16.0 * m1 - m2) / (12.0 * hq**2)
        step = h
        first_bound = _matrix_norm(first_h - first_2h) / 3.0 * STEP**2 + 1.5 * noise / h
        second_bound = _matrix_norm(second - second_h) * STEP**2 + (64.0 / 12.0) * noise / h**2
        method = "central_stencil"
    else:
        signed = _piece_steps(t, h, knots)
        offsets = np.arange(1.0, 6.0)
        times = (t[None, :] + offsets[:, None] * signed[None, :]).reshape(-1)
        values = np.concatenate([q0[None], orientation(times).reshape(5, n, 3, 3)])
        step = np.abs(signed)
        first = np.tensordot(_FORWARD_FIRST, values, axes=1) / signed[:, None, None]
        second = np.tensordot(_FORWARD_SECOND, values, axes=1) / (step**2)[:, None, None]
        # Exact for the piece's polynomial part: rounding dominates.
        first_bound = (128.0 / 12.0) * noise / step
        second_bound = (640.0 / 12.0) * noise / step**2
        method = "one_sided_stencil"
    w = np.zeros(n) if omega_norm is None else omega_norm
    first_bound = first_bound + drift_rate
    second_bound = second_bound + drift_rate / np.maximum(step, 1e-300) + 2.0 * w * drift_rate
    return FrameDerivatives(q0, first, second, first_bound, second_bound, method)


def _matrix_norm(m: FloatArray) -> FloatArray:
    """Largest column norm of each (3, 3) matrix of a stack (N, 3, 3), shape (N,)."""
    return np.asarray(np.maximum.reduce([vec.norm(m[:, :, i]) for i in range(3)]))
