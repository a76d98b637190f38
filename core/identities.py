"""Identities between the returned fields (math.md section 11).

Each check reads the series exactly as the result returns them (masked
arrays of :mod:`core.result`, at the samples ``every``) and compares them with each other or with
jets that neither approach returns, so that a single wrong returned number
(one field off by 1e-6, a sign, a transpose) cannot pass:

- ``frenet_serret``: T' = s kappa N, N' = -s kappa T + s tau B, B' = -s tau N,
  with the returned s, kappa, tau, T, N, B and the primes from jets of the
  frame (exact derivatives of the normalised X' and X' x X'').
- ``speed``: the returned speed against |returned velocity|, every body.
- ``acceleration_components``: hypot(a_T, a_N) against |returned
  acceleration| (a_T^2 + a_N^2 = |a|^2 without squaring), every body.
- ``relative_position``: returned rho against G^T rbar from the returned
  G and rbar.
- ``euler_rotation``: R3(psi) R1(theta) R3(phi) from the returned angles
  against the returned G.
- ``euler_body_rates``: the 3-1-3 kinematic relation on the returned angles
  and rates, and the returned body rates, against the returned
  angular_velocity_frenet.
"""

from __future__ import annotations

import numpy as np

from core import vec
from core.consistency import ComparisonAccumulator
from core.result import CurveKinematics, FrameMotion, MavKinematics, MotionKinematics
from core.trajectory import FloatArray

BODIES = ("mothership", "mav_relative", "mav_transport", "mav_direct")
"""The bodies of the speed and acceleration-components identities."""


ALL = slice(None)


def _data(x: np.ma.MaskedArray, every: slice) -> FloatArray:
    """Return the samples ``every`` of a returned series, as plain floats (a view)."""
    return np.ma.getdata(x)[every]


def _defined(x: np.ma.MaskedArray, every: slice) -> np.ndarray:
    """Mark the samples ``every`` (axis 0) where no component of ``x`` is masked."""
    mask = np.ma.getmask(x)
    if mask is np.ma.nomask:
        return np.ones(np.ma.getdata(x)[every].shape[0], dtype=bool)
    rows = np.asarray(mask)[every]
    return np.asarray(~rows.reshape(rows.shape[0], -1).any(axis=1))


def frenet_serret(
    time: FloatArray, curve: CurveKinematics, frame_rate: FloatArray, every: slice = ALL
) -> ComparisonAccumulator:
    """T', N', B' of the frame's jets against the Frenet-Serret right-hand sides (N, 9).

    ``frame_rate`` is Q' = [T' N' B'] from the jets (shape (N, 3, 3)) at the
    samples ``every`` of the curve's series (``time`` too).
    """
    derivatives = frame_rate
    s, kappa, tau = (
        _data(curve.speed, every),
        _data(curve.curvature, every),
        _data(curve.torsion, every),
    )
    tangent, normal, binormal = (
        _data(curve.tangent, every),
        _data(curve.normal, every),
        _data(curve.binormal, every),
    )
    s_kappa, s_tau = (s * kappa)[:, None], (s * tau)[:, None]
    right = np.concatenate(
        [s_kappa * normal, -s_kappa * tangent + s_tau * binormal, -s_tau * normal], axis=1
    )
    left = np.concatenate(
        [derivatives[:, :, 0], derivatives[:, :, 1], derivatives[:, :, 2]], axis=1
    )
    valid = (
        _defined(curve.torsion, every)
        & _defined(curve.normal, every)
        & _defined(curve.speed, every)
    )
    accumulator = ComparisonAccumulator()
    accumulator.add(time, right, left, valid)
    return accumulator


def _speed(
    time: FloatArray, speed: np.ma.MaskedArray, velocity: np.ma.MaskedArray, every: slice
) -> ComparisonAccumulator:
    accumulator = ComparisonAccumulator()
    valid = _defined(speed, every) & _defined(velocity, every)
    accumulator.add(time, _data(speed, every), vec.norm(_data(velocity, every)), valid)
    return accumulator


def _components(
    time: FloatArray,
    tangential: np.ma.MaskedArray,
    normal: np.ma.MaskedArray,
    acceleration: np.ma.MaskedArray,
    every: slice,
) -> ComparisonAccumulator:
    accumulator = ComparisonAccumulator()
    valid = _defined(tangential, every) & _defined(normal, every) & _defined(acceleration, every)
    accumulator.add(
        time,
        np.hypot(_data(tangential, every), _data(normal, every)),
        vec.norm(_data(acceleration, every)),
        valid,
    )
    return accumulator


