"""Runs of flagged samples: where a body's frame or angle is undefined (math.md section 7).

The tests that flag a sample live in :mod:`unsteady_frames.core.thresholds` (re-exported
here for older imports); this module turns per-sample flags into runs of
consecutive samples, and joins runs that touch across chunk edges.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core.names import Body, Reason
from unsteady_frames.core.thresholds import (
    ACCELERATION_RTOL,
    EULER_SINE_TOL,
    SINE_TOL,
    SPEED_RTOL,
    TINY_SPEED,
    BoolArray,
    change_over_step,
    collinear,
    local_step,
    zero_speed,
)

__all__ = [
    "ACCELERATION_RTOL",
    "EULER_SINE_TOL",
    "SINE_TOL",
    "SPEED_RTOL",
    "TINY_SPEED",
    "BoolArray",
    "Run",
    "change_over_step",
    "collinear",
    "local_step",
    "merge_runs",
    "runs",
    "zero_speed",
]


@dataclass(frozen=True)
class Run:
    """A run of flagged samples, by index into the full grid (inclusive)."""

    first: int
    last: int
    reason: Reason
    body: Body


def runs(mask: BoolArray, reason: Reason, body: Body, offset: int = 0) -> list[Run]:
    """Return the maximal runs of True in ``mask`` (shape (N,)), indices shifted by ``offset``."""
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
