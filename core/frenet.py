"""Frenet-Serret frame and intrinsic kinematics of a curve (math.md section 2).

All vectors are in the components of the space the curve lives in: GS for
the mothership R(t), Frenet (T, N, B of the mothership) for rbar(t).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core import vec
from core.degeneracy import BoolArray
from core.trajectory import FloatArray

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
    binormal_vector : ndarray, shape (N, 3)
        c = X' x X'' (not normalised).
    binormal_vector_norm : ndarray, shape (N,)
        |c|.
    tangent, normal, binormal : ndarray, shape (N, 3)
        T, N, B.
    """

    speed: FloatArray
    tangential_acceleration: FloatArray
    normal_acceleration: FloatArray
    curvature: FloatArray
    torsion: FloatArray
    binormal_vector: FloatArray
    binormal_vector_norm: FloatArray
    tangent: FloatArray
    normal: FloatArray
    binormal: FloatArray

    @property
    def frame_q(self) -> FloatArray:
        """Q = [T N B] as columns, shape (N, 3, 3): Frenet components to the curve's space."""
        return np.stack([self.tangent, self.normal, self.binormal], axis=-1)


def frenet_state(
    d1: FloatArray, d2: FloatArray, d3: FloatArray, moving: BoolArray, curved: BoolArray
) -> FrenetState:
    """Frenet frame and intrinsic quantities from the first three derivatives.

    Parameters
    ----------
    d1, d2, d3 : ndarray, shape (N, 3)
        X', X'', X''' (finite).
    moving : ndarray of bool, shape (N,)
        Speed nonzero: T, a_T, a_N and kappa are defined there.
    curved : ndarray of bool, shape (N,)
        ``moving`` and X' x X'' nonzero: N, B and tau are defined there too.

    Divisions use a denominator of 1 where the quantity is undefined, so every
    entry is finite; the caller masks with ``moving`` and ``curved``.
    """
    speed = vec.norm(d1)
    c = vec.cross(d1, d2)
    c_norm = vec.norm(c)
    safe_speed = np.where(moving, speed, 1.0)
    safe_c_norm = np.where(curved, c_norm, 1.0)
    tangent = d1 / safe_speed[:, None]
    binormal = c / safe_c_norm[:, None]
    normal = vec.cross(binormal, tangent)
    return FrenetState(
        speed=speed,
        tangential_acceleration=vec.dot(d1, d2) / safe_speed,
        normal_acceleration=c_norm / safe_speed,
        curvature=c_norm / safe_speed**3,
        torsion=vec.dot(c, d3) / safe_c_norm**2,
        binormal_vector=c,
        binormal_vector_norm=c_norm,
        tangent=tangent,
        normal=normal,
        binormal=binormal,
    )
