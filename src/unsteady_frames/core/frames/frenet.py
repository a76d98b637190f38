"""The Frenet-Serret frame as a frame kind of :mod:`unsteady_frames.core.frames` (sections 2, 4).

Q = [T N B], omega = s tau T + s kappa B (Darboux), alpha in closed form
(:func:`unsteady_frames.core.kinematics.transport_reference.regular_rotation`), on the
classification of :func:`unsteady_frames.core.kinematics.frenet_reference.classify`.
Undefined where the speed or the curvature vanishes (``zero_speed``, ``zero_curvature``).
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.frames.solution import FrameSolution, disjoint_reasons
from unsteady_frames.core.kinematics.frenet_reference import classify, frenet_state
from unsteady_frames.core.kinematics.transport_reference import regular_rotation
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


def frenet_frame(
    mothership: FloatArray, dt: FloatArray, *, finite: BoolArray | None = None
) -> FrameSolution:
    """Compute the Frenet frame of R, its Darboux omega and alpha, and its validity.

    Parameters
    ----------
    mothership : ndarray, shape (5, N, 3)
        R .. R'''' at the samples, GS components (non-finite samples zeroed).
    dt : ndarray, shape (N,)
        Local grid step (:func:`unsteady_frames.core.thresholds.local_step`).
    finite : ndarray of bool, shape (N,), optional
        Where the derivatives are finite.

    Returns
    -------
    FrameSolution
        Reasons ``not_finite``, ``zero_speed`` and ``zero_curvature``, decided
        as in the analysis (:mod:`unsteady_frames.core.thresholds`).
    """
    ok = np.ones(mothership.shape[1], dtype=bool) if finite is None else finite
    curve = classify(mothership, ok, dt)
    _, state, rotation = regular_rotation(mothership, curve.curved, curve.scaled, curve.frenet)
    return FrameSolution(
        frame_q=state.frame_q,
        omega_gs=rotation.omega_gs,
        alpha_gs=rotation.alpha_gs,
        valid=curve.curved,
        reasons=disjoint_reasons(
            ("not_finite", ~ok),
            ("zero_speed", ok & ~curve.moving),
            ("zero_curvature", ~curve.curved),
        ),
    )


def frenet_orientation(velocity: FloatArray, acceleration: FloatArray) -> FloatArray:
    """Q = [T N B] from R' and R'' (each (N, 3)), shape (N, 3, 3); finite everywhere."""
    return frenet_state(velocity, acceleration, np.zeros_like(velocity)).frame_q
