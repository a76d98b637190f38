"""Every threshold, tolerance and scale of the analysis, in one place.

Degeneracy (math.md section 7)
------------------------------
Every decision is local and scale-free: it compares a sample's own
magnitudes with each other over the local time step ``dt`` (the smaller
spacing to the sample's neighbours on the grid), so it is invariant to the
units of length and of time, and a curve whose speed spans many decades
(an exponential spiral) is judged sample by sample.

- Zero speed: ``|X'| <= SPEED_RTOL * |X''| dt`` (the first-order change of
  X' over one step): a speed that changes by a million times its size
  within one step is a stop at this grid's resolution.  An exact 0 is
  always a stop; a single sample (no step) is a stop only at exactly 0.
  (Higher Taylor terms are left out: over a long irregular step they grow
  as dt^k and would call a regular sample a stop.)
- Zero curvature: the sine of the angle between X' and X'',
  ``|X' x X''| / (|X'| |X''|)``, is at most ``SINE_TOL`` (1 mrad, as SPICE
  uses for two-vector frames), with ``|X''|`` floored at
  ``ACCELERATION_RTOL * |X'''| dt``, so that an acceleration negligible
  against its own change over a step counts as zero (a cubic's inflection
  included).
- Euler singularity: ``sin(theta) <= EULER_SINE_TOL`` (B within 1 mrad of
  +-k), where phi and psi, and their rates, are undefined on their own.
- Float range: a speed whose largest component is below ``TINY_SPEED``
  (subnormal territory, where the scaled derivatives lose their digits)
  also counts as zero.

Norms and cross products are formed from unit-scaled vectors, so no square
overflows or underflows.  Near these points Frenet quantities lose
precision as 1 / sine; at the thresholds the loss is about three digits,
which keeps the two derivative approaches in agreement to better than 1e-10
relative.  Near an inflection of a planar stretch (R'' through 0, where the
sine stays large) they lose digits as (|c'|/|c|)^2 instead, c = R' x R'':
the comparisons' tolerance follows (:mod:`unsteady_frames.core.kinematics.rounding_reference`).

Consistency report (math.md section 11)
---------------------------------------
``DEFAULT_TOLERANCE`` bounds the exact comparisons; the stencil checks pass
within their floor (``DERIVATIVE_TOLERANCE``, ``MOTION_TOLERANCE``) plus
``BOUND_SAFETY`` times their own error estimate.

The extrapolation rule (which samples lie outside a fitted body's data) is
:mod:`unsteady_frames.core.time_range`, shared with the fits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from unsteady_frames.core.trajectory import FloatArray

BoolArray = NDArray[np.bool_]

SPEED_RTOL = 1e-6
"""Zero speed: |X'| at most this times the change of X' over one step."""
SINE_TOL = 1e-3
"""Zero curvature: sine of the angle between X' and X'' at most this (rad)."""
EULER_SINE_TOL = 1e-3
"""Euler singularity: sin(theta) at most this."""
ACCELERATION_RTOL = 1e-6
"""|X''| floor: this times the change of X'' over one step."""
TINY_SPEED = 1e-300
"""A speed whose largest component is below this counts as zero (length/time)."""
PRODUCT_SAFE = 1e300
"""Products |v| |a| below this need no scaling before a_T and a_N are formed."""

DEFAULT_TOLERANCE = 1e-9
"""Relative tolerance of the exact comparisons (transport vs direct, Euler vs Darboux,
position, identities)."""
DERIVATIVE_TOLERANCE = 1e-9
"""Floor of the input-derivative checks; their stencil's error bound (times 10) is added."""
MOTION_TOLERANCE = 1e-7
"""Floor of the central-difference checks of v and a; their error bound (times 10) is added."""
ORTHONORMALITY_TOLERANCE = 1e-12
"""Bound on max |Q^T Q - I| and |det Q - 1|: a few hundred ulps."""
BOUND_SAFETY = 10.0
"""A stencil check passes within this multiple of its own error estimate (plus its floor)."""
NO_DIGIT = 1.0
"""An exact comparison whose tolerance reaches this (relative) verifies no digit: it fails,
with this tolerance, rather than pass whatever the difference (or report an infinite one)."""
WIDE_TOLERANCE = 1e-5
"""An exact comparison whose tolerance (floor plus bound) exceeds this draws a warning that
says where its bound peaks (a stencil frame's comparisons reach about 2e-6 on the report's
example; a Frenet frame's only near an inflection)."""

