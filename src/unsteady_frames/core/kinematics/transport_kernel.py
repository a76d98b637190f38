"""Kernel: the rotating-frame approach (math.md section 4), one loop over the samples.

Per sample: the mothership's Frenet state (:func:`core.kinematics.frenet_kernel.frenet_at`),
the Darboux omega and alpha in closed form (as
:func:`unsteady_frames.core.kinematics.transport_reference.darboux_rotation`)
and the transport theorem on rho = Q rbar (as
:func:`core.kinematics.transport_reference.transport_kinematics`), in the same order of operations.
Nothing here is shared with :mod:`unsteady_frames.core.kinematics.direct_kernel`.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.kernels import vec3
from unsteady_frames.core.kernels._jit import jit
from unsteady_frames.core.kinematics.frenet_kernel import FrenetSample, frenet_at
from unsteady_frames.core.trajectory import FloatArray


@jit
def _rotation_sample(
    f: FrenetSample, d: FloatArray, i: int, scaled: bool
) -> tuple[float, float, float, float, float, float, float, float]:
    """Omega and alpha (GS components) of sample ``i``, then s tau and s kappa.

    ``f`` is the Frenet state of the sample
    (:func:`unsteady_frames.core.kinematics.frenet_kernel.frenet_sample`),
    ``d`` the derivatives R to R'''' (shape (5, N, 3)).  Returns 8 floats:
    omega_gs (3), alpha_gs (3), s tau, s kappa.
    """
    m1, m2 = f[0], f[1]
    ux, uy, uz = f[2], f[3], f[4]
    chx, chy, chz, ch_norm = f[7], f[8], f[9], f[10]
    tx, ty, tz = f[11], f[12], f[13]
    bx, by, bz = f[17], f[18], f[19]
    s, s_rate, a_n, tau = f[20], f[21], f[22], f[24]
    zx, zy, zz = d[3, i, 0], d[3, i, 1], d[3, i, 2]
    yx, yy, yz = d[4, i, 0], d[4, i, 1], d[4, i, 2]
    m3 = 1.0
    m4 = 1.0
    if scaled:  # unscaled, the divisions by 1 would be exact: skipped
        m3 = vec3.scale_of(zx, zy, zz)
        m4 = vec3.scale_of(yx, yy, yz)
        zx, zy, zz = zx / m3, zy / m3, zz / m3
        yx, yy, yz = yx / m4, yy / m4, yz / m4
    u_norm = s / m1
    czx, czy, czz = vec3.cross(ux, uy, uz, zx, zy, zz)
    c_dot_c_rate = vec3.dot(chx, chy, chz, czx, czy, czz)  # (c . c') / (m1^2 m2 m3)

    s_kappa = a_n / s
    s_tau = s * tau
    # (s kappa)' = (c . c') / (|c| s^2) - 2 |c| s' / s^3
    s_kappa_rate = (m3 / m1) * c_dot_c_rate / (ch_norm * (u_norm * u_norm)) - (
        2.0 * s_kappa * s_rate / s
    )
    # tau' with tau = (c . X''') / |c|^2, so that no |c|^4 is formed
    # 0 where X''' = 0 even when (m3 / m2) / m2 overflows (a tiny R''): never inf * 0
    cz_z = vec3.dot(czx, czy, czz, zx, zy, zz)
    first = (m3 / m1) * (m3 / m2) / m2 * cz_z if cz_z != 0.0 else cz_z
    tau_rate = (
        first
        + (m4 / m1) / m2 * vec3.dot(chx, chy, chz, yx, yy, yz)
        - 2.0 * tau * (m3 / m2) * c_dot_c_rate
    ) / (ch_norm * ch_norm)
    s_tau_rate = s_rate * tau + s * tau_rate
    return (
        s_tau * tx + s_kappa * bx,
        s_tau * ty + s_kappa * by,
        s_tau * tz + s_kappa * bz,
        s_tau_rate * tx + s_kappa_rate * bx,
        s_tau_rate * ty + s_kappa_rate * by,
        s_tau_rate * tz + s_kappa_rate * bz,
        s_tau,
        s_kappa,
    )


