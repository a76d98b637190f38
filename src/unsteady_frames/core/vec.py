"""Row-wise vector algebra on stacks of 3-vectors, shape (..., 3).

Thin, allocation-lean replacements for ``np.cross``, ``np.linalg.norm`` and
``einsum`` dot products: on the short stacks the service sees (N ~ 100) the
generic numpy routines spend more time in argument handling than in
arithmetic.  :func:`norm` scales before squaring where the squares would
leave the float range, so it is exact to rounding from the smallest
subnormal to the largest float.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from unsteady_frames.core.trajectory import FloatArray

_SQUARES_MAX = 1e300
"""A sum of squares below this did not overflow."""
_SQUARES_MIN = 1e-290
"""A sum of squares above this kept its digits (no subnormal squares)."""


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross product of two stacks of 3-vectors (broadcasting).

    Not scaled: callers whose vectors may exceed 1e154 in norm pass unit-scaled
    vectors (:func:`scaled`) and multiply the scales back themselves.
    """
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


def max_abs(a: FloatArray) -> FloatArray:
    """Row-wise largest |component|, shape (...,)."""
    return np.maximum(np.maximum(np.abs(a[..., 0]), np.abs(a[..., 1])), np.abs(a[..., 2]))


def scaled(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Return ``(a / m, m)`` with ``m`` the row-wise largest |component| (1 where a row is 0).

    The scaled rows have components in [-1, 1] and a norm in [1, sqrt(3)]
    (or 0), so their products and squares stay inside the float range.
    """
    m = max_abs(a)
    m = np.where(m > 0.0, m, 1.0)
    return a / m[..., None], m


def scaled_if(a: FloatArray, scale: bool) -> tuple[FloatArray, FloatArray | float]:
    """Return :func:`scaled` of ``a`` when ``scale``, else ``(a, 1.0)`` (norms known safe)."""
    return scaled(a) if scale else (a, 1.0)


def norm(a: FloatArray) -> FloatArray:
    """Row-wise Euclidean norm, shape (...,); no overflow or underflow of the squares.

    The plain ``sqrt(a . a)`` where the squares are safely inside the float
    range; rows outside it (and rows of zeros) are recomputed scaled.
    """
    with np.errstate(over="ignore", under="ignore"):
        squares = dot(a, a)
    if squares.size == 0:
        return np.sqrt(squares)
    if squares.max() < _SQUARES_MAX and squares.min() > _SQUARES_MIN:
        return np.sqrt(squares)
    out = np.sqrt(squares)
    redo = ~((squares < _SQUARES_MAX) & (squares > _SQUARES_MIN))
    rows = a[redo]
    m = max_abs(rows)
    safe_m = np.where(m > 0.0, m, 1.0)
    u = rows / safe_m[..., None]
    out[redo] = np.sqrt(dot(u, u)) * safe_m
    return out


SAFE_MIN, SAFE_MAX = 1e-60, 1e60
"""Norms in this range multiply, up to five at a time, without leaving the float range."""


def in_safe_range(*norms: FloatArray) -> bool:
    """Every nonzero entry of every array of norms lies in [SAFE_MIN, SAFE_MAX].

    Formulas whose terms are products of at most five such norms may then be
    evaluated unscaled; otherwise callers scale (:func:`scaled`).
    """
    for n in norms:
        if n.size and not (
            n.max() <= SAFE_MAX and np.min(n, where=n > 0.0, initial=np.inf) >= SAFE_MIN
        ):
            return False
    return True


def select(a: FloatArray, rows: NDArray[np.bool_]) -> FloatArray:
    """``a[rows]``, without the copy when every row is selected."""
    return a if rows.all() else a[rows]


def columns_times(q: FloatArray, x: FloatArray) -> FloatArray:
    """Row-wise matrix-vector product ``q @ x`` for q (N, 3, 3) and x (N, 3)."""
    return q[:, :, 0] * x[:, 0:1] + q[:, :, 1] * x[:, 1:2] + q[:, :, 2] * x[:, 2:3]


def unit(a: FloatArray) -> FloatArray:
    """Return the rows of ``a`` (..., 3) divided by their norms; rows of norm 0 stay 0."""
    size = norm(a)
    return a / np.where(size > 0.0, size, 1.0)[..., None]


def right_handed(e1: FloatArray, e2: FloatArray) -> FloatArray:
    """Return Q = [e1 e2 e1 x e2] (..., 3, 3) from two stacks of orthonormal columns (..., 3)."""
    return np.stack([e1, e2, cross(e1, e2)], axis=-1)
