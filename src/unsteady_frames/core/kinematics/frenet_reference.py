"""Frenet-Serret frame, intrinsic kinematics and classification of a curve: the reference.

Math.md sections 2 and 7, vectorised numpy; :mod:`.frenet_kernel` is its compiled twin.
All vectors are in the components of the space the curve lives in: GS for
the mothership R(t), Frenet (T, N, B of the mothership) for rbar(t).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.kinematics.arrays import CurveArrays, put, put_fields
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

# Derivatives X', X'', X''', X'''' of the unit helix (cos t, sin t, t) at t = 0:
# a sample where every Frenet quantity is well defined.  Undefined samples are
# replaced by it before any division, so no NaN or inf is ever formed; their
# results are masked afterwards.
_BENIGN = np.array([[0.0, 1.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])


def substitute_benign(derivatives: FloatArray, undefined: BoolArray) -> FloatArray:
    """Copy of ``derivatives`` with undefined samples replaced by a regular one.

    Parameters
    ----------
    derivatives : ndarray, shape (K + 1, N, 3)
        X, X', ... X^(K); ``X`` itself is set to 0 at undefined samples.
    undefined : ndarray of bool, shape (N,)
    """
    out = derivatives.copy()
    if undefined.any():
        out[0, undefined] = 0.0
        for k in range(1, derivatives.shape[0]):
            out[k, undefined] = _BENIGN[k - 1]
    return out


@dataclass(frozen=True)
class FrenetState:
    """Frenet frame and intrinsic quantities at N samples.

    Finite at every sample; callers mask where a quantity is undefined.
    Computed from the unit-scaled derivatives ``X^(k) / m_k`` (``m_k`` the
    largest |component| of X^(k) at that sample), so that nothing is squared
    or multiplied outside the float range: every quantity is finite wherever
    its true value is a float.

    Attributes
    ----------
    speed : ndarray, shape (N,)
        s = |X'|.
    tangential_acceleration : ndarray, shape (N,)
        a_T = s' = (X' . X'') / s.
    normal_acceleration : ndarray, shape (N,)
        a_N = |c| / s, with c = X' x X''.
    curvature, torsion : ndarray, shape (N,)
        kappa = |c| / s^3, tau = (c . X''') / |c|^2.
    tangent, normal, binormal : ndarray, shape (N, 3)
        T, N, B.
    scales : tuple of 2 ndarray of shape (N,), or of 2 floats
        m_1, m_2: the largest |component| of X' and X'' (1 where 0), or 1.0
        and 1.0 when the state was computed unscaled.
    scaled_speed, scaled_acceleration_norm : ndarray, shape (N,)
        |X'| / m_1 and |X''| / m_2.
    scaled_cross : ndarray, shape (N, 3)
        c / (m_1 m_2) = (X' / m_1) x (X'' / m_2).
    scaled_cross_norm : ndarray, shape (N,)
        |c| / (m_1 m_2).
    """

    speed: FloatArray
    tangential_acceleration: FloatArray
    normal_acceleration: FloatArray
    curvature: FloatArray
    torsion: FloatArray
    tangent: FloatArray
    normal: FloatArray
    binormal: FloatArray
    scales: tuple[FloatArray | float, FloatArray | float]
    scaled_speed: FloatArray
    scaled_acceleration_norm: FloatArray
    scaled_cross: FloatArray
    scaled_cross_norm: FloatArray

    @property
    def frame_q(self) -> FloatArray:
        """Q = [T N B] as columns, shape (N, 3, 3): Frenet components to the curve's space."""
        return np.stack([self.tangent, self.normal, self.binormal], axis=-1)


def frenet_state(
    d1: FloatArray, d2: FloatArray, d3: FloatArray, *, scale: bool = True
) -> FrenetState:
    """Frenet frame and intrinsic quantities from the first three derivatives.

    Parameters
    ----------
    d1, d2, d3 : ndarray, shape (N, 3)
        X', X'', X''' (finite).
    scale : bool
        Work with unit-scaled X' and X'' (False only when their norms are known
        to lie in ``unsteady_frames.core.vec.SAFE_MIN`` .. ``SAFE_MAX``: then m_1 = m_2 = 1).

    Notes
    -----
    Divisions use a denominator of 1 where it is 0 (X' = 0: T, a_T, a_N and
    kappa are undefined; X' x X'' = 0: N, B and tau are), so every entry is
    finite where the true value is; near those points entries may be huge or
    infinite.  The caller decides where the frame is defined
    (:mod:`unsteady_frames.core.degeneracy`) and masks the rest.
    """
    u, m1 = vec.scaled_if(d1, scale)
    w, m2 = vec.scaled_if(d2, scale)
    u_norm = vec.norm(u)
    w_norm = vec.norm(w)
    c = vec.cross(u, w)
    c_norm = vec.norm(c)
    safe_u = np.where(u_norm > 0.0, u_norm, 1.0)
    safe_c = np.where(c_norm > 0.0, c_norm, 1.0)
    tangent = u / safe_u[:, None]
    binormal = c / safe_c[:, None]
    normal = vec.cross(binormal, tangent)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # masked by the caller
        curvature = (m2 / m1) / m1 * (c_norm / safe_u**3)
        torsion = vec.dot(c, d3) / m1 / m2 / safe_c**2  # c is O(1): c . X''' cannot overflow
        # A speed so small that m2 / m1^2 overflows, times X' x X'' = 0, is inf * 0:
        # kappa is 0 there.  Where |c|^2 underflows (0 / 0): tau from the unit binormal.
        curvature = np.where(c_norm > 0.0, curvature, 0.0)
        torsion = np.where(np.isfinite(torsion), torsion, vec.dot(binormal, d3) / safe_c / m1 / m2)
    return FrenetState(
        speed=m1 * u_norm,
        tangential_acceleration=m2 * (vec.dot(u, w) / safe_u),
        normal_acceleration=m2 * (c_norm / safe_u),
        curvature=curvature,
        torsion=torsion,
        tangent=tangent,
        normal=normal,
        binormal=binormal,
        scales=(m1, m2),
        scaled_speed=u_norm,
        scaled_acceleration_norm=w_norm,
        scaled_cross=c,
        scaled_cross_norm=c_norm,
    )


@dataclass(frozen=True)
class CurveState:
    """One curve's derivatives and where its Frenet quantities are defined.

    Attributes
    ----------
    derivatives : ndarray, shape (K + 1, N, 3)
        X, X', ..., X^(K), non-finite samples zeroed (L, L/T, ...).
    finite, moving, curved : ndarray of bool, shape (N,)
        Finite; and |X'| nonzero (T defined); and X', X'' not parallel (N, B defined).
    frenet : FrenetState
        ``frenet_state(X', X'', X''')``.
    scaled : bool
        Whether some magnitude is extreme, so vectors are unit-scaled before squaring.
    """

    derivatives: FloatArray
    finite: BoolArray
    moving: BoolArray
    curved: BoolArray
    frenet: FrenetState
    scaled: bool


def needs_scaling(d: FloatArray, first: int, last: int) -> bool:
    """Whether the norms of ``d[first]`` .. ``d[last]`` leave ``core.vec``'s safe range."""
    return not vec.in_safe_range(*[vec.norm(x) for x in d[first : last + 1]])


def classify(derivatives: FloatArray, finite: BoolArray, dt: FloatArray) -> CurveState:
    """Build a curve's Frenet state and where T, and N and B, are defined (sections 2, 7).

    Parameters
    ----------
    derivatives : ndarray, shape (K + 1, N, 3), K >= 3
        X to X^(K), non-finite samples zeroed.
    finite : ndarray of bool, shape (N,)
    dt : ndarray, shape (N,)
        The local grid step (:func:`unsteady_frames.core.thresholds.local_step`, T).
    """
    norms = [vec.norm(x) for x in derivatives[1:]]  # |X'| .. |X^(K)|
    # Scale before squaring only where some magnitude is extreme (math.md section 7).
    scaled = not vec.in_safe_range(*norms)
    state = frenet_state(derivatives[1], derivatives[2], derivatives[3], scale=scaled)
    m1, m2 = state.scales
    speed_change = thresholds.change_over_step(norms[1:2], dt)  # |X''| dt
    moving = finite & ~thresholds.zero_speed(state.speed, speed_change, m1)
    floor = thresholds.ACCELERATION_RTOL * thresholds.change_over_step(norms[2:3], dt) / m2
    curved = moving & ~thresholds.collinear(
        state.scaled_cross_norm, state.scaled_speed, state.scaled_acceleration_norm, floor
    )
    return CurveState(derivatives, finite, moving, curved, state, scaled)


def curve_step(
    d: FloatArray, dt: FloatArray, finite: BoolArray, scaled: bool, out: CurveArrays
) -> None:
    """Write a curve's Frenet state and (moving, curved) into ``out``, 0 where masked.

    ``d`` (K + 1, N, 3), K >= 3: X to X^(K), zeroed where not ``finite``; ``dt`` (N,)
    the local step; ``scaled``: :func:`needs_scaling` of X' .. X^(K).
    """
    classified = classify(d, finite, dt)
    assert classified.scaled == scaled
    state = classified.frenet
    moving, curved = classified.moving, classified.curved
    put(out.speed, state.speed, finite)
    along = ("tangential_acceleration", "normal_acceleration", "curvature", "tangent")
    put_fields(out, state, moving, *along)
    put_fields(out, state, curved, "torsion", "normal", "binormal")
    out.moving[:] = moving
    out.curved[:] = curved
