"""Row-wise vector algebra on stacks of 3-vectors, shape (..., 3).

Thin, allocation-lean replacements for ``np.cross``, ``np.linalg.norm`` and
``einsum`` dot products: on the short stacks the service sees (N ~ 100) the
generic numpy routines spend more time in argument handling than in
arithmetic.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from core.trajectory import FloatArray


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross product of two stacks of 3-vectors (broadcasting)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def dot(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise dot product, shape (...,)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def norm(a: FloatArray) -> FloatArray:
    """Row-wise Euclidean norm, shape (...,)."""
    return np.sqrt(dot(a, a))


def select(a: FloatArray, rows: NDArray[np.bool_]) -> FloatArray:
    """``a[rows]``, without the copy when every row is selected."""
    return a if rows.all() else a[rows]


def columns_times(q: FloatArray, x: FloatArray) -> FloatArray:
    """Row-wise matrix-vector product ``q @ x`` for q (N, 3, 3) and x (N, 3)."""
    return q[:, :, 0] * x[:, 0:1] + q[:, :, 1] * x[:, 1:2] + q[:, :, 2] * x[:, 2:3]
