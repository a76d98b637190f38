"""The Frenet-Serret frame as a frame kind: today's behaviour (math.md sections 2 to 4).

Q = [T N B], omega = s tau T + s kappa B (Darboux), alpha in closed form
(:func:`core.kinematics.transport_reference.darboux_rotation`); the direct approach differentiates
T, N, B by jets (:func:`core.kinematics.direct_reference.frame_jet`).  Undefined where the speed
or the curvature vanishes (``zero_speed``, ``zero_curvature``).
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.frames.solution import FrameSolution, disjoint_reasons
from unsteady_frames.core.kinematics.direct_reference import frame_jet
from unsteady_frames.core.kinematics.frenet_reference import frenet_state, substitute_benign
from unsteady_frames.core.kinematics.transport_reference import darboux_rotation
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
    norms = [vec.norm(x) for x in mothership[1:]]
    scaled = not vec.in_safe_range(*norms)
    state = frenet_state(mothership[1], mothership[2], mothership[3], scale=scaled)
    m1, m2 = state.scales
    speed_change = thresholds.change_over_step(norms[1:2], dt)
    moving = ok & ~thresholds.zero_speed(state.speed, speed_change, m1)
    floor = thresholds.ACCELERATION_RTOL * thresholds.change_over_step(norms[2:3], dt) / m2
    curved = moving & ~thresholds.collinear(
        state.scaled_cross_norm, state.scaled_speed, state.scaled_acceleration_norm, floor
    )
    regular = mothership if curved.all() else substitute_benign(mothership, ~curved)
    if regular is not mothership:
        state = frenet_state(regular[1], regular[2], regular[3], scale=scaled)
    rotation = darboux_rotation(state, *regular[1:5], scale=scaled)
    return FrameSolution(
        frame_q=state.frame_q,
        omega_gs=rotation.omega_gs,
        alpha_gs=rotation.alpha_gs,
        valid=curved,
        reasons=disjoint_reasons(
            ("not_finite", ~ok), ("zero_speed", ok & ~moving), ("zero_curvature", ~curved)
        ),
    )


def frenet_derivatives(mothership: FloatArray, order: int) -> FloatArray:
    """Q = [T N B] and its derivatives by jets, shape (order + 1, N, 3, 3) (no omega used).

    ``mothership`` is R .. R^(order + 2), shape (order + 3, N, 3), regular at
    every sample (stand-ins where the frame is undefined).
    """
    norms = [vec.norm(x) for x in mothership[1:]]
    return frame_jet(mothership, order, scale=not vec.in_safe_range(*norms)).derivatives_q()


def frenet_orientation(velocity: FloatArray, acceleration: FloatArray) -> FloatArray:
    """Q = [T N B] from R' and R'' (each (N, 3)), shape (N, 3, 3); finite everywhere."""
    return frenet_state(velocity, acceleration, np.zeros_like(velocity)).frame_q
