"""The chunk's inputs: each trajectory's derivatives on the chunk's times (math.md section 1)."""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.kinematics.inputs_reference import finite_samples
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory

MOTHERSHIP_ORDER = 4
"""Derivatives of R consumed: alpha needs tau', hence R''''."""


MAV_RELATIVE_ORDER = 3
"""Derivatives of rbar consumed: rbar'' for the transport theorem, rbar''' for its torsion."""


MAV_ORDER = MAV_RELATIVE_ORDER
"""Old name of :data:`MAV_RELATIVE_ORDER`."""


def evaluate(trajectory: Trajectory, t: FloatArray, order: int) -> tuple[FloatArray, BoolArray]:
    """Evaluate a trajectory's derivatives, non-finite samples zeroed (math.md section 1).

    Returns
    -------
    values : ndarray, shape (order + 1, N, 3)
        X, X', ..., X^(order) at the times ``t`` (shape (N,), T).
    finite : ndarray of bool, shape (N,)
        Where every derivative is finite.
    """
    with np.errstate(all="ignore"):
        values = np.asarray(trajectory.derivatives(t, order), dtype=np.float64)
    finite = finite_samples(values)

    if not finite.all():
        values = np.where(finite[None, :, None], values, 0.0)
    return values, finite