@jit
def transport_kernel(
    mothership: FloatArray,
    mav_relative: FloatArray,
    frame_valid: np.ndarray,
    mav_relative_finite: np.ndarray,
    scaled: bool,
    omega_gs: FloatArray,
    omega_frenet: FloatArray,
    alpha_gs: FloatArray,
    relative_position_gs: FloatArray,
    position_gs: FloatArray,
    velocity_gs: FloatArray,
    acceleration_gs: FloatArray,
) -> bool:
    """Omega, alpha and the MAV's r, v, a from the transport theorem, into the given arrays.

    Parameters
    ----------
    mothership, mav_relative, frame_valid, mav_relative_finite, scaled : PathInputs fields
        As :class:`~unsteady_frames.core.kinematics.arrays.PathInputs` (``frame_valid``
        is ``curved`` of the mothership's curve kernel, ``scaled`` its
        :func:`~unsteady_frames.core.kinematics.frenet_kernel.needs_scaling` of R' .. R'''').
    omega_gs, alpha_gs : ndarray, shape (N, 3)
        Out: Darboux omega and alpha (GS components) where ``frame_valid``.
    omega_frenet : ndarray, shape (N, 3)
        Out: (s tau, 0, s kappa) where ``frame_valid``.
    relative_position_gs, position_gs, velocity_gs, acceleration_gs : ndarray, shape (N, 3)
        Out: rho = Q rbar, r = R + rho, v, a where ``frame_valid & mav_relative_finite``.
    """
    ok = True
    for i in range(mothership.shape[1]):
        for j in range(3):
            omega_gs[i, j] = 0.0
            omega_frenet[i, j] = 0.0
            alpha_gs[i, j] = 0.0
            relative_position_gs[i, j] = 0.0
            position_gs[i, j] = 0.0
            velocity_gs[i, j] = 0.0
            acceleration_gs[i, j] = 0.0
        if not frame_valid[i]:
            continue
        f = frenet_at(mothership, i, scaled)
        ox, oy, oz, ax, ay, az, s_tau, s_kappa = _rotation_sample(f, mothership, i, scaled)
        ok &= vec3.finite(ox, oy, oz) & vec3.finite(ax, ay, az) & vec3.finite(s_tau, s_kappa, 0.0)
        omega_gs[i, 0], omega_gs[i, 1], omega_gs[i, 2] = ox, oy, oz
        alpha_gs[i, 0], alpha_gs[i, 1], alpha_gs[i, 2] = ax, ay, az
        omega_frenet[i, 0] = s_tau
        omega_frenet[i, 2] = s_kappa
        if not mav_relative_finite[i]:
            continue
        tx, ty, tz = f[11], f[12], f[13]
        nx, ny, nz = f[14], f[15], f[16]
        bx, by, bz = f[17], f[18], f[19]
        # Q x = T x_T + N x_N + B x_B for rbar, rbar' and rbar''.
        q0 = mav_relative[0, i]
        q1 = mav_relative[1, i]
        q2 = mav_relative[2, i]
        rho_x = tx * q0[0] + nx * q0[1] + bx * q0[2]
        rho_y = ty * q0[0] + ny * q0[1] + by * q0[2]
        rho_z = tz * q0[0] + nz * q0[1] + bz * q0[2]
        rv_x = tx * q1[0] + nx * q1[1] + bx * q1[2]
        rv_y = ty * q1[0] + ny * q1[1] + by * q1[2]
        rv_z = tz * q1[0] + nz * q1[1] + bz * q1[2]
        ra_x = tx * q2[0] + nx * q2[1] + bx * q2[2]
        ra_y = ty * q2[0] + ny * q2[1] + by * q2[2]
        ra_z = tz * q2[0] + nz * q2[1] + bz * q2[2]
        w_rho = vec3.cross(ox, oy, oz, rho_x, rho_y, rho_z)
        a_rho = vec3.cross(ax, ay, az, rho_x, rho_y, rho_z)
        w_rv = vec3.cross(ox, oy, oz, rv_x, rv_y, rv_z)
        w_w_rho = vec3.cross(ox, oy, oz, w_rho[0], w_rho[1], w_rho[2])
        rho = (rho_x, rho_y, rho_z)
        rv = (rv_x, rv_y, rv_z)
        ra = (ra_x, ra_y, ra_z)
        for j in range(3):
            relative_position_gs[i, j] = rho[j]
            position_gs[i, j] = mothership[0, i, j] + rho[j]
            velocity_gs[i, j] = mothership[1, i, j] + rv[j] + w_rho[j]
            acceleration_gs[i, j] = (
                mothership[2, i, j] + ra[j] + a_rho[j] + 2.0 * w_rv[j] + w_w_rho[j]
            )
        ok &= vec3.finite(position_gs[i, 0], position_gs[i, 1], position_gs[i, 2])
        ok &= vec3.finite(velocity_gs[i, 0], velocity_gs[i, 1], velocity_gs[i, 2])
        ok &= vec3.finite(acceleration_gs[i, 0], acceleration_gs[i, 1], acceleration_gs[i, 2])
        ok &= vec3.finite(rho_x, rho_y, rho_z)
    return ok
