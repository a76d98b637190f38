"""Rounding bounds of the Frenet frame's jets (how far float64 moves Q' and Q''): reference.

The direct path differentiates T = R'/|R'| and B = c/|c| (c = R' x R'') by
jets (math.md section 5).  Each derivative of a unit vector u = w/|w| is a
difference of terms that cancel down to ``|u'| <= lambda_w``, with
``lambda_w = |w'|/|w|``: u' = w'/|w| - w (w.w')/|w|^3 has terms summing to
2 lambda_w in magnitude, u'' terms summing to 6 lambda_w^2 + 2 |w''|/|w|.
The transport path's omega and alpha carry the same rates (``s kappa <=
lambda_T``, ``s |tau| <= lambda_B``).  So in float64 Q' is good to
``e1 = 2 eps lambda`` and Q'' to ``e2 = eps (6 lambda^2 + 2 mu)``, with

- ``lambda = |R''|/|R'| + |c'|/|c|`` (1/T),
- ``mu = |R'''|/|R'| + |c''|/|c|`` (1/T^2).

Far from degeneracy this is ``eps`` times the squared rotation rate, far below
the exact comparisons' 1e-9.  Near an inflection of a planar stretch (R''
through 0, where the 1 mrad curvature test still calls the frame defined,
because R'' stays perpendicular to R'), ``|c'|/|c|`` grows as 1/(t - t_i):
the two approaches differed by up to 4.6 ``eps lambda^2 |rbar|`` on 300
random such curves, by 2.5e-9 to 8.7e-6 of |a| at 1e-4 to 3e-6 T from the
inflection (tests/test_core_rounding.py).  The bounds let the comparisons'
tolerance follow (:func:`unsteady_frames.core.pipeline.checks.motion_bounds`).
:mod:`.rounding_kernel` is the compiled twin.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.trajectory import FloatArray

EPS = float(np.finfo(np.float64).eps)


def frenet_rate_bounds(
    derivatives: FloatArray, scale: bool = True
) -> tuple[FloatArray, FloatArray]:
    """Return the rounding bounds e1 of Q' (1/T) and e2 of Q'' (1/T^2), each (N,).

    Parameters
    ----------
    derivatives : ndarray, shape (5, N, 3)
        R to R'''' (length, length/T, ...) of the mothership, with regular
        stand-ins where the frame is undefined.
    scale : bool
        Whether some magnitude is extreme, so that the vectors are scaled before
        their products (the chunk's ``scaled``): the kernel scales only then, this
        reference always.

    Notes
    -----
    Every magnitude is formed from max-abs-scaled vectors
    (:func:`unsteady_frames.core.vec.scaled`), so the bounds leave the float range only
    where the rates themselves do.
    """
    (s1, m1), (s2, m2), (s3, m3), (s4, m4) = (vec.scaled(d) for d in derivatives[1:5])

    def cross_norm(a: FloatArray, b: FloatArray) -> FloatArray:
        return vec.norm(vec.cross(a, b))

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        n1 = vec.norm(s1) * m1
        c = cross_norm(s1, s2)  # |c| / (m1 m2)
        rate_t = vec.norm(s2) * m2 / n1
        rate_b = (m3 / m2) * cross_norm(s1, s3) / c
        second_t = vec.norm(s3) * m3 / n1
        second_b = ((m3 / m1) * cross_norm(s2, s3) + (m4 / m2) * cross_norm(s1, s4)) / c
        rate = rate_t + rate_b
        return 2.0 * EPS * rate, EPS * (6.0 * rate * rate + 2.0 * (second_t + second_b))
