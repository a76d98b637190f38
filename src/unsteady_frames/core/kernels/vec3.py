"""Scalar 3-vector primitives for the numba kernels (the per-sample twins of :mod:`core.vec`).

Each function takes and returns plain floats, in the same order of
operations as :mod:`unsteady_frames.core.vec`, so that a kernel reproduces the numpy
reference to the last bit where no transcendental function is involved.
Only imported by the kernels (it needs numba).
"""

from __future__ import annotations

import math

from unsteady_frames.core.kernels._jit import jit

_SQUARES_MAX = 1e300
"""A sum of squares below this did not overflow (as in :mod:`unsteady_frames.core.vec`)."""
_SQUARES_MIN = 1e-290
"""A sum of squares above this kept its digits."""
_INFINITY = math.inf


@jit
def finite(x: float, y: float, z: float) -> bool:
    """Return whether x, y and z are all finite (no branch: the kernels call it per write)."""
    return (abs(x) < _INFINITY) & (abs(y) < _INFINITY) & (abs(z) < _INFINITY)


@jit
def dot(ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> float:
    """Return ``a . b``."""
    return ax * bx + ay * by + az * bz


@jit
def cross(
    ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float, float]:
    """Return ``a x b``, unscaled."""
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@jit
def max_abs(x: float, y: float, z: float) -> float:
    """Return the largest |component|."""
    return max(max(abs(x), abs(y)), abs(z))


@jit
def scale_of(x: float, y: float, z: float) -> float:
    """Return the unit scale of :func:`core.vec.scaled`: the largest |component|, or 1."""
    m = max_abs(x, y, z)
    return m if m > 0.0 else 1.0


@jit
def norm(x: float, y: float, z: float) -> float:
    """Return ``|a|`` as :func:`core.vec.norm`: plain where the squares are safe, else scaled."""
    squares = x * x + y * y + z * z
    if squares < _SQUARES_MAX and squares > _SQUARES_MIN:
        return math.sqrt(squares)
    m = scale_of(x, y, z)
    ux, uy, uz = x / m, y / m, z / m
    return math.sqrt(ux * ux + uy * uy + uz * uz) * m
