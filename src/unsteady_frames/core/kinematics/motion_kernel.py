"""Kernel: speed, tangential and normal acceleration of a motion given by v and a.

The per-sample twin of :func:`.motion_reference.motion`: applied to the transport
path's and the direct path's (v, a) alike, after both are computed.  The thresholds
come in as arguments (:func:`unsteady_frames.core.kinematics.steps.motion_limits`).
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.kernels import vec3
from unsteady_frames.core.kernels._jit import jit
from unsteady_frames.core.trajectory import FloatArray


@jit
def motion_kernel(
    velocity: FloatArray,
    acceleration: FloatArray,
    valid: np.ndarray,
    dt: FloatArray,
    limits: tuple[float, float],
    speed: FloatArray,
    tangential_acceleration: FloatArray,
    normal_acceleration: FloatArray,
    moving: np.ndarray,
) -> bool:
    """|v|, (v . a)/|v|, |v x a|/|v| and where the speed is nonzero, into the given arrays.

    Parameters
    ----------
    velocity, acceleration : ndarray, shape (N, 3)
        v and a (any components, the same for both).
    valid : ndarray of bool, shape (N,)
        Where v and a are defined.
    dt : ndarray, shape (N,)
        Local time step.
    limits : tuple of 2 floats
        ``SPEED_RTOL`` and ``PRODUCT_SAFE`` of :mod:`unsteady_frames.core.thresholds`.
    speed : ndarray, shape (N,)
        Out: |v| where ``valid``.
    tangential_acceleration, normal_acceleration : ndarray, shape (N,)
        Out: a_T and a_N where ``moving``.
    moving : ndarray of bool, shape (N,)
        Out: ``valid`` and |v| > ``SPEED_RTOL`` |a| dt.
    """
    speed_rtol, product_safe = limits
    ok = True
    n = velocity.shape[0]
    largest_speed = 0.0
    largest_acceleration = 0.0
    for i in range(n):
        s = vec3.norm(velocity[i, 0], velocity[i, 1], velocity[i, 2])
        m = vec3.norm(acceleration[i, 0], acceleration[i, 1], acceleration[i, 2])
        speed[i] = s
        normal_acceleration[i] = m  # |a| for now, overwritten below
        largest_speed = max(largest_speed, s)
        largest_acceleration = max(largest_acceleration, m)
    unscaled = largest_speed * largest_acceleration < product_safe
    for i in range(n):
        s = speed[i]
        is_moving = valid[i] and not s <= speed_rtol * (normal_acceleration[i] * dt[i])

        moving[i] = is_moving
        if not valid[i]:
            speed[i] = 0.0
        ok &= vec3.finite(speed[i], 0.0, 0.0)
        if not is_moving:
            tangential_acceleration[i] = 0.0
            normal_acceleration[i] = 0.0
            continue
        vx, vy, vz = velocity[i, 0], velocity[i, 1], velocity[i, 2]
        ax, ay, az = acceleration[i, 0], acceleration[i, 1], acceleration[i, 2]
        safe = s
        if not unscaled:  # products beyond the float range: from the unit-scaled velocity
            scale = vec3.scale_of(vx, vy, vz)
            vx, vy, vz = vx / scale, vy / scale, vz / scale
            safe = s / scale
        cx, cy, cz = vec3.cross(vx, vy, vz, ax, ay, az)
        tangential_acceleration[i] = vec3.dot(vx, vy, vz, ax, ay, az) / safe
        normal_acceleration[i] = vec3.norm(cx, cy, cz) / safe
        ok &= vec3.finite(speed[i], tangential_acceleration[i], normal_acceleration[i])
    return ok