VERTICAL_SINE_TOL = SINE_TOL
"""Flight-path frame: the track is vertical where |k x T| (the sine of its angle to the up
vector k) is at most this (1 mrad)."""
NORMAL_SINE_TOL = SINE_TOL
"""Bishop frame: a starting normal within this sine (1 mrad) of the track is refused (given)
or replaced by the next default."""
BISHOP_RTOL = 1e-12
"""Bishop frame: relative tolerance of the integration of e2 (a unit vector)."""
BISHOP_ATOL = 1e-12
"""Bishop frame: absolute tolerance of the integration of e2, per component."""
BISHOP_MAX_EVALUATIONS = 100_000
"""Bishop frame: evaluations of the mothership's R', R'' one integration may spend before it
is refused: about 8 000 steps, a path turning through some 1 600 rad (20 rad/s for 80 s;
about 2 s of work)."""
QUATERNION_UNIT_TOL = 1e-3
"""Attitude: a quaternion whose norm differs from 1 by more than this is refused (not
silently normalised): it is more likely a wrong column than a rounded unit quaternion."""
ATTITUDE_LARGE_STEP = 1.5
"""Attitude: a turn between consecutive samples above this (rad) draws a warning: the
spline cannot tell it from the turn the other way round once it nears pi."""

CHECK_SAMPLES = 256
"""Samples per chunk of the derivative checks and the identities (a stride beyond)."""
DEFAULT_CHUNK_SIZE = 32_768
"""Samples per chunk.  On the compiled kernels (per-sample loops, no (N, 3) temporaries)
a chunk's fixed cost (the stencil checks, about 1 ms) is what matters: analyze at
N = 10^4, 10^5, 10^6 took 10.6, 124, 1241 ms in chunks of 8 192 and 8.1, 109, 1094 ms in
chunks of 32 768 (16 384 and 65 536 no better).  The peak memory of ``analyze`` stays the
result plus one chunk's derivatives and frames (about 10 MB)."""


def local_step(
    t: FloatArray, before: float | None = None, after: float | None = None
) -> FloatArray:
    """Return the local time step at each sample: the smaller spacing to its neighbours.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Strictly increasing times (time).
    before, after : float, optional
        The grid's samples just before ``t[0]`` and just after ``t[-1]`` (when
        ``t`` is a chunk of a longer grid), so that chunks see the whole grid's
        steps.

    Returns
    -------
    ndarray, shape (N,)
        The step (time); 0 for a grid of one sample.
    """
    full = np.concatenate(
        ([before] if before is not None else [], t, [after] if after is not None else [])
    )
    step = np.diff(full)
    left = np.concatenate(([np.inf], step))
    right = np.concatenate((step, [np.inf]))
    dt = np.minimum(left, right)
    dt = np.where(np.isfinite(dt), dt, 0.0)
    first = 1 if before is not None else 0
    result: FloatArray = dt[first : first + t.size]
    return result


def change_over_step(norms: list[FloatArray], dt: FloatArray) -> FloatArray:
    """Return ``max_j norms[j] dt^(j+1) / (j+1)!``: how far the lower derivative moves in a step.

    Parameters
    ----------
    norms : list of ndarray, each shape (N,)
        |D_0|, |D_1|, ...: norms of the derivatives above the one judged.
    dt : ndarray, shape (N,)
        Local time step (:func:`local_step`).

    Returns
    -------
    ndarray, shape (N,)
        In the units of the derivative judged.
    """
    scale = np.zeros(dt.shape)
    factor = np.ones(dt.shape)
    with np.errstate(over="ignore"):  # a change beyond the float range decides the same
        for j, d in enumerate(norms):
            factor = factor * dt / (j + 1)
            scale = np.maximum(scale, d * factor)
    return scale


def zero_speed(
    speed: FloatArray, change: FloatArray, largest: FloatArray | float | None = None
) -> BoolArray:
    """Flag the samples where the speed vanishes against its own change over one step.

    Parameters
    ----------
    speed : ndarray, shape (N,)
        |X'| (length/time).
    change : ndarray, shape (N,)
        :func:`change_over_step` of |X''|, |X'''|, ... (length/time).
    largest : ndarray, shape (N,), optional
        Largest |component| of X' (below ``TINY_SPEED`` counts as zero).

    Returns
    -------
    ndarray of bool, shape (N,)
    """
    stopped = speed <= SPEED_RTOL * change
    if largest is not None:
        stopped |= largest < TINY_SPEED
    return np.asarray(stopped)


def collinear(
    cross_norm: FloatArray, d1_norm: FloatArray, d2_norm: FloatArray, d2_floor: FloatArray
) -> BoolArray:
    """Flag the samples where X' and X'' are within ``SINE_TOL`` rad of parallel.

    All four, each shape (N,), in one consistent scaling of X' and X''
    (e.g. unit-scaled): ``|X' x X''|``, ``|X'|``, ``|X''|`` and the floor of
    ``|X''|`` (``ACCELERATION_RTOL`` times the change of X'' over one step),
    so that a negligible X'' counts as parallel too.

    Returns
    -------
    ndarray of bool, shape (N,)
    """
    return np.asarray(cross_norm <= SINE_TOL * d1_norm * np.maximum(d2_norm, d2_floor))
