"""Kernels: the consistency report's per-chunk statistics in one pass over the samples.

The per-sample twins of :meth:`unsteady_frames.core.consistency.ComparisonAccumulator.add`
(norms of the differences, their maximum and where, their sum of squares
relative to it, the largest reference) and of
:meth:`unsteady_frames.core.consistency.OrthonormalityAccumulator.add` (max |Q^T Q - I|, the
range of det Q).  Sums are taken in sample order, so ``rms`` may differ from
numpy's pairwise sum in the last bits.
"""

from __future__ import annotations

import math

import numpy as np

from unsteady_frames.core.kernels import vec3
from unsteady_frames.core.kernels._jit import jit
from unsteady_frames.core.trajectory import FloatArray


@jit
def _row_norm(x: FloatArray, i: int) -> float:
    """|x[i]| as ``comparison_reference.row_norms``: abs, the 3-vector norm, or scaled for more."""
    columns = x.shape[1]
    if columns == 1:
        return float(abs(x[i, 0]))
    if columns == 3:
        return vec3.norm(x[i, 0], x[i, 1], x[i, 2])
    m = 0.0
    for c in range(columns):
        m = max(m, abs(x[i, c]))
    safe = m if m > 0.0 else 1.0
    total = 0.0
    for c in range(columns):
        u = x[i, c] / safe
        total += u * u
    return math.sqrt(total) * safe


_PLAIN_SQUARES = 1e140
"""A largest |delta| within 1 / this .. this: its square and the squares' sum stay in range."""
_SQUARES_MIN, _SQUARES_MAX = 1e-290, 1e300
"""A sum of squares in this range is :func:`core.kernels.vec3.norm`'s, squared (as there)."""
_BELOW = 1.0 - 1e-14
"""A square under ``_BELOW * peak^2`` has its root under ``peak``: no root needed."""


@jit
def _delta_norm(value: FloatArray, reference: FloatArray, i: int, delta: FloatArray) -> float:
    """|value[i] - reference[i]| (``delta`` is scratch, shape (1, C))."""
    for c in range(value.shape[1]):
        delta[0, c] = value[i, c] - reference[i, c]
    return _row_norm(delta, 0)


@jit
def _squares(x: float, y: float, z: float) -> float:
    """x^2 + y^2 + z^2, or -1 where it is outside the safe range (then take the norm)."""
    squares = x * x + y * y + z * z
    return squares if _SQUARES_MIN < squares < _SQUARES_MAX else -1.0


@jit
def comparison_kernel(
    time: FloatArray, value: FloatArray, reference: FloatArray, valid: np.ndarray
) -> tuple[int, float, float, float, float]:
    """(count, max |delta|, its time, sum (|delta| / max)^2, max |reference|) where ``valid``.

    ``value`` and ``reference`` have shape (N, C): C = 1 (scalars), 3 (vectors)
    or more (matrices, flattened).  The first sample of the largest |delta| wins.
    One pass: the plain sum of squares, divided by max^2 at the end, unless the
    largest |delta| is so large or small that squares could leave the float
    range (then a second pass sums (|delta| / max)^2).  For vectors a root is
    taken only where the square may beat the largest so far.
    """
    n, columns = value.shape
    delta = np.empty((1, columns))
    count = 0
    peak = -1.0
    peak_squares = -1.0
    at_time = 0.0
    reference_max = 0.0
    reference_squares = 0.0
    plain_squares = 0.0
    for i in range(n):
        if not valid[i]:
            continue
        count += 1
        if columns == 3:
            dx = value[i, 0] - reference[i, 0]
            dy = value[i, 1] - reference[i, 1]
            dz = value[i, 2] - reference[i, 2]
            squares = _squares(dx, dy, dz)
            if squares >= 0.0:
                plain_squares += squares
                if squares >= _BELOW * peak_squares:
                    d = math.sqrt(squares)
                    if d > peak:
                        peak, at_time = d, time[i]
                        peak_squares = squares
            elif dx == 0.0 and dy == 0.0 and dz == 0.0:
                if peak < 0.0:
                    peak, at_time, peak_squares = 0.0, time[i], 0.0
            else:  # extreme or not finite: the norm, exactly as the other samples' root
                d = vec3.norm(dx, dy, dz)
                plain_squares += d * d
                if d > peak or (d != d and peak == peak):  # the first NaN wins, as np.argmax
                    peak, at_time = d, time[i]
                    peak_squares = d * d if d < _PLAIN_SQUARES else math.inf
            r_squares = _squares(reference[i, 0], reference[i, 1], reference[i, 2])
            if r_squares < 0.0 or r_squares > _BELOW * reference_squares:
                reference_max = max(reference_max, _row_norm(reference, i))
                reference_squares = reference_max * reference_max
            continue
        d = _delta_norm(value, reference, i, delta)
        plain_squares += d * d
        if d > peak or (d != d and peak == peak):  # the first NaN wins, as np.argmax
            peak, at_time = d, time[i]
        reference_max = max(reference_max, _row_norm(reference, i))
    sum_squares = 0.0
    if peak > 0.0:
        if 1.0 / _PLAIN_SQUARES < peak < _PLAIN_SQUARES:
            sum_squares = plain_squares / peak / peak
        else:
            for i in range(n):
                if valid[i]:
                    r = _delta_norm(value, reference, i, delta) / peak
                    sum_squares += r * r
    return count, peak if count else 0.0, at_time, sum_squares, reference_max


