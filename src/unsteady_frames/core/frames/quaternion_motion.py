"""A rotation's motion from a smooth quaternion curve and its derivatives (math.md section 13).

Quaternions are scalar last, ``(x, y, z, w)``, and map body components to
GS components: v_gs = q v_body q^*, the rotation matrix Q = R(q) of
``scipy.spatial.transform.Rotation.from_quat``.  A fitted curve p(t) in
the four components need not be unit; q = p / |p| is, and its derivatives
follow from p's by the quotient rule.  Then

    omega_gs = vec(2 q' q^*),  omega_body = vec(2 q^* q'),  alpha_gs = vec(2 q'' q^*)

(the last because q' q'^* is real), and Q', Q'' come from the bilinear
form B with R(q) = B(q, q): Q' = 2 B(q, q'), Q'' = 2 B(q', q') + 2 B(q, q'').
The two routes share q, q', q'' but no formula: the transport theorem uses
omega and alpha, the direct path Q' and Q''.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.trajectory import FloatArray


@dataclass(frozen=True)
class QuaternionMotion:
    """The rotation of a unit quaternion curve at N times.

    Attributes
    ----------
    quaternion : ndarray, shape (3, N, 4)
        q, q', q'' (1/T^k), unit q, scalar last.
    frame_q, frame_rate, frame_acceleration : ndarray, shape (N, 3, 3)
        Q, Q' (1/T), Q'' (1/T^2); Q maps body to GS components.
    omega_gs, alpha_gs : ndarray, shape (N, 3)
        Angular velocity (rad/T) and acceleration (rad/T^2), GS components.
    omega_body : ndarray, shape (N, 3)
        Angular velocity in body components (rad/T), what a gyro measures.
    """

    quaternion: FloatArray
    frame_q: FloatArray
    frame_rate: FloatArray
    frame_acceleration: FloatArray
    omega_gs: FloatArray
    alpha_gs: FloatArray
    omega_body: FloatArray


def unit_quaternion_derivatives(p: FloatArray) -> FloatArray:
    """Return q, q', q'' of q = p / |p| from p, p', p'', each shape (3, N, 4); |p| > 0.

    With n = |p|: n' = q . p', n'' = (|p'|^2 - n'^2) / n + q . p'',
    q' = (p' - q n') / n and q'' = (p'' - 2 q' n' - q n'') / n (from q n = p).
    """
    n = np.sqrt(np.sum(p[0] ** 2, axis=-1, keepdims=True))
    q = p[0] / n
    n1 = np.sum(q * p[1], axis=-1, keepdims=True)
    q1 = (p[1] - q * n1) / n
    n2 = (np.sum(p[1] ** 2, axis=-1, keepdims=True) - n1**2) / n + np.sum(
        q * p[2], axis=-1, keepdims=True
    )
    q2 = (p[2] - 2.0 * q1 * n1 - q * n2) / n
    return np.stack([q, q1, q2])


def _bilinear(a: FloatArray, b: FloatArray) -> FloatArray:
    """B(a, b) (N, 3, 3) of quaternions (N, 4), symmetric, with B(q, q) = R(q) for unit q.

    B = (a_w b_w - a_v . b_v) I + a_v b_v^T + b_v a_v^T + a_w [b_v]x + b_w [a_v]x.
    """
    av, aw, bv, bw = a[:, :3], a[:, 3], b[:, :3], b[:, 3]
    scalar = aw * bw - vec.dot(av, bv)
    out = scalar[:, None, None] * np.eye(3) + av[:, :, None] * bv[:, None, :]
    out += bv[:, :, None] * av[:, None, :]
    return out + _skew(aw[:, None] * bv + bw[:, None] * av)


def _skew(v: FloatArray) -> FloatArray:
    """[v]x (N, 3, 3), with [v]x u = v x u, of vectors (N, 3)."""
    zero = np.zeros(v.shape[0])
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    rows = [[zero, -z, y], [z, zero, -x], [-y, x, zero]]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def _vector_of_product_with_conjugate(a: FloatArray, q: FloatArray) -> FloatArray:
    """vec(a q^*) (N, 3) of quaternions (N, 4): q_w a_v - a_w q_v + q_v x a_v."""
    return q[:, 3:] * a[:, :3] - a[:, 3:] * q[:, :3] + vec.cross(q[:, :3], a[:, :3])


def quaternion_motion(p: FloatArray) -> QuaternionMotion:
    """Return the motion of q = p / |p| from p, p', p'' (3, N, 4), see the module docstring."""
    q = unit_quaternion_derivatives(p)
    omega_gs = 2.0 * _vector_of_product_with_conjugate(q[1], q[0])
    return QuaternionMotion(
        quaternion=q,
        frame_q=_bilinear(q[0], q[0]),
        frame_rate=2.0 * _bilinear(q[0], q[1]),
        frame_acceleration=2.0 * (_bilinear(q[1], q[1]) + _bilinear(q[0], q[2])),
        omega_gs=omega_gs,
        alpha_gs=2.0 * _vector_of_product_with_conjugate(q[2], q[0]),
        omega_body=body_axis_angles(q[0], q[1]),
    )


def body_axis_angles(q: FloatArray, dq: FloatArray) -> FloatArray:
    """Small rotations (N, 3), rad, body axes, of quaternion changes dq (N, 4) at unit q (N, 4).

    q exp(theta / 2) = q + (1/2) q (theta, 0) to first order, so theta is
    2 vec(q^* dq) = 2 (q_w dq_v - dq_w q_v - q_v x dq_v).
    """
    return np.asarray(
        2.0 * (q[:, 3:] * dq[:, :3] - dq[:, 3:] * q[:, :3] - vec.cross(q[:, :3], dq[:, :3]))
    )
