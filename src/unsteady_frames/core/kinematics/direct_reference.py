"""Direct approach (math.md section 5, the report's section VI): the reference.

:mod:`.direct_kernel` is its compiled twin; for frames known only densely (Bishop,
attitude) :mod:`.direct_dense` gives the stencil Q' and Q'' it takes in their place.

r(t) = R(t) + Q(t) rbar(t) is differentiated as one function of t with jet
arithmetic (:mod:`unsteady_frames.core.jets`) through the norms, cross products and
quotients that build T, N and B from the derivatives of R.  Nothing here uses
the angular velocity, the angular acceleration or the Frenet-Serret
formulas: this is the independent check of :mod:`core.kinematics.transport_reference`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import jets
from unsteady_frames.core.kinematics.arrays import DirectArrays, PathInputs, put
from unsteady_frames.core.kinematics.frenet_reference import substitute_benign
from unsteady_frames.core.trajectory import FloatArray


@dataclass(frozen=True)
class FrameJet:
    """Jets of the Frenet unit vectors, each shape (K + 1, N, 3), GS components."""

    tangent: FloatArray
    normal: FloatArray
    binormal: FloatArray

    def derivatives_q(self) -> FloatArray:
        """Q = [T N B] and its time derivatives, shape (K + 1, N, 3, 3), columns T, N, B."""
        stacked = np.stack([self.tangent, self.normal, self.binormal], axis=-1)
        return jets.to_derivatives(stacked)


def frame_jet(mothership: FloatArray, order: int, *, scale: bool = True) -> FrameJet:
    """Jet of order ``order`` of T, N, B.

    Parameters
    ----------
    mothership : ndarray, shape (order + 3, N, 3)
        R, R', ..., R^(order + 2) in GS components, at samples where the
        frame is defined.
    scale : bool
        Unit-scale the jets of X' and X'' first (False only when the norms of
        the derivatives are known to lie in ``unsteady_frames.core.vec.SAFE_MIN`` .. ``SAFE_MAX``).
    """
    velocity = jets.from_derivatives(mothership[1 : order + 2])
    acceleration = jets.from_derivatives(mothership[2 : order + 3])
    # T and B do not change when X' and X'' are multiplied by positive constants: they
    # are formed from the unit-scaled jets, so that no square or product overflows.
    if scale:
        velocity = jets.unit_scaled(velocity)[0]
        acceleration = jets.unit_scaled(acceleration)[0]
    tangent = jets.normalize_scaled(velocity)
    binormal = jets.normalize_scaled(jets.cross(velocity, acceleration))
    normal = jets.cross(binormal, tangent)
    return FrameJet(tangent=tangent, normal=normal, binormal=binormal)


@dataclass(frozen=True)
class DirectKinematics:
    """r, v = r' and a = r'' of the MAV, shape (N, 3) each, GS components."""

    position_gs: FloatArray
    velocity_gs: FloatArray
    acceleration_gs: FloatArray


def direct_kinematics(
    mothership: FloatArray, rbar: FloatArray, frame: FrameJet | None = None
) -> DirectKinematics:
    """Differentiate r = R + T rbar_T + N rbar_N + B rbar_B twice, exactly.

    Parameters
    ----------
    mothership : ndarray, shape (5, N, 3)
        R to R'''' in GS components (the frame must be defined at every sample).
    rbar : ndarray, shape (3, N, 3)
        rbar, rbar', rbar'' in Frenet components.
    frame : FrameJet, optional
        ``frame_jet(mothership, order=2)``, when the caller has it already.
    """
    if frame is None:
        frame = frame_jet(mothership, order=2)
    rbar_jet = jets.from_derivatives(rbar[:3])
    position = jets.from_derivatives(mothership[:3])
    for axis, unit in enumerate((frame.tangent, frame.normal, frame.binormal)):
        position = position + jets.scale_vector(rbar_jet[:, :, axis], unit)
    r = jets.to_derivatives(position)
    return DirectKinematics(position_gs=r[0], velocity_gs=r[1], acceleration_gs=r[2])


def direct_step(given: PathInputs, out: DirectArrays) -> None:
    """Write the jets' Q, Q' and the direct r, v, a into ``out``, masked (math.md section 5).

    The inputs of the transport step, none of its code.
    """
    frame_valid = given.frame_valid
    regular = substitute_benign(given.mothership, ~frame_valid)
    jet = frame_jet(regular, order=2, scale=given.scaled)
    kinematics = direct_kinematics(regular, given.mav_relative[:3], jet)
    q_jet = jet.derivatives_q()
    usable = frame_valid & given.mav_relative_finite

    put(out.position_gs, kinematics.position_gs, usable)
    put(out.velocity_gs, kinematics.velocity_gs, usable)
    put(out.acceleration_gs, kinematics.acceleration_gs, usable)
    put(out.frame_q, q_jet[0], frame_valid)
    put(out.frame_q_rate, q_jet[1], frame_valid)
