"""Moving frames of the mothership: Frenet, flight path, Bishop, measured attitude.

Each kind is one module returning a :class:`~unsteady_frames.core.frames.solution.FrameSolution`
(Q, omega_gs, alpha_gs, validity, reasons) plus what the direct approach
needs; :mod:`unsteady_frames.core.frames.kinds` names them and their specifications,
:mod:`unsteady_frames.core.frames.outputs` makes each the pipeline's frame step.
"""

from unsteady_frames.core.frames.attitude import (
    AttitudeFrame,
    attitude_from_euler_321,
    attitude_from_quaternions,
)
from unsteady_frames.core.frames.kinds import (
    FRAME_KINDS,
    AttitudeSpec,
    BishopSpec,
    FlightPathSpec,
    FrameKind,
    FrameSpec,
    FrenetSpec,
)
from unsteady_frames.core.frames.solution import FrameSolution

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
    "attitude_from_euler_321",
    "attitude_from_quaternions",
]
