"""The kernels' numpy reference: the same functions as :mod:`core.kernels.steps`, readable.

Each function runs the vectorised numpy code of :mod:`unsteady_frames.core.frenet`,
:mod:`unsteady_frames.core.thresholds`, :mod:`unsteady_frames.core.rotating`,
:mod:`unsteady_frames.core.direct` and
:mod:`unsteady_frames.core.euler` on a whole chunk and writes the result into the given
arrays, 0 where a mask is False.  It is what the compiled kernels are tested
against, and the fallback where numba is missing.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.direct import direct_kinematics, frame_jet
from unsteady_frames.core.euler import body_rates_313, euler_angles_313
from unsteady_frames.core.frenet import frenet_state, substitute_benign
from unsteady_frames.core.kernels.arrays import (
    CurveArrays,
    DirectArrays,
    EulerArrays,
    MotionArrays,
    TransportArrays,
)
from unsteady_frames.core.rotating import darboux_rotation, frenet_to_gs, transport_kinematics
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


def _put(out: FloatArray, values: FloatArray, valid: BoolArray) -> None:
    """``out[:] = values`` where ``valid`` (shape (N,)), 0 elsewhere."""
    shape = valid.shape + (1,) * (values.ndim - 1)
    np.copyto(out, np.where(valid.reshape(shape), values, 0.0))


def needs_scaling(d: FloatArray, first: int, last: int) -> bool:
    """Whether the norms of ``d[first]`` .. ``d[last]`` leave ``core.vec``'s safe range."""
    return not vec.in_safe_range(*[vec.norm(x) for x in d[first : last + 1]])


def inputs(
    d: FloatArray,
    position: FloatArray,
    velocity: FloatArray,
    acceleration: FloatArray,
    finite: BoolArray,
) -> int:
    """Mark where ``d`` is finite, copy X, X', X'' out (0 elsewhere); the samples that are not."""
    finite[:] = np.asarray(np.isfinite(d).all(axis=0)).all(axis=1)
    _put(position, d[0], finite)
    _put(velocity, d[1], finite)
    _put(acceleration, d[2], finite)
    return int(finite.size - np.count_nonzero(finite))


def curve(d: FloatArray, dt: FloatArray, finite: BoolArray, scaled: bool, out: CurveArrays) -> None:
    """Frenet state and (moving, curved) of a curve: :func:`core.pipeline.classify`."""
    from unsteady_frames.core.pipeline import classify

    classified = classify(d, finite, dt)
    assert classified.scaled == scaled
    state = classified.frenet
    moving, curved = classified.moving, classified.curved
    _put(out.speed, state.speed, finite)
    _put(out.tangential_acceleration, state.tangential_acceleration, moving)
    _put(out.normal_acceleration, state.normal_acceleration, moving)
    _put(out.curvature, state.curvature, moving)
    _put(out.torsion, state.torsion, curved)
    _put(out.tangent, state.tangent, moving)
    _put(out.normal, state.normal, curved)
    _put(out.binormal, state.binormal, curved)
    out.moving[:] = moving
    out.curved[:] = curved


def transport(
    mothership: FloatArray,
    mav_relative: FloatArray,
    frame_valid: BoolArray,
    mav_relative_finite: BoolArray,
    scaled: bool,
    out: TransportArrays,
) -> None:
    """Darboux omega, alpha and the transport theorem (math.md section 4), masked."""
    regular = substitute_benign(mothership, ~frame_valid)
    frame = frenet_state(regular[1], regular[2], regular[3], scale=scaled)
    rotation = darboux_rotation(frame, *regular[1:5], scale=scaled)
    kinematics = transport_kinematics(regular[:3], frame.frame_q, mav_relative[:3], rotation)
    usable = frame_valid & mav_relative_finite
    _put(out.omega_gs, rotation.omega_gs, frame_valid)
    _put(out.omega_frenet, rotation.omega_frenet, frame_valid)
    _put(out.alpha_gs, rotation.alpha_gs, frame_valid)
    _put(out.relative_position_gs, kinematics.relative_position_gs, usable)
    _put(out.position_gs, kinematics.position_gs, usable)
    _put(out.velocity_gs, kinematics.velocity_gs, usable)
    _put(out.acceleration_gs, kinematics.acceleration_gs, usable)


def direct(
    mothership: FloatArray,
    mav_relative: FloatArray,
    frame_valid: BoolArray,
    mav_relative_finite: BoolArray,
    scaled: bool,
    out: DirectArrays,
) -> None:
    """Jets of the frame and of r = R + Q rbar (math.md section 5), masked."""
    regular = substitute_benign(mothership, ~frame_valid)
    jets = frame_jet(regular, order=2, scale=scaled)
    kinematics = direct_kinematics(regular, mav_relative[:3], jets)
    q_jet = jets.derivatives_q()
    usable = frame_valid & mav_relative_finite
    _put(out.position_gs, kinematics.position_gs, usable)
    _put(out.velocity_gs, kinematics.velocity_gs, usable)
    _put(out.acceleration_gs, kinematics.acceleration_gs, usable)
    _put(out.frame_q, q_jet[0], frame_valid)
    _put(out.frame_q_rate, q_jet[1], frame_valid)


def euler(
    frame_q: FloatArray, frame_q_rate: FloatArray, frame_valid: BoolArray, out: EulerArrays
) -> None:
    """3-1-3 angles and rates of G = Q^T, the body rates and Q omega_F (math.md section 6)."""
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):  # Q = 0 where masked
        angles = euler_angles_313(np.swapaxes(frame_q, -1, -2), np.swapaxes(frame_q_rate, -1, -2))
        omega_frenet = body_rates_313(angles)
        regular = frame_valid & (angles.sin_theta > thresholds.EULER_SINE_TOL)
        _put(out.phi, angles.phi, regular)
        _put(out.theta, angles.theta, frame_valid)
        _put(out.psi, angles.psi, regular)
        _put(out.phi_rate, angles.phi_rate, regular)
        _put(out.theta_rate, angles.theta_rate, regular)
        _put(out.psi_rate, angles.psi_rate, regular)
        _put(out.angular_velocity_frenet, omega_frenet, regular)
        _put(out.angular_velocity_gs, frenet_to_gs(frame_q, omega_frenet), regular)
    out.regular[:] = regular


def motion(
    velocity: FloatArray,
    acceleration: FloatArray,
    valid: BoolArray,
    dt: FloatArray,
    out: MotionArrays,
) -> None:
    """Speed, a_T and a_N of (v, a) and where the speed is nonzero: :func:`core.pipeline.motion`."""
    from unsteady_frames.core.pipeline import motion as pipeline_motion

    found = pipeline_motion(velocity, acceleration, valid, dt)
    _put(out.speed, found.speed, valid)
    _put(out.tangential_acceleration, found.tangential_acceleration, found.moving)
    _put(out.normal_acceleration, found.normal_acceleration, found.moving)
    out.moving[:] = found.moving
