"""Stencil arithmetic shared by the derivative and the motion references.

The steps (h / T for each stencil), a sample's own time scale T, the
rounding an evaluation near t carries, the one-sided coefficients, and the
pieces of a spline a stencil must stay inside.  Times are (N,) arrays in the
trajectory's time unit; values are (..., N, 3) in the trajectory's own
components.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.trajectory import FloatArray, Trajectory

EPS = float(np.finfo(np.float64).eps)
COMPLEX_STEP = 1e-20
"""h / T of the complex step."""
CENTRAL_STEP = EPS ** (1 / 5)
"""h / T of the first-derivative stencils (balances h^4 truncation and eps / h rounding)."""
SECOND_DERIVATIVE_STEP = EPS ** (1 / 6)
"""h / T of the stencils of r, which also give the second derivative (eps / h^2 rounding)."""
EVALUATION_ULPS = 16.0
"""Assumed rounding of one evaluation of a trajectory, in units of eps times its magnitude."""
ROUGH_RTOL = 1e-3
"""Central differences at h and 2h further apart than this (relative) mean a kink there:
smooth functions give about (h / T)^2 = 5e-7."""
SPLINE_PIECE_FRACTION = 0.09
"""h of a one-sided stencil in a spline piece: its 5 h span at most 0.45 of the piece."""


def time_scale(derivatives: FloatArray) -> FloatArray:
    """Each sample's own time scale, shape (N,); inf where it has none.

    ``1 / max_j (|X^(j)| / |X'|)^(1/(j-1))`` over j = 2 .. K: inf where X' is 0
    or every higher derivative is (see :func:`with_fallback`).

    Parameters
    ----------
    derivatives : ndarray, shape (K + 1, N, 3)
        X, X', ..., X^(K) (K >= 1).
    """
    speed = vec.norm(derivatives[1])
    safe_speed = np.where(speed > 0.0, speed, 1.0)
    rate = np.zeros(speed.shape)
    with np.errstate(over="ignore", divide="ignore"):
        for j in range(2, derivatives.shape[0]):
            rate = np.maximum(rate, (vec.norm(derivatives[j]) / safe_speed) ** (1.0 / (j - 1)))
        scale = 1.0 / rate
    return np.where((speed > 0.0) & (scale > 0.0), scale, np.inf)


def with_fallback(scale: FloatArray, dt: FloatArray) -> FloatArray:
    """``scale`` where it is finite, else the local grid step (else 1)."""
    fallback = np.where(dt > 0.0, dt, 1.0)
    return np.where(np.isfinite(scale), scale, fallback)


def power_of_two(h: FloatArray) -> FloatArray:
    """Return the largest power of 2 not above h: t + j h is then exact for most t."""
    return np.exp2(np.floor(np.log2(h)))


def time_conditioning(t: FloatArray, reach: FloatArray, rate: FloatArray) -> FloatArray:
    """Return the error of evaluating X near t that its conditioning allows: eps/2 |t| |X'|.

    An expression evaluated at a float time cannot be better than X moved by
    half an ulp of that time, |X'| eps/2 (|t| + reach): each rounding inside
    it is amplified the same way.  For a well-conditioned X near t = 0 this
    is below :data:`EVALUATION_ULPS` eps |X|; it dominates for cos(3 t) at
    t = 1e9 (fl(3 t) alone is off by 2.4e-7) or exp(exp(exp(t))) near t = 1.8
    (relative error about 4e-13, against 3.6e-15 assumed before, which made
    the MAV's acceleration stencil fail on a correct analysis).  Shapes
    broadcast: t, reach (N,), rate (..., N), per unit time.
    """
    return 0.5 * EPS * (np.abs(t) + reach) * rate


def stencil_values(trajectory: Trajectory, times: FloatArray, order: int) -> FloatArray:
    """Return X .. X^(order) at the stencil times (J, N): shape (J, order + 1, N, 3)."""
    j, n = times.shape
    with np.errstate(all="ignore"):
        values = np.asarray(trajectory.derivatives(times.reshape(-1), order), dtype=np.float64)
    return np.moveaxis(values.reshape(order + 1, j, n, 3), 1, 0)


def finite_rows(values: np.ndarray) -> np.ndarray:
    """Return where every entry of a sample is finite: (K, N, 3) -> (N,)."""
    return np.asarray(np.isfinite(values).all(axis=0).all(axis=1))


def spline_knots(trajectory: Trajectory) -> FloatArray | None:
    """Return the distinct knots of a spline fit, sorted; None for anything else."""
    chains = getattr(trajectory, "_derivatives", None)
    if chains is None or not all(hasattr(chain[0], "spline") for chain in chains):
        return None
    return np.unique(np.concatenate([np.asarray(chain[0].spline.t) for chain in chains]))


def piece_step(t: FloatArray, h: FloatArray, knots: FloatArray) -> FloatArray:
    """Return signed steps (N,) that keep t + j step, j <= 5, inside the spline piece of t.

    A spline is right-continuous at its knots: its piece at t is [k_i, k_i+1).
    The stencil goes forward from the first half of a piece (and outside the
    knots), backward from the second half, with h at most 0.09 of the piece.
    """
    index = np.clip(np.searchsorted(knots, t, side="right"), 1, max(knots.size - 1, 1))
    lo = knots[index - 1] if knots.size > 1 else t - 1.0
    hi = knots[index] if knots.size > 1 else t + 1.0
    inside = (t >= lo) & (t < hi)
    width = np.where(inside, hi - lo, np.inf)
    h = power_of_two(np.minimum(h, SPLINE_PIECE_FRACTION * width))
    return np.where(inside & (hi - t < t - lo), -h, h)


FORWARD = np.array([-25.0, 48.0, -36.0, 16.0, -3.0]) / 12.0
"""f'(t) h = sum_j c_j f(t + j h), j = 0 .. 4; exact for polynomials of degree 4."""


FORWARD_SECOND = np.array([45.0, -154.0, 214.0, -156.0, 61.0, -10.0]) / 12.0
"""f''(t) h^2 = sum_j c_j f(t + j h), j = 0 .. 5; error O(h^4)."""
