"""Kernel: the direct approach (math.md section 5), one loop over the samples.

Per sample: second-order jets (normalised Taylor coefficients) of T, N and B
built from the jets of R' and R'' through a norm, a cross product and a
quotient, then the jet of r = R + T rbar_T + N rbar_N + B rbar_B, as
:func:`unsteady_frames.core.kinematics.direct_reference.frame_jet` and
:func:`unsteady_frames.core.kinematics.direct_reference.direct_kinematics` do,
in the same order of operations.  Nothing here uses the angular velocity,
the angular acceleration or the Frenet-Serret formulas, and nothing is
shared with :mod:`unsteady_frames.core.kinematics.transport_kernel`.

A jet here is a tuple of 3 coefficients (X, X', X''/2): of 3-tuples for a
vector, of floats for a scalar.
"""

from __future__ import annotations

import math

import numpy as np

from unsteady_frames.core.kernels import vec3
from unsteady_frames.core.kernels._jit import jit
from unsteady_frames.core.trajectory import FloatArray

Vec = tuple[float, float, float]
"""A 3-vector."""
VectorJet = tuple[Vec, Vec, Vec]
"""Coefficients X, X', X''/2 of a vector."""
ScalarJet = tuple[float, float, float]
"""Coefficients f, f', f''/2 of a scalar."""


@jit
def _dot(a: Vec, b: Vec) -> float:
    return vec3.dot(a[0], a[1], a[2], b[0], b[1], b[2])


@jit
def _cross(a: Vec, b: Vec) -> Vec:
    return vec3.cross(a[0], a[1], a[2], b[0], b[1], b[2])


@jit
def _add(a: Vec, b: Vec) -> Vec:
    return a[0] + b[0], a[1] + b[1], a[2] + b[2]


@jit
def _times(s: float, a: Vec) -> Vec:
    return s * a[0], s * a[1], s * a[2]


@jit
def _over(a: Vec, m: float) -> Vec:
    return a[0] / m, a[1] / m, a[2] / m


@jit
def _jet_add(a: VectorJet, b: VectorJet) -> VectorJet:
    return _add(a[0], b[0]), _add(a[1], b[1]), _add(a[2], b[2])


@jit
def _jet_dot(a: VectorJet, b: VectorJet) -> ScalarJet:
    """Scalar jet of a . b (the Cauchy product of :func:`unsteady_frames.core.jets.dot`)."""
    return (
        _dot(a[0], b[0]),
        _dot(a[0], b[1]) + _dot(a[1], b[0]),
        _dot(a[0], b[2]) + _dot(a[1], b[1]) + _dot(a[2], b[0]),
    )


@jit
def _jet_cross(a: VectorJet, b: VectorJet) -> VectorJet:
    """Vector jet of a x b (as :func:`unsteady_frames.core.jets.cross`)."""
    return (
        _cross(a[0], b[0]),
        _add(_cross(a[0], b[1]), _cross(a[1], b[0])),
        _add(_add(_cross(a[0], b[2]), _cross(a[1], b[1])), _cross(a[2], b[0])),
    )


@jit
def _jet_scale(s: ScalarJet, v: VectorJet) -> VectorJet:
    """Scalar jet times vector jet (as :func:`unsteady_frames.core.jets.scale_vector`)."""
    return (
        _times(s[0], v[0]),
        _add(_times(s[0], v[1]), _times(s[1], v[0])),
        _add(_add(_times(s[0], v[2]), _times(s[1], v[1])), _times(s[2], v[0])),
    )


@jit
def _normalize_scaled(v: VectorJet) -> VectorJet:
    """Jet of v / |v| for a jet whose value has components of order 1.

    As :func:`unsteady_frames.core.jets.normalize_scaled`: the reciprocal of the square root of
    v . v (:func:`unsteady_frames.core.jets.sqrt`, :func:`unsteady_frames.core.jets.reciprocal`),
    times v.
    """
    squares = _jet_dot(v, v)
    r0 = math.sqrt(squares[0])
    half_inverse = 0.5 / r0
    r1 = (squares[1] - 0.0) * half_inverse
    r2 = (squares[2] - (0.0 + r1 * r1)) * half_inverse
    q0 = 1.0 / r0
    q1 = -(r1 * q0) * q0
    q2 = -(r1 * q1 + r2 * q0) * q0
    return _jet_scale((q0, q1, q2), v)


