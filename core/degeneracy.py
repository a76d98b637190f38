"""Where a Frenet frame or an Euler angle is undefined (math.md section 7).

Thresholds are scale-aware: invariant to the units of length and time.

- Zero speed: ``|X'| <= SPEED_RTOL * s_typ``, with ``s_typ`` the RMS speed of
  the curve over the grid (a sub-sample of it for long grids).
- Zero curvature: the sine of the angle between X' and X'',
  ``|X' x X''| / (|X'| |X''|)``, is at most ``SINE_TOL`` (1 mrad, as SPICE
  uses for two-vector frames).  ``|X''|`` in that sine is floored at
  ``ACCELERATION_RTOL * a_typ`` (RMS of ``|X''|`` over the grid), so an
  acceleration that is negligible against the curve's own counts as zero
  (a cubic's inflection, where X'' vanishes, included).
- Euler singularity: ``sin(theta) <= EULER_SINE_TOL`` (B within 1 mrad of +-k),
  where phi and psi, and their rates, are undefined on their own.
- Float range: a speed below ``TINY_SPEED`` or ``|X' x X''|`` below
  ``TINY_CROSS`` also counts as zero, since the frame's derivatives divide by
  their cubes and squares, which float64 cannot hold there.

Near these points Frenet quantities lose precision as 1 / sine; at the
thresholds the loss is about three digits, which keeps the two derivative
approaches in agreement to better than 1e-10 relative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from core import vec
from core.trajectory import FloatArray

SPEED_RTOL = 1e-6
SINE_TOL = 1e-3
EULER_SINE_TOL = 1e-3
ACCELERATION_RTOL = 1e-6
TINY_SPEED = 1e-100
TINY_CROSS = 1e-150

BoolArray = NDArray[np.bool_]


def typical_magnitude(vectors: FloatArray, usable: BoolArray) -> float:
    """RMS of ``|vectors|`` over the usable samples; 0.0 when there are none.

    Parameters
    ----------
    vectors : ndarray, shape (N, 3)
    usable : ndarray of bool, shape (N,)
    """
    if not usable.any():
        return 0.0
    chosen = vec.select(vectors, usable)
    return float(np.sqrt(np.mean(vec.dot(chosen, chosen))))


def zero_speed(speed: FloatArray, speed_scale: float) -> BoolArray:
    """Samples whose speed is at most ``SPEED_RTOL * speed_scale`` (or ``TINY_SPEED``)."""
    return np.asarray(speed <= max(SPEED_RTOL * speed_scale, TINY_SPEED))


def collinear(d1: FloatArray, d2: FloatArray, acceleration_scale: float) -> BoolArray:
    """Samples where X' and X'' are within ``SINE_TOL`` rad of parallel, or X'' negligible.

    Parameters
    ----------
    d1, d2 : ndarray, shape (N, 3)
        X' and X''.
    acceleration_scale : float
        Typical |X''| over the grid.
    """
    cross_norm = vec.norm(vec.cross(d1, d2))
    floor = ACCELERATION_RTOL * acceleration_scale
    reference = vec.norm(d1) * np.maximum(vec.norm(d2), floor)
    return np.asarray((cross_norm <= SINE_TOL * reference) | (cross_norm <= TINY_CROSS))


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
