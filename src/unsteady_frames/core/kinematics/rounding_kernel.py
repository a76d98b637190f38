"""Kernel: the rounding bounds of the Frenet jets, per sample.

The per-sample twin of :func:`.rounding_reference.frenet_rate_bounds`: the same
ratios, from max-abs-scaled vectors where a sample needs the scaling; equal to it
to rounding.
"""

from __future__ import annotations

from unsteady_frames.core.kernels import vec3
from unsteady_frames.core.kernels._jit import jit
from unsteady_frames.core.kinematics.rounding_reference import EPS
from unsteady_frames.core.trajectory import FloatArray


@jit
def _unit(d: FloatArray, k: int, i: int, scale: bool) -> tuple[float, float, float, float]:
    """Return d[k, i] / m and m: m its largest |component| (1 where it is 0, or unscaled)."""
    m = vec3.scale_of(d[k, i, 0], d[k, i, 1], d[k, i, 2]) if scale else 1.0
    return d[k, i, 0] / m, d[k, i, 1] / m, d[k, i, 2] / m, m


@jit
def _cross_norm(ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> float:
    """Return ``|a x b|``."""
    cx, cy, cz = vec3.cross(ax, ay, az, bx, by, bz)
    return vec3.norm(cx, cy, cz)


@jit
def frenet_rate_bounds_kernel(
    derivatives: FloatArray, scale: bool, first: FloatArray, second: FloatArray
) -> None:
    """Write e1 of Q' (1/T) and e2 of Q'' (1/T^2) into ``first`` and ``second`` (each (N,)).

    ``derivatives`` (5, N, 3): R to R'''' (see
    :func:`.rounding_reference.frenet_rate_bounds`).
    ``scale``: whether some magnitude is extreme, so the vectors are max-abs-scaled
    before their products (the chunk's ``scaled``).
    """
    for i in range(derivatives.shape[1]):
        x1, y1, z1, m1 = _unit(derivatives, 1, i, scale)
        x2, y2, z2, m2 = _unit(derivatives, 2, i, scale)
        x3, y3, z3, m3 = _unit(derivatives, 3, i, scale)
        x4, y4, z4, m4 = _unit(derivatives, 4, i, scale)
        n1 = vec3.norm(x1, y1, z1) * m1
        c = _cross_norm(x1, y1, z1, x2, y2, z2)
        rate_t = vec3.norm(x2, y2, z2) * m2 / n1
        rate_b = (m3 / m2) * _cross_norm(x1, y1, z1, x3, y3, z3) / c
        second_t = vec3.norm(x3, y3, z3) * m3 / n1
        second_b = (
            (m3 / m1) * _cross_norm(x2, y2, z2, x3, y3, z3)
            + (m4 / m2) * _cross_norm(x1, y1, z1, x4, y4, z4)
        ) / c
        rate = rate_t + rate_b
        first[i] = 2.0 * EPS * rate
        second[i] = EPS * (6.0 * rate * rate + 2.0 * (second_t + second_b))
