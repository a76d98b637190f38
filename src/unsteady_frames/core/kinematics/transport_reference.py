"""Rotating-frame approach (math.md section 4, the report's section V, corrected): reference.

:mod:`.transport_kernel` is its compiled twin; nothing here is shared with the direct path.

The mothership's Frenet frame rotates with the Darboux vector; the MAV's
velocity and acceleration follow from the transport theorem applied to the
relative position ``rho = Q rbar`` (never the full r).

Every function here expects samples where the mothership's frame is defined
(speed and X' x X'' nonzero); the analysis substitutes a regular sample
elsewhere and masks the result.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.kinematics.arrays import PathInputs, TransportArrays, put_fields
from unsteady_frames.core.kinematics.frenet_reference import (
    FrenetState,
    frenet_state,
    substitute_benign,
)
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


@dataclass(frozen=True)
class FrameRotation:
    """Angular velocity and acceleration of the Frenet frame.

    Attributes
    ----------
    omega_gs : ndarray, shape (N, 3)
        Darboux vector s tau T + s kappa B, rad/time, GS components.
    omega_frenet : ndarray, shape (N, 3)
        (s tau, 0, s kappa), Frenet components.
    alpha_gs : ndarray, shape (N, 3)
        (s tau)' T + (s kappa)' B, rad/time^2, GS components.
    """

    omega_gs: FloatArray
    omega_frenet: FloatArray
    alpha_gs: FloatArray


def darboux_rotation(
    frame: FrenetState,
    d1: FloatArray,
    d2: FloatArray,
    d3: FloatArray,
    d4: FloatArray,
    *,
    scale: bool = True,
) -> FrameRotation:
    """Closed-form omega and alpha of the Frenet frame of X(t).

    Parameters
    ----------
    frame : FrenetState
        Frenet state of X built from ``d1, d2, d3``.
    d1, d2, d3, d4 : ndarray, shape (N, 3)
        X', X'', X''', X'''' in GS components.
    scale : bool
        Work with unit-scaled X''' and X'''' (False only when the norms of X' to
        X'''' are known to lie in ``unsteady_frames.core.vec.SAFE_MIN`` .. ``SAFE_MAX`` and
        ``frame`` was computed unscaled).
    """
    # Written with the unit-scaled derivatives X^(k) / m_k of the Frenet state, so that
    # no intermediate (|c|^2 with c = X' x X'', s^3, ...) leaves the float range:
    #   c = m1 m2 ch,  c' = X' x X''' = m1 m3 (u x z),  c . c' = m1^2 m2 m3 (ch . (u x z)).
    s = frame.speed
    s_rate = frame.tangential_acceleration
    tau = frame.torsion
    m1, m2 = frame.scales
    z, m3 = vec.scaled_if(d3, scale)
    y, m4 = vec.scaled_if(d4, scale)
    u = d1 / m1[:, None] if isinstance(m1, np.ndarray) else d1
    ch, ch_norm = frame.scaled_cross, frame.scaled_cross_norm
    u_norm = s / m1
    cz = vec.cross(u, z)
    c_dot_c_rate = vec.dot(ch, cz)  # (c . c') / (m1^2 m2 m3)

    s_kappa = frame.normal_acceleration / s  # |c| / s^2
    s_tau = s * tau
    # (s kappa)' = (c . c') / (|c| s^2) - 2 |c| s' / s^3
    s_kappa_rate = (m3 / m1) * c_dot_c_rate / (ch_norm * u_norm**2) - 2.0 * s_kappa * s_rate / s
    # tau' = ((c' . X''' + c . X'''') |c|^2 - 2 (c . X''') (c . c')) / |c|^4, with
    # tau = (c . X''') / |c|^2 so that no |c|^4 is formed.
    # 0 where X''' = 0 even when (m3 / m2) / m2 overflows (a tiny R''): never inf * 0
    cz_z = vec.dot(cz, z)
    with np.errstate(over="ignore", invalid="ignore"):
        first = np.where(cz_z != 0.0, (m3 / m1) * (m3 / m2) / m2 * cz_z, cz_z)
    tau_rate = (
        first + (m4 / m1) / m2 * vec.dot(ch, y) - 2.0 * tau * (m3 / m2) * c_dot_c_rate
    ) / ch_norm**2
    s_tau_rate = s_rate * tau + s * tau_rate

    tangent, binormal = frame.tangent, frame.binormal
    omega_gs = s_tau[:, None] * tangent + s_kappa[:, None] * binormal
    alpha_gs = s_tau_rate[:, None] * tangent + s_kappa_rate[:, None] * binormal
    omega_frenet = np.stack([s_tau, np.zeros_like(s_tau), s_kappa], axis=-1)
    return FrameRotation(omega_gs=omega_gs, omega_frenet=omega_frenet, alpha_gs=alpha_gs)


def regular_rotation(
    derivatives: FloatArray,
    valid: BoolArray,
    scaled: bool,
    state: FrenetState | None = None,
) -> tuple[FloatArray, FrenetState, FrameRotation]:
    """Return R with stand-ins where the frame is undefined, its Frenet state, and omega, alpha.

    ``derivatives`` (5, N, 3): R to R''''; ``valid`` (N,): where the frame is defined;
    ``state``: the Frenet state of ``derivatives`` when the caller has it (used as it is
    when the frame is defined everywhere).  Undefined samples get the regular
    stand-in of :func:`.frenet_reference.substitute_benign`, masked by the caller.
    """
    if state is not None and valid.all():  # the usual case: nothing to replace
        regular = derivatives
    else:
        regular = substitute_benign(derivatives, ~valid)
        state = frenet_state(regular[1], regular[2], regular[3], scale=scaled)
    return regular, state, darboux_rotation(state, *regular[1:5], scale=scaled)


def frenet_to_gs(frame_q: FloatArray, vectors_frenet: FloatArray) -> FloatArray:
    """Map Frenet components to GS components: ``Q x``.

    Parameters
    ----------
    frame_q : ndarray, shape (N, 3, 3)
        Q = [T N B] as columns.
    vectors_frenet : ndarray, shape (N, 3)
    """
    return vec.columns_times(frame_q, vectors_frenet)


@dataclass(frozen=True)
class TransportKinematics:
    """The MAV's motion from the transport theorem, GS components.

    ``relative_position_gs`` is rho = Q rbar; ``position_gs`` r = R + rho;
    ``velocity_gs`` and ``acceleration_gs`` v and a.
    """

    relative_position_gs: FloatArray
    position_gs: FloatArray
    velocity_gs: FloatArray
    acceleration_gs: FloatArray


def transport_kinematics(
    mothership: FloatArray,
    frame_q: FloatArray,
    rbar: FloatArray,
    rotation: FrameRotation,
) -> TransportKinematics:
    """r, v and a of the MAV from the transport theorem.

    Parameters
    ----------
    mothership : ndarray, shape (3, N, 3)
        R, R', R'' in GS components.
    frame_q : ndarray, shape (N, 3, 3)
        Q = [T N B] of the mothership.
    rbar : ndarray, shape (3, N, 3)
        rbar, rbar', rbar'' in Frenet components.
    rotation : FrameRotation
    """
    rho = frenet_to_gs(frame_q, rbar[0])
    rel_velocity_gs = frenet_to_gs(frame_q, rbar[1])  # Q rbar', seen in the rotating frame
    rel_acceleration_gs = frenet_to_gs(frame_q, rbar[2])
    omega, alpha = rotation.omega_gs, rotation.alpha_gs
    velocity = mothership[1] + rel_velocity_gs + vec.cross(omega, rho)
    acceleration = (
        mothership[2]
        + rel_acceleration_gs
        + vec.cross(alpha, rho)
        + 2.0 * vec.cross(omega, rel_velocity_gs)
        + vec.cross(omega, vec.cross(omega, rho))
    )
    return TransportKinematics(
        relative_position_gs=rho,
        position_gs=mothership[0] + rho,
        velocity_gs=velocity,
        acceleration_gs=acceleration,
    )


def transport_step(given: PathInputs, out: TransportArrays) -> None:
    """Write Darboux omega, alpha and the transport theorem's r, v, a into ``out``, masked."""
    frame_valid = given.frame_valid
    regular, frame, rotation = regular_rotation(given.mothership, frame_valid, given.scaled)
    rbar = given.mav_relative[:3]
    kinematics = transport_kinematics(regular[:3], frame.frame_q, rbar, rotation)
    usable = frame_valid & given.mav_relative_finite

    put_fields(out, rotation, frame_valid, "omega_gs", "omega_frenet", "alpha_gs")
    moved = ("relative_position_gs", "position_gs", "velocity_gs", "acceleration_gs")
    put_fields(out, kinematics, usable, *moved)
