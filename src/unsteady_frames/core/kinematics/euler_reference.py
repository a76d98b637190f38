"""3-1-3 (z-x-z) Euler angles of the frame and the angular velocity from their rates: reference.

Math.md section 6: ``G = R3(psi) R1(theta) R3(phi)`` with G = Q^T mapping GS
components to Frenet components, so

    sin(theta) = hypot(G31, G32),  theta = atan2(sin(theta), G33)   in [0, pi]
    phi = atan2(G31, -G32),  psi = atan2(G13, G23)                  in (-pi, pi]

Every angle comes from atan2 (never atan of a quotient).  The rates follow
from the exact derivative G' by differentiating those atan2 expressions;
the body (Frenet) angular velocity is then the classic 3-1-3 kinematic
relation.  Everything is singular where sin(theta) = 0 (B parallel to k).
:mod:`.euler_kernel` is the compiled twin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.kinematics.arrays import EulerArrays, put, put_fields
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

_SQUARE_SAFE = 1e-150
"""Below this sin(theta) is treated as 0: its square would underflow."""


@dataclass(frozen=True)
class EulerAngles313:
    """3-1-3 angles of G and their rates, each shape (N,), rad and rad/time.

    ``sin_theta`` is hypot(G31, G32) >= 0; angles and rates are only
    meaningful where it is positive (the caller masks the rest).
    """

    phi: FloatArray
    theta: FloatArray
    psi: FloatArray
    sin_theta: FloatArray
    phi_rate: FloatArray
    theta_rate: FloatArray
    psi_rate: FloatArray


def _atan2_rate(y: FloatArray, x: FloatArray, y_rate: FloatArray, x_rate: FloatArray) -> FloatArray:
    """d/dt atan2(y, x) = (x y' - y x') / (x^2 + y^2)."""
    return (x * y_rate - y * x_rate) / (x**2 + y**2)


def euler_angles_313(rotation_g: FloatArray, rotation_g_rate: FloatArray) -> EulerAngles313:
    """Angles and rates of ``G = R3(psi) R1(theta) R3(phi)``.

    Parameters
    ----------
    rotation_g : ndarray, shape (N, 3, 3)
        G, rows T, N, B (GS components).
    rotation_g_rate : ndarray, shape (N, 3, 3)
        G', the exact time derivative of G.

    Notes
    -----
    Where sin(theta) is 0 (below 1e-150) the phi and psi rates divide by a denominator of 1
    instead (finite garbage that the caller masks).
    """
    g, dg = rotation_g, rotation_g_rate
    g31, g32, g33 = g[:, 2, 0], g[:, 2, 1], g[:, 2, 2]
    g13, g23 = g[:, 0, 2], g[:, 1, 2]
    sin_theta = np.hypot(g31, g32)
    regular = sin_theta > _SQUARE_SAFE  # (the caller masks far above this)
    safe_sin = np.where(regular, sin_theta, 1.0)

    sin_theta_rate = (g31 * dg[:, 2, 0] + g32 * dg[:, 2, 1]) / safe_sin
    theta_rate = _atan2_rate(sin_theta, g33, sin_theta_rate, dg[:, 2, 2])
    phi_rate = (-g32 * dg[:, 2, 0] + g31 * dg[:, 2, 1]) / safe_sin**2
    psi_denominator = np.where(regular & (np.hypot(g13, g23) > _SQUARE_SAFE), g13**2 + g23**2, 1.0)
    psi_rate = (g23 * dg[:, 0, 2] - g13 * dg[:, 1, 2]) / psi_denominator
    return EulerAngles313(
        phi=np.arctan2(g31, -g32),
        theta=np.arctan2(sin_theta, g33),
        psi=np.arctan2(g13, g23),
        sin_theta=sin_theta,
        phi_rate=phi_rate,
        theta_rate=theta_rate,
        psi_rate=psi_rate,
    )


def body_rates_313(angles: EulerAngles313) -> FloatArray:
    """Frenet-component angular velocity from the 3-1-3 rates, shape (N, 3).

    omega_F = (phi' sin(theta) sin(psi) + theta' cos(psi),
               phi' sin(theta) cos(psi) - theta' sin(psi),
               phi' cos(theta) + psi')
    """
    sin_psi, cos_psi = np.sin(angles.psi), np.cos(angles.psi)
    phi_rate_sin = angles.phi_rate * angles.sin_theta
    return np.stack(
        [
            phi_rate_sin * sin_psi + angles.theta_rate * cos_psi,
            phi_rate_sin * cos_psi - angles.theta_rate * sin_psi,
            angles.phi_rate * np.cos(angles.theta) + angles.psi_rate,
        ],
        axis=-1,
    )


def euler_step(
    frame_q: FloatArray, frame_q_rate: FloatArray, frame_valid: BoolArray, out: EulerArrays
) -> None:
    """Write the 3-1-3 angles and rates of G = Q^T, the body rates and Q omega_F into ``out``.

    ``frame_q``, ``frame_q_rate`` (N, 3, 3): Q = [T N B] and Q' (0 where not
    ``frame_valid``); regular where sin(theta) > ``EULER_SINE_TOL`` (math.md section 6).
    """
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):  # Q = 0 where masked
        angles = euler_angles_313(np.swapaxes(frame_q, -1, -2), np.swapaxes(frame_q_rate, -1, -2))
        omega_frenet = body_rates_313(angles)
        regular = frame_valid & (angles.sin_theta > thresholds.EULER_SINE_TOL)
        put_fields(out, angles, regular, "phi", "psi", "phi_rate", "theta_rate", "psi_rate")
        put(out.theta, angles.theta, frame_valid)
        put(out.angular_velocity_frenet, omega_frenet, regular)
        put(out.angular_velocity_gs, vec.columns_times(frame_q, omega_frenet), regular)
    out.regular[:] = regular
