"""Where a Frenet frame or an Euler angle is undefined (math.md section 7).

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
  ``ACCELERATION_RTOL * |X'''| dt``,
  so that an acceleration negligible against its own change over a step
  counts as zero (a cubic's inflection included).
- Euler singularity: ``sin(theta) <= EULER_SINE_TOL`` (B within 1 mrad of +-k),
  where phi and psi, and their rates, are undefined on their own.
- Float range: a speed whose largest component is below ``TINY_SPEED``
  (subnormal territory, where the scaled derivatives lose their digits)
  also counts as zero.

Norms and cross products are formed from unit-scaled vectors, so no square
overflows or underflows.  Near these points Frenet quantities lose
precision as 1 / sine; at the thresholds the loss is about three digits,
which keeps the two derivative approaches in agreement to better than 1e-10
relative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from core.trajectory import FloatArray

SPEED_RTOL = 1e-6
SINE_TOL = 1e-3
EULER_SINE_TOL = 1e-3
ACCELERATION_RTOL = 1e-6
TINY_SPEED = 1e-300

BoolArray = NDArray[np.bool_]


def local_step(
    t: FloatArray, before: float | None = None, after: float | None = None
) -> FloatArray:
    """The local time step at each sample: the smaller spacing to its neighbours.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Strictly increasing times.
    before, after : float, optional
        The grid's samples just before ``t[0]`` and just after ``t[-1]`` (when
        ``t`` is a chunk of a longer grid), so that chunks see the whole grid's
        steps.

    Returns
    -------
    ndarray, shape (N,)
        0 for a grid of one sample.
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
    return dt[first : first + t.size]


def change_over_step(norms: list[FloatArray], dt: FloatArray) -> FloatArray:
    """``max_j norms[j] dt^(j+1) / (j+1)!``: how much the lower derivative moves in one step.

    Parameters
    ----------
    norms : list of ndarray, each shape (N,)
        |D_0|, |D_1|, ...: norms of the derivatives above the one judged.
    dt : ndarray, shape (N,)
        Local time step (:func:`local_step`).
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
    """Samples where the speed vanishes against its own change over one step.

    Parameters
    ----------
    speed : ndarray, shape (N,)
        |X'|.
    change : ndarray, shape (N,)
        :func:`change_over_step` of |X''|, |X'''|, ...
    largest : ndarray, shape (N,), optional
        Largest |component| of X' (below ``TINY_SPEED`` counts as zero).
    """
    stopped = speed <= SPEED_RTOL * change
    if largest is not None:
        stopped |= largest < TINY_SPEED
    return np.asarray(stopped)


def collinear(
    cross_norm: FloatArray, d1_norm: FloatArray, d2_norm: FloatArray, d2_floor: FloatArray
) -> BoolArray:
    """Samples where X' and X'' are within ``SINE_TOL`` rad of parallel, or X'' negligible.

    All four in one consistent scaling of X' and X'' (e.g. unit-scaled):
    ``|X' x X''|``, ``|X'|``, ``|X''|`` and the floor of ``|X''|``
    (``ACCELERATION_RTOL`` times the change of X'' over one step).
    """
    return np.asarray(cross_norm <= SINE_TOL * d1_norm * np.maximum(d2_norm, d2_floor))


@dataclass(frozen=True)
class Run:
    """A run of flagged samples, by index into the full grid (inclusive)."""

    first: int
    last: int
    reason: str
    body: str


def runs(mask: BoolArray, reason: str, body: str, offset: int = 0) -> list[Run]:
    """Maximal runs of True in ``mask`` (shape (N,)), indices shifted by ``offset``."""
    if not mask.any():
        return []
    padded = np.concatenate(([False], mask, [False])).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return [
        Run(int(a) + offset, int(b) - 1 + offset, reason, body)
        for a, b in zip(edges[::2], edges[1::2], strict=True)
    ]


def merge_runs(runs_in: list[Run]) -> list[Run]:
    """Join runs of the same reason and body that touch (as across chunk edges)."""
    merged: list[Run] = []
    for run in sorted(runs_in, key=lambda r: (r.body, r.reason, r.first)):
        last = merged[-1] if merged else None
        if (
            last
            and (last.body, last.reason) == (run.body, run.reason)
            and run.first <= last.last + 1
        ):
            merged[-1] = Run(last.first, max(last.last, run.last), run.reason, run.body)
        else:
            merged.append(run)
    return sorted(merged, key=lambda r: (r.first, r.body, r.reason))
