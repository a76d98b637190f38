"""The frame step's contract, and the Frenet frame kind (math.md sections 2, 4, 7, 10).

A frame kind is a function of the mothership's derivative stack and its
classification that returns a :class:`FrameOutput`: Q = [e1 e2 e3] and the
jets of its columns (for the direct approach), omega and alpha (for the
transport theorem), computed independently of each other, and where the
frame is defined.  The pipeline takes any function of this shape
(:data:`FrameKind`); ``frenet`` is the one the analysis uses today.  A new
kind (flight path, Bishop, attitude; issue 13) is one module with one such
function, added to :data:`FRAME_KINDS`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Final, Literal

import numpy as np

from unsteady_frames.core.kinematics.direct_reference import FrameJet, frame_jet
from unsteady_frames.core.kinematics.frenet_reference import CurveState
from unsteady_frames.core.kinematics.transport_reference import regular_rotation
from unsteady_frames.core.names import Reason
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

DirectMethod = Literal["jets", "central_stencil", "one_sided_stencil"]
"""How the direct approach differentiated Q."""


@dataclass(frozen=True)
class FrameOutput:
    """The moving frame on a chunk, as the transport, direct and Euler steps consume it.

    Attributes
    ----------
    q : ndarray, shape (N, 3, 3)
        Q = [e1 e2 e3] as columns: maps frame components to GS components.
    jet : FrameJet
        Jets of Q's columns and their first two time derivatives, each (3, N, 3), GS.
    omega_gs, alpha_gs : ndarray, shape (N, 3)
        Angular velocity (rad/T) and acceleration (rad/T^2), GS components.
    omega_frame : ndarray, shape (N, 3)
        Angular velocity in frame components (rad/T).
    rotation_rate : ndarray, shape (N,)
        |omega| (rad/T), the frame's own time scale for the stencil checks.
    valid : ndarray of bool, shape (N,)
        Where the frame is defined (elsewhere every value is a regular stand-in).
    mothership : ndarray, shape (5, N, 3)
        R to R'''' the later steps use: R itself where ``valid``, a regular
        stand-in elsewhere (masked in the result).
    kind : str
        The frame kind's name (``frenet``, ``flight_path``, ``bishop``, ``attitude``).
    direct_method : str
        How ``jet`` was obtained: ``jets`` (exact, from the jets of R) or
        ``central_stencil`` / ``one_sided_stencil`` (on the frame's dense
        representation, approximate within ``rate_bounds``).
    rate_bounds : tuple of 2 ndarray of shape (N,), or None
        Bounds of the errors of Q' (1/T) and Q'' (1/T^2) in ``jet``; None when exact.
    reasons : tuple of (Reason, ndarray of bool, shape (N,))
        Flags of the frame beyond the mothership's own: where it is undefined
        (``vertical_track``), or where its data is extrapolated (``attitude_extrapolated``).
    orientation : callable or None
        Q (M, 3, 3) at any times (M,) given R, R', R'' there (3, M, 3), for the
        finite-difference check of r; None for Frenet (composed from R', R'').
    knots : ndarray or None
        Times where ``orientation`` is only piecewise smooth (an attitude
        spline's samples): the check's stencils stay inside one piece.
    """

    q: FloatArray
    jet: FrameJet
    omega_gs: FloatArray
    alpha_gs: FloatArray
    omega_frame: FloatArray
    rotation_rate: FloatArray
    valid: BoolArray
    mothership: FloatArray
    kind: str = "frenet"
    direct_method: DirectMethod = "jets"
    rate_bounds: tuple[FloatArray, FloatArray] | None = None
    reasons: tuple[tuple[Reason, BoolArray], ...] = ()
    orientation: Callable[[FloatArray, FloatArray], FloatArray] | None = None
    knots: FloatArray | None = None


FrameKind = Callable[[CurveState, FloatArray], FrameOutput]
"""A frame kind: the mothership's :class:`CurveState` and the chunk's times (N,) in,
the frame out."""


def frenet(mothership: CurveState, t: FloatArray | None = None) -> FrameOutput:
    """Build the mothership's Frenet frame T, N, B (math.md sections 2 and 4).

    omega and alpha come from the Darboux closed forms (curvature, torsion
    and their rates); the jets of T, N, B from jets of the normalised R' and
    R' x R''.  Where the frame is undefined, R's derivatives are replaced by
    a regular stand-in (:func:`core.kinematics.frenet_reference.substitute_benign`) first.

    Parameters
    ----------
    mothership : CurveState
        Of R, with derivatives of order 4 (shape (5, N, 3)).
    t : ndarray, shape (N,), optional
        The chunk's times (not needed).
    """
    regular, state, rotation = regular_rotation(
        mothership.derivatives, mothership.curved, mothership.scaled, mothership.frenet
    )
    return FrameOutput(
        q=state.frame_q,
        jet=frame_jet(regular, order=2, scale=mothership.scaled),
        omega_gs=rotation.omega_gs,
        alpha_gs=rotation.alpha_gs,
        omega_frame=rotation.omega_frenet,
        rotation_rate=state.speed * np.hypot(state.curvature, state.torsion),
        valid=mothership.curved,
        mothership=regular,
    )


FRAME_KINDS: Final[dict[str, FrameKind]] = {"frenet": frenet}
"""Every frame kind by name."""
