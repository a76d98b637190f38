"""Speed, tangential and normal acceleration of a motion given by v and a: the reference.

Applied to the transport path's and the direct path's (v, a) alike, after both
are computed (math.md section 2); :mod:`.motion_kernel` is the compiled twin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.kinematics.arrays import MotionArrays, put
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


@dataclass(frozen=True)
class Motion:
    """Speed (L/T), a_T and a_N (L/T^2) of a motion, each (N,), and where it moves."""

    speed: FloatArray
    tangential_acceleration: FloatArray
    normal_acceleration: FloatArray
    moving: BoolArray


def motion(
    velocity: FloatArray, acceleration: FloatArray, valid: BoolArray, dt: FloatArray
) -> Motion:
    """Compute speed, a_T and a_N of (v, a), each (N, 3), GS (math.md section 2)."""
    speed = vec.norm(velocity)
    magnitude = vec.norm(acceleration)
    moving = valid & ~thresholds.zero_speed(speed, magnitude * dt)
    if float(speed.max(initial=0.0)) * float(magnitude.max(initial=0.0)) < thresholds.PRODUCT_SAFE:
        safe = np.where(moving, speed, 1.0)
        a_t = vec.dot(velocity, acceleration) / safe
        a_n = vec.norm(vec.cross(velocity, acceleration)) / safe
    else:  # products beyond the float range: from the unit-scaled velocity
        unit_velocity, scale = vec.scaled(velocity)
        safe = np.where(moving, speed / scale, 1.0)
        a_t = vec.dot(unit_velocity, acceleration) / safe
        a_n = vec.norm(vec.cross(unit_velocity, acceleration)) / safe
    return Motion(speed, a_t, a_n, moving)


def motion_step(
    velocity: FloatArray,
    acceleration: FloatArray,
    valid: BoolArray,
    dt: FloatArray,
    out: MotionArrays,
) -> None:
    """Write speed, a_T, a_N of (v, a) and where the speed is nonzero into ``out``, masked."""
    found = motion(velocity, acceleration, valid, dt)
    put(out.speed, found.speed, valid)
    put(out.tangential_acceleration, found.tangential_acceleration, found.moving)
    put(out.normal_acceleration, found.normal_acceleration, found.moving)
    out.moving[:] = found.moving
