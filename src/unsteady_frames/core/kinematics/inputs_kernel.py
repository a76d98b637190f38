"""Kernel: where a curve's evaluated derivatives are finite, and X, X', X'' copied out.

The per-sample twin of :func:`.inputs_reference.inputs_step`: where every
derivative is finite, and the copy of X, X' and X'' into the returned series, in
one pass.  The derivatives themselves are not changed (they may be
the trajectory's own array): the caller zeroes a copy when some sample is not
finite.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.kernels import vec3
from unsteady_frames.core.kernels._jit import jit
from unsteady_frames.core.trajectory import FloatArray


@jit
def inputs_kernel(
    d: FloatArray,
    position: FloatArray,
    velocity: FloatArray,
    acceleration: FloatArray,
    finite: np.ndarray,
) -> int:
    """Mark where every derivative is finite; copy X, X', X'' out; count the others.

    Parameters
    ----------
    d : ndarray, shape (K + 1, N, 3), K >= 2
        X .. X^(K) as evaluated (read only).
    position, velocity, acceleration : ndarray, shape (N, 3)
        Out: X, X', X'' where ``finite``, 0 elsewhere.
    finite : ndarray of bool, shape (N,)
        Out: where every derivative is finite.

    Returns
    -------
    int
        The samples that are not ``finite``.
    """
    orders = d.shape[0]
    missing = 0
    for i in range(d.shape[1]):
        ok = True
        for k in range(orders):
            ok &= vec3.finite(d[k, i, 0], d[k, i, 1], d[k, i, 2])
        finite[i] = ok
        if not ok:
            missing += 1
        for c in range(3):
            position[i, c] = d[0, i, c] if ok else 0.0
            velocity[i, c] = d[1, i, c] if ok else 0.0
            acceleration[i, c] = d[2, i, c] if ok else 0.0
    return missing
