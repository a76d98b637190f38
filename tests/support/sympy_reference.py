"""Independent reference: trajectories and the MAV's kinematics derived with sympy.

Nothing here uses the core's maths: r(t) = R + T rbar_T + N rbar_N + B rbar_B is
composed symbolically from its definition and differentiated by sympy.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import numpy as np
import sympy as sp

T = sp.Symbol("t", real=True)


class SympyTrajectory:
    """A Trajectory (core.trajectory protocol) from three sympy expressions in ``T``."""

    time_range = None

    def __init__(self, components: Sequence[sp.Expr], max_order: int = 4) -> None:
        self.components = [sp.sympify(c) for c in components]
        self._functions = [
            sp.lambdify(T, [sp.diff(c, T, k) for c in self.components], "numpy")
            for k in range(max_order + 1)
        ]

    def derivatives(self, t: np.ndarray, order: int) -> np.ndarray:
        """Return X .. X^(order) at ``t``, shape (order + 1, N, 3), from sympy's derivatives."""
        out = np.empty((order + 1, t.size, 3))
        for k in range(order + 1):
            for i, value in enumerate(self._functions[k](t)):
                out[k, :, i] = value
        return out


def _unit(v: sp.Matrix) -> sp.Matrix:
    return v / sp.sqrt(v.dot(v))


class SympyMav:
    """r, v, a of the MAV composed and differentiated symbolically."""

    def __init__(self, mothership: Sequence[sp.Expr], rbar: Sequence[sp.Expr]) -> None:
        self.R = sp.Matrix(mothership)
        self.rbar = sp.Matrix(rbar)

    @cached_property
    def frame(self) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
        """Return the Frenet frame (T, N, B) of R, as sympy column vectors."""
        d1, d2 = self.R.diff(T), self.R.diff(T, 2)
        tangent = _unit(d1)
        binormal = _unit(d1.cross(d2))
        return tangent, binormal.cross(tangent), binormal

    @cached_property
    def position(self) -> sp.Matrix:
        """Return r = R + Q rbar as a sympy column vector."""
        tangent, normal, binormal = self.frame
        return self.R + self.rbar[0] * tangent + self.rbar[1] * normal + self.rbar[2] * binormal

    def evaluate(self, times: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """r, v, a at ``times``, each shape (len(times), 3).

        The composed expressions are differentiated by sympy and evaluated in
        float64 (``lambdify`` with common-subexpression elimination).
        """
        r = self.position
        v = r.diff(T)
        a = v.diff(T)
        function = sp.lambdify(T, [list(r), list(v), list(a)], "numpy", cse=True)
        values = [np.array(function(x), dtype=float) for x in times]
        stacked = np.stack(values, axis=1)  # (3 quantities, len(times), 3)
        return stacked[0], stacked[1], stacked[2]


def relative_error(x: np.ndarray, reference: np.ndarray) -> float:
    """Max |x - reference| / max |reference| (Euclidean norms per row)."""
    return float(
        np.linalg.norm(x - reference, axis=-1).max() / np.linalg.norm(reference, axis=-1).max()
    )
