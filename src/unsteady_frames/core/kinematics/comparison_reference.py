"""The consistency report's per-chunk statistics of one comparison: the reference.

:func:`compare` and :func:`orthonormality` return what their compiled twins in
:mod:`.comparison_kernel` return, from vectorised numpy;
:class:`unsteady_frames.core.consistency.ComparisonAccumulator` and
:class:`~unsteady_frames.core.consistency.OrthonormalityAccumulator` fold them
chunk by chunk.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


def row_norms(x: FloatArray) -> FloatArray:
    """Euclidean norm of each sample of a series: |x| for (N,), per row for (N, ...)."""
    if x.ndim == 1:
        return np.abs(x)
    flat = x.reshape(x.shape[0], -1)
    if flat.shape[1] == 3:
        return vec.norm(flat)
    m = np.abs(flat).max(axis=1)
    safe = np.where(m > 0.0, m, 1.0)
    norms: FloatArray = np.sqrt(((flat / safe[:, None]) ** 2).sum(axis=1)) * safe
    return norms


def compare(
    time: FloatArray, value: FloatArray, reference: FloatArray, valid: BoolArray
) -> tuple[int, float, float, float, float]:
    """(count, max |delta|, its time, sum (|delta| / max)^2, max |reference|) where ``valid``.

    ``value`` and ``reference`` (N,) or (N, ...); the first sample of the largest
    |delta| wins.  ``valid`` holds at least one sample.
    """
    kept = vec.select(reference, valid)
    with np.errstate(over="ignore", invalid="ignore"):  # a value beyond the float range
        delta = row_norms(vec.select(value, valid) - kept)
        worst = int(np.argmax(delta))
        peak = float(delta[worst])
        sum_squares = float(np.square(delta / peak).sum()) if peak > 0.0 else 0.0
        reference_max = float(row_norms(kept).max())
    at_time = float(vec.select(time, valid)[worst])
    return int(delta.size), peak, at_time, sum_squares, reference_max


def orthonormality(frame_q: FloatArray, valid: BoolArray) -> tuple[int, float, float, float]:
    """(count, max |Q^T Q - I|, min det Q, max det Q) of ``frame_q`` (N, 3, 3) where ``valid``."""
    q = vec.select(frame_q, valid)
    columns = [q[:, :, k] for k in range(3)]
    deviation = max(
        float(np.abs(vec.dot(columns[i], columns[j]) - (i == j)).max())
        for i in range(3)
        for j in range(i, 3)
    )
    det = vec.dot(columns[0], vec.cross(columns[1], columns[2]))  # T . (N x B)
    return int(q.shape[0]), deviation, float(det.min()), float(det.max())
