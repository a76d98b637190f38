"""Where a curve's evaluated derivatives are finite, and X, X', X'' copied out: the reference.

:mod:`.inputs_kernel` is the compiled twin.  The derivatives themselves are not
changed (they may be the trajectory's own array).
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.kinematics.arrays import InputArrays, put
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


def finite_samples(d: FloatArray) -> BoolArray:
    """Return where every derivative of ``d`` (K + 1, N, 3) is finite, shape (N,)."""
    # all(axis=0).all(axis=1): 3x faster than all(axis=(0, 2)) on (K + 1, N, 3)
    finite: BoolArray = np.asarray(np.asarray(np.isfinite(d).all(axis=0)).all(axis=1))
    return finite


def inputs_step(d: FloatArray, out: InputArrays) -> int:
    """Mark where ``d`` is finite, copy X, X', X'' out (0 elsewhere); the samples that are not."""
    finite = out.finite
    finite[:] = finite_samples(d)
    put(out.position, d[0], finite)
    put(out.velocity, d[1], finite)
    put(out.acceleration, d[2], finite)
    return int(finite.size - np.count_nonzero(finite))
