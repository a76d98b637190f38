"""Moving frames of the mothership: Frenet, flight path, Bishop, measured attitude.

Each kind is one module returning a :class:`~core.frames.solution.FrameSolution`
(Q, omega_gs, alpha_gs, validity, reasons) plus what the direct approach
needs; :mod:`core.frames.kinds` puts them behind one interface.
"""

from core.frames.attitude import AttitudeFrame, attitude_from_euler_321, attitude_from_quaternions
from core.frames.kinds import (
    FRAME_KINDS,
    AttitudeSpec,
    BishopSpec,
    FlightPathSpec,
    FrameKind,
    FrameSpec,
    FrenetSpec,
    MovingFrame,
    moving_frame,
)
from core.frames.solution import FrameSolution

__all__ = [
    "FRAME_KINDS",
    "AttitudeFrame",
    "AttitudeSpec",
    "BishopSpec",
    "FlightPathSpec",
    "FrameKind",
    "FrameSolution",
    "FrameSpec",
    "FrenetSpec",
    "MovingFrame",
    "attitude_from_euler_321",
    "attitude_from_quaternions",
    "moving_frame",
]
