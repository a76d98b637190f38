"""Kernel: 3-1-3 Euler angles of the frame, their rates and the body rates (math.md section 6).

The per-sample twin of :func:`unsteady_frames.core.kinematics.euler_reference.euler_angles_313` and
:func:`core.kinematics.euler_reference.body_rates_313` on G = Q^T and G' = Q'^T, then
omega = Q omega_F.  The singularity threshold
:data:`unsteady_frames.core.thresholds.EULER_SINE_TOL` comes in as an argument.

The angles themselves are left to :func:`angles` (numpy's ``arctan2``, as the
reference): the kernel writes sin(theta) where theta goes.  The math
library's atan2 costs about 27 ns a call here, numpy's vectorised one 2.5 ns,
and the kernel needs no angle, only the elements of G.
"""

from __future__ import annotations

import math

import numpy as np

from unsteady_frames.core.kernels import vec3
from unsteady_frames.core.kernels._jit import jit
from unsteady_frames.core.trajectory import FloatArray

_SQUARE_SAFE = 1e-150
"""Below this sin(theta) is treated as 0 (as in :mod:`core.kinematics.euler_reference`)."""


@jit
def euler_kernel(
    frame_q: FloatArray,
    frame_q_rate: FloatArray,
    frame_valid: np.ndarray,
    euler_sine_tol: float,
    phi: FloatArray,
    theta: FloatArray,
    psi: FloatArray,
    phi_rate: FloatArray,
    theta_rate: FloatArray,
    psi_rate: FloatArray,
    angular_velocity_frenet: FloatArray,
    angular_velocity_gs: FloatArray,
    regular: np.ndarray,
) -> bool:
    """Angles, rates and the Euler-rate angular velocity, into the given arrays.

    Parameters
    ----------
    frame_q, frame_q_rate : ndarray, shape (N, 3, 3)
        Q = [T N B] (columns) and its exact derivative Q'.
    frame_valid : ndarray of bool, shape (N,)
        Where the frame is defined.
    euler_sine_tol : float
        :data:`unsteady_frames.core.thresholds.EULER_SINE_TOL`.
    phi, theta, psi : ndarray, shape (N,)
        Out: 0, sin(theta) where ``frame_valid`` (else 0), 0: :func:`angles` makes them
        the angles.
    phi_rate, theta_rate, psi_rate : ndarray, shape (N,)
        Out: their rates, rad/time, where ``regular``.
    angular_velocity_frenet, angular_velocity_gs : ndarray, shape (N, 3)
        Out: omega_F from the rates (Frenet components) and Q omega_F (GS), where ``regular``.
    regular : ndarray of bool, shape (N,)
        Out: ``frame_valid`` and sin(theta) > ``euler_sine_tol``.
    """
    ok = True
    for n in range(frame_q.shape[0]):
        q = frame_q[n]
        dq = frame_q_rate[n]
        # G = Q^T: G31 = Q13, G32 = Q23, G33 = Q33, G13 = Q31, G23 = Q32.
        g31, g32, g33, g13, g23 = q[0, 2], q[1, 2], q[2, 2], q[2, 0], q[2, 1]
        dg31, dg32, dg33, dg13, dg23 = dq[0, 2], dq[1, 2], dq[2, 2], dq[2, 0], dq[2, 1]
        sin_theta = math.sqrt(g31 * g31 + g32 * g32)  # |G31|, |G32| <= 1: no overflow
        nonzero = sin_theta > _SQUARE_SAFE
        safe_sin = sin_theta if nonzero else 1.0
        sin_theta_rate = (g31 * dg31 + g32 * dg32) / safe_sin
        is_regular = frame_valid[n] and sin_theta > euler_sine_tol

        regular[n] = is_regular
        theta[n] = sin_theta if frame_valid[n] else 0.0
        ok &= vec3.finite(theta[n], 0.0, 0.0)
        phi[n] = psi[n] = 0.0
        if not is_regular:
            phi[n] = psi[n] = phi_rate[n] = theta_rate[n] = psi_rate[n] = 0.0
            for c in range(3):
                angular_velocity_frenet[n, c] = 0.0
                angular_velocity_gs[n, c] = 0.0
            continue
        theta_dot = (g33 * sin_theta_rate - sin_theta * dg33) / (g33 * g33 + sin_theta * sin_theta)
        phi_dot = (-g32 * dg31 + g31 * dg32) / (safe_sin * safe_sin)
        squares = g13 * g13 + g23 * g23
        psi_hypot = math.sqrt(squares)  # hypot(G13, G23) = sin(theta) >= EULER_SINE_TOL here
        psi_denominator = squares if psi_hypot > _SQUARE_SAFE else 1.0
        psi_dot = (g23 * dg13 - g13 * dg23) / psi_denominator
        phi_rate[n], theta_rate[n], psi_rate[n] = phi_dot, theta_dot, psi_dot
        # sin(psi), cos(psi), cos(theta) from the elements (psi = atan2(G13, G23), theta =
        # atan2(sin(theta), G33)): equal to the reference's sin and cos to rounding, without
        # three calls of the math library.
        safe_psi_hypot = psi_hypot if psi_hypot > 0.0 else 1.0
        sin_psi = g13 / safe_psi_hypot
        cos_psi = g23 / safe_psi_hypot if psi_hypot > 0.0 else 1.0
        cos_theta = g33 / math.sqrt(sin_theta * sin_theta + g33 * g33)
        phi_rate_sin = phi_dot * sin_theta
        w0 = phi_rate_sin * sin_psi + theta_dot * cos_psi
        w1 = phi_rate_sin * cos_psi - theta_dot * sin_psi
        w2 = phi_dot * cos_theta + psi_dot
        angular_velocity_frenet[n, 0] = w0
        angular_velocity_frenet[n, 1] = w1
        angular_velocity_frenet[n, 2] = w2
        for c in range(3):
            angular_velocity_gs[n, c] = q[c, 0] * w0 + q[c, 1] * w1 + q[c, 2] * w2
        ok &= vec3.finite(phi_dot, theta_dot, psi_dot)
        ok &= vec3.finite(w0, w1, w2)
        ok &= vec3.finite(
            angular_velocity_gs[n, 0], angular_velocity_gs[n, 1], angular_velocity_gs[n, 2]
        )
    return ok


def angles(
    frame_q: FloatArray, regular: np.ndarray, phi: FloatArray, theta: FloatArray, psi: FloatArray
) -> None:
    """Turn :func:`euler_kernel`'s output into the 3-1-3 angles, rad, in place.

    theta = atan2(sin(theta), G33) in [0, pi] where the frame is defined (``theta``
    holds sin(theta) on entry; atan2(0, 0) = 0 elsewhere, where Q is 0);
    phi = atan2(G31, -G32) and psi = atan2(G13, G23) where ``regular``, else 0.
    ``frame_q`` is Q (N, 3, 3), so G31 = Q13, G32 = Q23, G33 = Q33, G13 = Q31, G23 = Q32.
    """
    np.arctan2(theta, frame_q[:, 2, 2], out=theta)
    singular = ~regular
    minus_g32 = np.negative(frame_q[:, 1, 2])
    np.arctan2(frame_q[:, 0, 2], minus_g32, out=phi)
    np.copyto(phi, 0.0, where=singular)
    np.arctan2(frame_q[:, 2, 0], frame_q[:, 2, 1], out=psi)
    np.copyto(psi, 0.0, where=singular)
