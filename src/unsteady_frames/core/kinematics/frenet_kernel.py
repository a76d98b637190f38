"""Kernel: Frenet frame, intrinsic kinematics and degeneracy masks of one curve.

The per-sample twin of :mod:`.frenet_reference` (:func:`~.frenet_reference.frenet_state`
then :func:`~.frenet_reference.classify`), in the same order of operations.  The
thresholds of :mod:`unsteady_frames.core.thresholds` and the safe range of
:mod:`unsteady_frames.core.vec` come in as arguments on every call
(:func:`unsteady_frames.core.kinematics.steps.frenet_limits`): numba would freeze
module constants into its cached code, whose cache checks only this file.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.kernels import vec3
from unsteady_frames.core.kernels._jit import jit
from unsteady_frames.core.trajectory import FloatArray

FrenetSample = tuple[float, ...]
"""The 25 floats of :func:`frenet_sample` (see there)."""
FrenetLimits = tuple[float, float, float, float]
"""SPEED_RTOL, SINE_TOL, ACCELERATION_RTOL, TINY_SPEED of :mod:`core.thresholds`."""


@jit
def needs_scaling(d: FloatArray, first: int, last: int, safe: tuple[float, float]) -> bool:
    """Whether some nonzero |X^(k)|, k in first .. last, leaves the range ``safe``.

    The negation of :func:`unsteady_frames.core.vec.in_safe_range` over the norms of
    ``d[first]`` to ``d[last]`` (``d`` of shape (K + 1, N, 3)): the chunk-wide
    decision to unit-scale before squaring (math.md section 7).  ``safe`` is
    (``vec.SAFE_MIN``, ``vec.SAFE_MAX``).
    """
    safe_min, safe_max = safe
    # A largest |component| m in here has a norm (in [m, sqrt(3) m]) clear of both limits.
    clear_min, clear_max = safe_min * 1.0001, safe_max / 1.7321
    for k in range(first, last + 1):
        for i in range(d.shape[1]):
            x, y, z = d[k, i, 0], d[k, i, 1], d[k, i, 2]
            m = vec3.max_abs(x, y, z)  # |X^(k)| lies in [m, sqrt(3) m]: a root only near a limit
            if clear_min <= m and m <= clear_max:
                continue
            n = vec3.norm(x, y, z)
            if n > safe_max or (n > 0.0 and n < safe_min):
                return True
    return False


@jit
def frenet_sample(
    d1x: float,
    d1y: float,
    d1z: float,
    d2x: float,
    d2y: float,
    d2z: float,
    d3x: float,
    d3y: float,
    d3z: float,
    scaled: bool,
) -> FrenetSample:
    """Frenet state of one sample from X', X'', X''' (as :func:`.frenet_reference.frenet_state`).

    Returns
    -------
    tuple of 25 floats
        m1, m2 (the unit scales, 1.0 when unscaled); u (X' / m1, 3);
        |u|, |w| (w = X'' / m2); c = u x w (3), |c|; T, N, B (3 each);
        speed, a_T, a_N, kappa, tau.
    """
    if scaled:
        m1 = vec3.scale_of(d1x, d1y, d1z)
        m2 = vec3.scale_of(d2x, d2y, d2z)
        ux, uy, uz = d1x / m1, d1y / m1, d1z / m1
        wx, wy, wz = d2x / m2, d2y / m2, d2z / m2
    else:
        m1 = 1.0
        m2 = 1.0
        ux, uy, uz = d1x, d1y, d1z
        wx, wy, wz = d2x, d2y, d2z
    u_norm = vec3.norm(ux, uy, uz)
    w_norm = vec3.norm(wx, wy, wz)
    cx, cy, cz = vec3.cross(ux, uy, uz, wx, wy, wz)
    c_norm = vec3.norm(cx, cy, cz)
    safe_u = u_norm if u_norm > 0.0 else 1.0
    safe_c = c_norm if c_norm > 0.0 else 1.0
    tx, ty, tz = ux / safe_u, uy / safe_u, uz / safe_u
    bx, by, bz = cx / safe_c, cy / safe_c, cz / safe_c
    nx, ny, nz = vec3.cross(bx, by, bz, tx, ty, tz)
    # 0 where c = 0 (an inflection) even when (m2 / m1) / m1 overflows: never inf * 0
    cube = safe_u * safe_u * safe_u  # not math.pow: a call of the math library per sample
    curvature = (m2 / m1) / m1 * (c_norm / cube) if c_norm > 0.0 else 0.0
    torsion = vec3.dot(cx, cy, cz, d3x, d3y, d3z) / m1 / m2 / (safe_c * safe_c)
    return (
        m1,
        m2,
        ux,
        uy,
        uz,
        u_norm,
        w_norm,
        cx,
        cy,
        cz,
        c_norm,
        tx,
        ty,
        tz,
        nx,
        ny,
        nz,
        bx,
        by,
        bz,
        m1 * u_norm,
        m2 * (vec3.dot(ux, uy, uz, wx, wy, wz) / safe_u),
        m2 * (c_norm / safe_u),
        curvature,
        torsion,
    )


@jit
def frenet_at(d: FloatArray, i: int, scaled: bool) -> FrenetSample:
    """:func:`frenet_sample` of sample ``i`` of the derivatives ``d`` (K + 1, N, 3)."""
    return frenet_sample(
        d[1, i, 0],
        d[1, i, 1],
        d[1, i, 2],
        d[2, i, 0],
        d[2, i, 1],
        d[2, i, 2],
        d[3, i, 0],
        d[3, i, 1],
        d[3, i, 2],
        scaled,
    )


@jit
def classify_sample(
    state: FrenetSample,
    d2_norm: float,
    d3_norm: float,
    dt: float,
    finite: bool,
    scaled: bool,
    limits: FrenetLimits,
) -> tuple[bool, bool]:
    """Classify one sample: (moving, curved), as :func:`.frenet_reference.classify`.

    ``d2_norm``, ``d3_norm`` are |X''| and |X'''| (unscaled); ``dt`` the local step.
    """
    speed_rtol, sine_tol, acceleration_rtol, tiny_speed = limits
    m1, m2 = state[0], state[1]
    u_norm, w_norm, c_norm = state[5], state[6], state[10]
    stopped = state[20] <= speed_rtol * (d2_norm * dt)
    if scaled and m1 < tiny_speed:
        stopped = True
    moving = finite and not stopped
    floor = acceleration_rtol * (d3_norm * dt) / m2
    collinear = c_norm <= sine_tol * u_norm * max(w_norm, floor)
    return moving, moving and not collinear


@jit
def curve_kernel(
    d: FloatArray,
    dt: FloatArray,
    finite: np.ndarray,
    scaled: bool,
    limits: FrenetLimits,
    speed: FloatArray,
    tangential_acceleration: FloatArray,
    normal_acceleration: FloatArray,
    curvature: FloatArray,
    torsion: FloatArray,
    tangent: FloatArray,
    normal: FloatArray,
    binormal: FloatArray,
    moving: np.ndarray,
    curved: np.ndarray,
) -> bool:
    """Intrinsic kinematics and masks of a curve, written into the given arrays.

    Parameters
    ----------
    d : ndarray, shape (K + 1, N, 3), K >= 3
        X, X', X'', X''' (, ...), finite (non-finite samples zeroed).
    dt : ndarray, shape (N,)
        Local time step (:func:`unsteady_frames.core.thresholds.local_step`).
    finite : ndarray of bool, shape (N,)
        Where the derivatives were finite.
    scaled : bool
        :func:`needs_scaling` of X' .. X^(K).
    limits : tuple of 4 floats
        The thresholds (:data:`FrenetLimits`).
    speed : ndarray, shape (N,)
        Out: |X'| where ``finite``.
    tangential_acceleration, normal_acceleration, curvature : ndarray, shape (N,)
        Out: a_T, a_N, kappa where ``moving``.
    torsion : ndarray, shape (N,)
        Out: tau where ``curved``.
    tangent : ndarray, shape (N, 3)
        Out: T where ``moving``.
    normal, binormal : ndarray, shape (N, 3)
        Out: N, B where ``curved``.
    moving, curved : ndarray of bool, shape (N,)
        Out: where T is defined, and where N and B are too.
    """
    ok = True
    for i in range(d.shape[1]):
        s = frenet_at(d, i, scaled)
        d2_norm = vec3.norm(d[2, i, 0], d[2, i, 1], d[2, i, 2])
        d3_norm = vec3.norm(d[3, i, 0], d[3, i, 1], d[3, i, 2])
        is_moving, is_curved = classify_sample(
            s, d2_norm, d3_norm, dt[i], finite[i], scaled, limits
        )

        moving[i] = is_moving
        curved[i] = is_curved
        speed[i] = s[20] if finite[i] else 0.0
        ok &= vec3.finite(speed[i], 0.0, 0.0)
        if is_moving:
            ok &= vec3.finite(s[21], s[22], s[23]) & vec3.finite(s[11], s[12], s[13])
            tangential_acceleration[i] = s[21]
            normal_acceleration[i] = s[22]
            curvature[i] = s[23]
            for j in range(3):
                tangent[i, j] = s[11 + j]
        else:
            tangential_acceleration[i] = 0.0
            normal_acceleration[i] = 0.0
            curvature[i] = 0.0
            for j in range(3):
                tangent[i, j] = 0.0
        if is_curved:
            ok &= vec3.finite(s[24], 0.0, 0.0) & vec3.finite(s[14], s[15], s[16])
            ok &= vec3.finite(s[17], s[18], s[19])
            torsion[i] = s[24]
            for j in range(3):
                normal[i, j] = s[14 + j]
                binormal[i, j] = s[17 + j]
        else:
            torsion[i] = 0.0
            for j in range(3):
                normal[i, j] = 0.0
                binormal[i, j] = 0.0
    return ok