@jit
def direct_kernel(
    mothership: FloatArray,
    mav_relative: FloatArray,
    frame_valid: np.ndarray,
    mav_relative_finite: np.ndarray,
    scaled: bool,
    position_gs: FloatArray,
    velocity_gs: FloatArray,
    acceleration_gs: FloatArray,
    frame_q: FloatArray,
    frame_q_rate: FloatArray,
) -> bool:
    """Differentiate r = R + Q rbar: the MAV's r, v, a, and Q, Q', into the given arrays.

    Parameters
    ----------
    mothership, mav_relative, frame_valid, mav_relative_finite, scaled
        The fields of :class:`~unsteady_frames.core.kinematics.arrays.PathInputs`
        (rbar in Frenet components); ``scaled`` unit-scales the jets of R' and R''
        first (as ``core.kinematics.direct_reference.frame_jet``).
    position_gs, velocity_gs, acceleration_gs : ndarray, shape (N, 3)
        Out: r, r', r'' where ``frame_valid & mav_relative_finite``.
    frame_q, frame_q_rate : ndarray, shape (N, 3, 3)
        Out: Q = [T N B] (columns) and its exact derivative Q', where ``frame_valid``.
    """
    ok = True
    for n in range(mothership.shape[1]):
        for c in range(3):
            position_gs[n, c] = 0.0
            velocity_gs[n, c] = 0.0
            acceleration_gs[n, c] = 0.0
            for e in range(3):
                frame_q[n, c, e] = 0.0
                frame_q_rate[n, c, e] = 0.0
        if not frame_valid[n]:
            continue
        d = mothership[:, n]
        velocity = (  # jets of R' and R'': coefficients X^(k) / k!
            (d[1, 0], d[1, 1], d[1, 2]),
            (d[2, 0], d[2, 1], d[2, 2]),
            (d[3, 0] * 0.5, d[3, 1] * 0.5, d[3, 2] * 0.5),
        )
        acceleration = (
            (d[2, 0], d[2, 1], d[2, 2]),
            (d[3, 0], d[3, 1], d[3, 2]),
            (d[4, 0] * 0.5, d[4, 1] * 0.5, d[4, 2] * 0.5),
        )
        if scaled:  # T and B do not change when R' and R'' are scaled by positive constants
            mv = vec3.scale_of(d[1, 0], d[1, 1], d[1, 2])
            ma = vec3.scale_of(d[2, 0], d[2, 1], d[2, 2])
            velocity = (_over(velocity[0], mv), _over(velocity[1], mv), _over(velocity[2], mv))
            acceleration = (
                _over(acceleration[0], ma),
                _over(acceleration[1], ma),
                _over(acceleration[2], ma),
            )
        tangent = _normalize_scaled(velocity)
        binormal = _normalize_scaled(_jet_cross(velocity, acceleration))
        normal = _jet_cross(binormal, tangent)
        for k in range(2):
            ok &= vec3.finite(tangent[k][0], tangent[k][1], tangent[k][2])
            ok &= vec3.finite(normal[k][0], normal[k][1], normal[k][2])
            ok &= vec3.finite(binormal[k][0], binormal[k][1], binormal[k][2])
        for c in range(3):
            frame_q[n, c, 0] = tangent[0][c]
            frame_q[n, c, 1] = normal[0][c]
            frame_q[n, c, 2] = binormal[0][c]
            frame_q_rate[n, c, 0] = tangent[1][c]
            frame_q_rate[n, c, 1] = normal[1][c]
            frame_q_rate[n, c, 2] = binormal[1][c]
        if not mav_relative_finite[n]:
            continue
        b = mav_relative[:, n]
        position = (
            (d[0, 0], d[0, 1], d[0, 2]),
            (d[1, 0], d[1, 1], d[1, 2]),
            (d[2, 0] * 0.5, d[2, 1] * 0.5, d[2, 2] * 0.5),
        )
        position = _jet_add(position, _jet_scale((b[0, 0], b[1, 0], b[2, 0] * 0.5), tangent))
        position = _jet_add(position, _jet_scale((b[0, 1], b[1, 1], b[2, 1] * 0.5), normal))
        position = _jet_add(position, _jet_scale((b[0, 2], b[1, 2], b[2, 2] * 0.5), binormal))
        for c in range(3):
            position_gs[n, c] = position[0][c]
            velocity_gs[n, c] = position[1][c]
            acceleration_gs[n, c] = position[2][c] * 2.0
        ok &= vec3.finite(position_gs[n, 0], position_gs[n, 1], position_gs[n, 2])
        ok &= vec3.finite(velocity_gs[n, 0], velocity_gs[n, 1], velocity_gs[n, 2])
        ok &= vec3.finite(acceleration_gs[n, 0], acceleration_gs[n, 1], acceleration_gs[n, 2])
    return ok
