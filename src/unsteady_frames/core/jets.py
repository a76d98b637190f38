"""Truncated Taylor (jet) arithmetic on stacks of samples.

A jet of order K of a function f at N sample times is an array of shape
``(K + 1, N, ...)`` holding the normalised Taylor coefficients
``f_k = f^(k)(t) / k!``.  Sums, products, quotients, square roots and cross
products of jets are exact to rounding, so composing them differentiates
the composed function exactly (no symbolic algebra, no finite steps).  The
direct approach of math.md section 5 builds r(t) = R + Q rbar this way.

Scalar jets have shape ``(K + 1, N)``, vector jets ``(K + 1, N, 3)``.
"""

from __future__ import annotations

from collections.abc import Callable
from math import factorial

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.trajectory import FloatArray


def from_derivatives(derivatives: FloatArray) -> FloatArray:
    """Jet from stacked derivatives.

    Parameters
    ----------
    derivatives : ndarray, shape (K + 1, N, ...)
        ``derivatives[k]`` is the k-th time derivative.

    Returns
    -------
    ndarray, same shape
        Normalised Taylor coefficients ``derivatives[k] / k!``.
    """
    scale = np.array([1.0 / factorial(k) for k in range(derivatives.shape[0])], dtype=np.float64)
    return derivatives * scale.reshape((-1,) + (1,) * (derivatives.ndim - 1))


def to_derivatives(jet: FloatArray) -> FloatArray:
    """Stacked derivatives ``k! * jet[k]`` (inverse of :func:`from_derivatives`)."""
    scale = np.array([float(factorial(k)) for k in range(jet.shape[0])], dtype=np.float64)
    return jet * scale.reshape((-1,) + (1,) * (jet.ndim - 1))


def _convolve(
    a: FloatArray, b: FloatArray, product: Callable[[FloatArray, FloatArray], FloatArray]
) -> FloatArray:
    """Cauchy product ``c_k = sum_(i+j=k) product(a_i, b_j)`` of two jets."""
    first = product(a[0], b[0])
    out = np.empty((a.shape[0], *first.shape))
    out[0] = first
    for k in range(1, a.shape[0]):
        out[k] = product(a[0], b[k])
        for i in range(1, k + 1):
            out[k] += product(a[i], b[k - i])
    return out


def mul(a: FloatArray, b: FloatArray) -> FloatArray:
    """Product of jets; scalar jets ``(K+1, N)`` broadcast against vectors via ``[..., None]``."""
    return _convolve(a, b, np.multiply)


def scale_vector(s: FloatArray, v: FloatArray) -> FloatArray:
    """Scalar jet ``(K+1, N)`` times vector jet ``(K+1, N, 3)``."""
    return mul(s[..., None], v)


def dot(a: FloatArray, b: FloatArray) -> FloatArray:
    """Dot product of vector jets ``(K+1, N, 3)``, a scalar jet ``(K+1, N)``."""
    return _convolve(a, b, vec.dot)


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Cross product of vector jets ``(K+1, N, 3)``."""
    return _convolve(a, b, vec.cross)


def reciprocal(a: FloatArray) -> FloatArray:
    """Jet of ``1 / a`` for a scalar jet whose value ``a[0]`` is nonzero."""
    q = np.empty_like(a)
    q[0] = 1.0 / a[0]
    for k in range(1, a.shape[0]):
        q[k] = -sum(a[i] * q[k - i] for i in range(1, k + 1)) * q[0]
    return q


def sqrt(a: FloatArray) -> FloatArray:
    """Jet of ``sqrt(a)`` for a scalar jet whose value ``a[0]`` is positive."""
    s = np.empty_like(a)
    s[0] = np.sqrt(a[0])
    half_inverse = 0.5 / s[0]
    for k in range(1, a.shape[0]):
        inner = sum((s[i] * s[k - i] for i in range(1, k)), np.zeros_like(s[0]))
        s[k] = (a[k] - inner) * half_inverse
    return s


def norm(v: FloatArray) -> FloatArray:
    """Jet of the Euclidean norm of a vector jet; its value must be nonzero.

    The jet is scaled by its value's largest |component| before squaring, so
    that the squares stay in the float range.
    """
    scaled, scale = unit_scaled(v)
    return sqrt(dot(scaled, scaled)) * scale


def unit_scaled(v: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(v / m, m)``: the vector jet divided by its value's largest |component| per sample.

    ``m`` (shape (N,)) is a constant of each sample, so ``v / m`` is the jet of
    the scaled function; 1 where the value is 0.
    """
    _, m = vec.scaled(v[0])
    return v / m[None, :, None], m


def normalize(v: FloatArray) -> FloatArray:
    """Jet of the unit vector ``v / |v|``; ``|v|`` must be nonzero.

    ``v / |v|`` does not change when v is multiplied by a positive constant, so
    it is computed from the unit-scaled jet: nothing overflows.
    """
    return normalize_scaled(unit_scaled(v)[0])


def normalize_scaled(v: FloatArray) -> FloatArray:
    """:func:`normalize` of a jet whose value has components of order 1 (no rescaling)."""
    return scale_vector(reciprocal(sqrt(dot(v, v))), v)