def intrinsic(
    time: FloatArray,
    mothership: CurveKinematics,
    mav_relative: CurveKinematics,
    mav: MavKinematics,
    every: slice = ALL,
) -> tuple[dict[str, ComparisonAccumulator], dict[str, ComparisonAccumulator]]:
    """(speed, acceleration_components) identities for every body, keyed by :data:`BODIES`."""
    motions: dict[
        str, tuple[MotionKinematics | CurveKinematics, np.ma.MaskedArray, np.ma.MaskedArray]
    ]
    motions = {
        "mothership": (mothership, mothership.velocity, mothership.acceleration),
        "mav_relative": (mav_relative, mav_relative.velocity, mav_relative.acceleration),
        "mav_transport": (
            mav.intrinsic_transport,
            mav.velocity_transport_gs,
            mav.acceleration_transport_gs,
        ),
        "mav_direct": (mav.intrinsic_direct, mav.velocity_direct_gs, mav.acceleration_direct_gs),
    }
    speed = {}
    components = {}
    for body, (kinematics, velocity, acceleration) in motions.items():
        speed[body] = _speed(time, kinematics.speed, velocity, every)
        components[body] = _components(
            time,
            kinematics.tangential_acceleration,
            kinematics.normal_acceleration,
            acceleration,
            every,
        )
    return speed, components


def relative_position(
    time: FloatArray,
    mav: MavKinematics,
    mav_relative: CurveKinematics,
    frame: FrameMotion,
    every: slice = ALL,
) -> ComparisonAccumulator:
    """Compare the returned rho against G^T rbar (returned G and rbar)."""
    g = _data(frame.rotation_g, every)
    rbar = _data(mav_relative.position, every)
    rho = g[:, 0, :] * rbar[:, 0:1] + g[:, 1, :] * rbar[:, 1:2] + g[:, 2, :] * rbar[:, 2:3]
    valid = (
        _defined(mav.relative_position_gs, every)
        & _defined(frame.rotation_g, every)
        & _defined(mav_relative.position, every)
    )
    accumulator = ComparisonAccumulator()
    accumulator.add(time, _data(mav.relative_position_gs, every), rho, valid)
    return accumulator


def rotation_313(phi: FloatArray, theta: FloatArray, psi: FloatArray) -> FloatArray:
    """G = R3(psi) R1(theta) R3(phi), shape (N, 3, 3), written out entry by entry."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    g = np.empty((*phi.shape, 3, 3))
    g[:, 0, 0] = cp * cf - sp * ct * sf
    g[:, 0, 1] = cp * sf + sp * ct * cf
    g[:, 0, 2] = sp * st
    g[:, 1, 0] = -sp * cf - cp * ct * sf
    g[:, 1, 1] = -sp * sf + cp * ct * cf
    g[:, 1, 2] = cp * st
    g[:, 2, 0] = st * sf
    g[:, 2, 1] = -st * cf
    g[:, 2, 2] = ct
    return g


def euler_rotation(
    time: FloatArray, frame: FrameMotion, every: slice = ALL
) -> ComparisonAccumulator:
    """G from the returned angles against the returned G, where the angles are regular."""
    phi, theta, psi = (
        _data(frame.euler_phi, every),
        _data(frame.euler_theta, every),
        _data(frame.euler_psi, every),
    )
    valid = (
        _defined(frame.euler_phi, every)
        & _defined(frame.euler_psi, every)
        & _defined(frame.rotation_g, every)
    )
    accumulator = ComparisonAccumulator()
    accumulator.add(time, rotation_313(phi, theta, psi), _data(frame.rotation_g, every), valid)
    return accumulator


def euler_body_rates(
    time: FloatArray, frame: FrameMotion, every: slice = ALL
) -> ComparisonAccumulator:
    """Body rates from the returned angles and rates, and the returned ones, against omega_F."""
    phi_rate, theta_rate, psi_rate = (
        _data(frame.euler_phi_rate, every),
        _data(frame.euler_theta_rate, every),
        _data(frame.euler_psi_rate, every),
    )
    theta, psi = _data(frame.euler_theta, every), _data(frame.euler_psi, every)
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(psi), np.cos(psi)
    body = np.stack(
        [
            phi_rate * st * sp + theta_rate * cp,
            phi_rate * st * cp - theta_rate * sp,
            phi_rate * ct + psi_rate,
        ],
        axis=-1,
    )
    omega_frenet = _data(frame.angular_velocity_frenet, every)
    value = np.concatenate([body, _data(frame.angular_velocity_euler_frenet, every)], axis=1)
    reference = np.concatenate([omega_frenet, omega_frenet], axis=1)
    valid = (
        _defined(frame.euler_phi_rate, every)
        & _defined(frame.angular_velocity_euler_frenet, every)
        & _defined(frame.angular_velocity_frenet, every)
    )
    accumulator = ComparisonAccumulator()
    accumulator.add(time, value, reference, valid)
    return accumulator