@jit
def orthonormality_kernel(
    frame_q: FloatArray, valid: np.ndarray, transposed: bool
) -> tuple[int, float, float, float]:
    """(count, max |Q^T Q - I|, min det Q, max det Q) over the frames (N, 3, 3) where ``valid``.

    ``transposed``: the array holds G = Q^T (the same numbers, read row for column).
    """
    count = 0
    deviation = 0.0
    det_min = math.inf
    det_max = -math.inf
    q = np.empty((3, 3))
    for n in range(frame_q.shape[0]):
        if not valid[n]:
            continue
        count += 1
        for i in range(3):
            for j in range(3):
                q[i, j] = frame_q[n, j, i] if transposed else frame_q[n, i, j]
        for i in range(3):
            for j in range(i, 3):
                dot = q[0, i] * q[0, j] + q[1, i] * q[1, j] + q[2, i] * q[2, j]
                deviation = max(deviation, abs(dot - (1.0 if i == j else 0.0)))
        nx, ny, nz = vec3.cross(q[0, 1], q[1, 1], q[2, 1], q[0, 2], q[1, 2], q[2, 2])
        det = q[0, 0] * nx + q[1, 0] * ny + q[2, 0] * nz  # T . (N x B)
        det_min = min(det_min, det)
        det_max = max(det_max, det)
    return count, deviation, det_min, det_max


@jit
def all_finite(values: FloatArray) -> bool:
    """Whether every number of the 1-D array ``values`` is finite."""
    for x in values:
        if not math.isfinite(x):
            return False
    return True


def _plain(x: np.ndarray, rows: bool = False) -> np.ndarray:
    """``x`` as a C-contiguous, writeable array (of rows: 2-D), one compiled type per kernel.

    Strided or read-only views are copied; contiguous arrays pass as they are.
    """
    if rows:
        x = x.reshape(x.shape[0], -1)
    if x.flags.c_contiguous and x.flags.writeable:
        return x
    return np.array(x, order="C")


def compare(
    time: FloatArray, value: FloatArray, reference: FloatArray, valid: np.ndarray
) -> tuple[int, float, float, float, float]:
    """:func:`comparison_kernel` on any layout of the inputs (float64 and bool)."""
    return comparison_kernel(
        _plain(time), _plain(value, rows=True), _plain(reference, rows=True), _plain(valid)
    )


def orthonormality(frame_q: FloatArray, valid: np.ndarray) -> tuple[int, float, float, float]:
    """:func:`orthonormality_kernel` on any layout of the inputs.

    A transposed view of a C-contiguous G (``np.swapaxes(rotation, -1, -2)``)
    is read in place rather than copied.
    """
    rotation = np.swapaxes(frame_q, -1, -2)
    if not frame_q.flags.c_contiguous and rotation.flags.c_contiguous:
        return orthonormality_kernel(rotation, _plain(valid), True)
    return orthonormality_kernel(_plain(frame_q), _plain(valid), False)
