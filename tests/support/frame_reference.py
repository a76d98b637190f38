"""Independent references for the frame kinds: sympy derivations evaluated to 30 digits.

Nothing here uses the core: each frame is built from its definition, its
angular velocity from ``omega = 1/2 sum_i e_i x e_i'`` and its angular
acceleration as ``omega'``, all differentiated by sympy and evaluated with
mpmath at 30 significant digits.
"""

from __future__ import annotations

from collections.abc import Sequence

import mpmath
import numpy as np
import sympy as sp

T = sp.Symbol("t", real=True)
DIGITS = 30


def _unit(v: sp.Matrix) -> sp.Matrix:
    return v / sp.sqrt(v.dot(v))


class SympyFrame:
    """A frame [e1 e2 e3] given as sympy expressions in ``T``, with its omega and alpha."""

    def __init__(self, columns: Sequence[sp.Matrix]) -> None:
        self.columns = list(columns)
        rates = [e.diff(T) for e in self.columns]
        self.omega = (
            sum((e.cross(de) for e, de in zip(self.columns, rates, strict=True)), sp.zeros(3, 1))
            / 2
        )
        self.alpha = self.omega.diff(T)

    def evaluate(self, times: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Q (N, 3, 3), omega_gs (N, 3) and alpha_gs (N, 3) at ``times``, 30 digits then float."""
        q_matrix = sp.Matrix.hstack(*self.columns)
        functions = [
            sp.lambdify(T, m, "mpmath", cse=True) for m in (q_matrix, self.omega, self.alpha)
        ]
        out: list[list[np.ndarray]] = [[], [], []]
        with mpmath.workdps(DIGITS):
            for t in times:
                for i, function in enumerate(functions):
                    value = function(mpmath.mpf(t))
                    out[i].append(np.array(value.tolist(), dtype=float))
        return (
            np.stack(out[0]),
            np.stack(out[1])[:, :, 0],
            np.stack(out[2])[:, :, 0],
        )


def flight_path_frame(mothership: Sequence[sp.Expr], up: Sequence[float] = (0, 0, 1)) -> SympyFrame:
    """e1 = T, e2 = (k x T)/|k x T|, e3 = e1 x e2 of R(t) = ``mothership``."""
    velocity = sp.Matrix(mothership).diff(T)
    k = sp.Matrix([sp.nsimplify(x) for x in up])
    e1 = _unit(velocity)
    e2 = _unit(k.cross(velocity))
    return SympyFrame([e1, e2, e1.cross(e2)])


def mav_motion(
    mothership: Sequence[sp.Expr], rbar: Sequence[sp.Expr], frame: SympyFrame
) -> sp.Matrix:
    """Compose r = R + Q rbar symbolically (a 3x1 matrix in ``T``)."""
    q_matrix = sp.Matrix.hstack(*frame.columns)
    return sp.Matrix(mothership) + q_matrix * sp.Matrix(rbar)


def evaluate_motion(r: sp.Matrix, times: Sequence[float]) -> tuple[np.ndarray, ...]:
    """r, v, a (each (N, 3)) of a symbolic r(t), 30 digits then float."""
    functions = [sp.lambdify(T, m, "mpmath", cse=True) for m in (r, r.diff(T), r.diff(T, 2))]
    out: list[list[np.ndarray]] = [[], [], []]
    with mpmath.workdps(DIGITS):
        for t in times:
            for i, function in enumerate(functions):
                out[i].append(np.array(function(mpmath.mpf(t)).tolist(), dtype=float)[:, 0])
    return tuple(np.stack(x) for x in out)
