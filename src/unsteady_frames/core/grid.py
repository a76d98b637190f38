"""The time grid of an analysis: checked once, then cut into chunks with their local steps."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from unsteady_frames.core.errors import GridError
from unsteady_frames.core.thresholds import local_step
from unsteady_frames.core.trajectory import FloatArray


def validate_grid(times: FloatArray) -> FloatArray:
    """Return the grid as a float64 array, checked: 1-D, nonempty, finite, strictly increasing.

    Raises
    ------
    GridError
        Naming the first offending sample.
    """
    t = np.asarray(times, dtype=np.float64)
    if t.ndim != 1 or t.size == 0:
        raise GridError(f"Expected a nonempty 1-D array of times; got shape {t.shape}.")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise GridError(f"Expected finite times; sample {bad[0]} is {t[bad[0]]}.")
    step = np.diff(t)
    bad = np.flatnonzero(step <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise GridError(
            f"Expected strictly increasing times; sample {i} (t={t[i]:.17g}) "
            f"is not after sample {i - 1} (t={t[i - 1]:.17g})."
        )
    return t


def chunks(t: FloatArray, chunk_size: int) -> Iterator[tuple[int, int, FloatArray]]:
    """Yield (start, stop, dt) of each chunk of the grid ``t`` (validated), in order.

    ``dt`` (stop - start,) is the local step of the whole grid at the chunk's
    samples (:func:`unsteady_frames.core.thresholds.local_step` with the neighbours
    outside the chunk), so that the degeneracy tests decide the same in chunks as
    on the whole grid.
    """
    for start in range(0, t.size, chunk_size):
        stop = min(start + chunk_size, t.size)
        dt = local_step(
            t[start:stop],
            before=float(t[start - 1]) if start > 0 else None,
            after=float(t[stop]) if stop < t.size else None,
        )
        yield start, stop, dt
