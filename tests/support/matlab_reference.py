"""The report's MATLAB (parts 4 to 6), re-implemented sample by sample in mpmath.

Written apart from :mod:`unsteady_frames.core.published`, as a literal transcription: every
``diff`` the MATLAB takes symbolically is a central difference at 60
significant digits, of a function of t that recomputes T, N, B, G and the
angles from scratch; only R and rbar and their first two derivatives come
from sympy.  Nothing is shared with the code under test but the example's
expressions.  Error budget (relative): the angle rates have steps of 1e-20
(truncation 1e-40, rounding 1e-40), alpha, a rate of a rate, 1e-12
(truncation 1e-24, inner error over step 1e-28), the direct v and a 1e-15
(1e-30 each): far below the 1e-12 the tests ask.

A variant is the set of the report's errors left in (their names as in
:mod:`unsteady_frames.core.published.errors`): ``transpose`` (r = R + G rbar),
``full_position`` (alpha x r, w x (w x r)), ``euler_atan`` (the atan angles
and element choice), ``omega_components`` (w = wbf, not Q wbf).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass

import mpmath as mp
import numpy as np
import sympy

DIGITS = 60
RATE_STEP = mp.mpf("1e-20")
ALPHA_STEP = mp.mpf("1e-12")
DIRECT_STEP = mp.mpf("1e-15")

Vec = list[mp.mpf]
Mat = list[Vec]  # rows


def _cross(a: Vec, b: Vec) -> Vec:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _norm(a: Vec) -> mp.mpf:
    return mp.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)


def _times(m: Mat, x: Vec) -> Vec:
    return [sum(m[i][j] * x[j] for j in range(3)) for i in range(3)]


def _transpose(m: Mat) -> Mat:
    return [[m[j][i] for j in range(3)] for i in range(3)]


def _add(*vectors: Vec) -> Vec:
    return [sum(v[i] for v in vectors) for i in range(3)]


def _scale(k: float, a: Vec) -> Vec:
    return [k * a[i] for i in range(3)]


def _rate(f: Callable[[mp.mpf], Vec], s: mp.mpf, h: mp.mpf) -> Vec:
    """Central difference (f(s + h) - f(s - h)) / 2h of a vector function."""
    ahead, behind = f(s + h), f(s - h)
    return [(ahead[i] - behind[i]) / (2 * h) for i in range(len(ahead))]


def _second(f: Callable[[mp.mpf], Vec], s: mp.mpf, h: mp.mpf) -> Vec:
    """Central second difference (f(s + h) - 2 f(s) + f(s - h)) / h^2."""
    ahead, here, behind = f(s + h), f(s), f(s - h)
    return [(ahead[i] - 2 * here[i] + behind[i]) / h**2 for i in range(len(ahead))]


def _compile(components: Sequence[str]) -> list[Callable[[mp.mpf], Vec]]:
    t = sympy.Symbol("t", real=True)
    expression = sympy.Matrix([sympy.sympify(c, locals={"t": t}) for c in components])
    return [
        (lambda f: lambda s: [mp.mpf(x) for x in f(s)])(
            sympy.lambdify(t, list(expression.diff(t, k)), "mpmath")
        )
        for k in range(3)
    ]


@dataclass(frozen=True)
class MatlabSeries:
    """v and a of both approaches, and the corrected truth, as float arrays (N, 3)."""

    velocity_transport: np.ndarray
    acceleration_transport: np.ndarray
    velocity_direct: np.ndarray
    acceleration_direct: np.ndarray
    velocity_truth: np.ndarray
    acceleration_truth: np.ndarray


def matlab_series(
    mothership: Sequence[str], mav: Sequence[str], times: Sequence[float], errors: Collection[str]
) -> MatlabSeries:
    """Compute the MATLAB's v and a (sections V and VI) with ``errors`` left in, at ``times``."""
    R = _compile(mothership)
    rbar = _compile(mav)
    errors = set(errors)

    def g_matrix(s: mp.mpf) -> Mat:  # G = [t1; n1; b1] (rows), the report's matrix
        d1, d2 = R[1](s), R[2](s)
        t1 = _scale(1 / _norm(d1), d1)
        c = _cross(d1, d2)
        b1 = _scale(1 / _norm(c), c)
        n1 = _cross(b1, t1)
        return [t1, n1, b1]

    def m_matrix(s: mp.mpf) -> Mat:
        g = g_matrix(s)
        return g if "transpose" in errors else _transpose(g)

    def angles(s: mp.mpf) -> Vec:
        g = g_matrix(s)
        g13, g23, g31, g32, g33 = g[0][2], g[1][2], g[2][0], g[2][1], g[2][2]
        if "euler_atan" in errors:  # phi = atan(G(1,3)/-G(2,3)); theta; psi = atan(G(3,1)/G(3,2))
            return [
                mp.atan(g13 / -g23),
                mp.atan(mp.sqrt(1 - g33**2) / g33),
                mp.atan(g31 / g32),
            ]
        return [mp.atan2(g31, -g32), mp.atan2(mp.sqrt(g31**2 + g32**2), g33), mp.atan2(g13, g23)]

    def w(s: mp.mpf) -> Vec:
        _, theta, psi = angles(s)
        phid, thetad, psid = _rate(angles, s, RATE_STEP)
        wbf = [
            phid * mp.sin(theta) * mp.sin(psi) + thetad * mp.cos(psi),
            phid * mp.sin(theta) * mp.cos(psi) - thetad * mp.sin(psi),
            phid * mp.cos(theta) + psid,
        ]
        return wbf if "omega_components" in errors else _times(_transpose(g_matrix(s)), wbf)

    def r_of(s: mp.mpf, m: Callable[[mp.mpf], Mat]) -> Vec:
        return _add(R[0](s), _times(m(s), rbar[0](s)))

    def q_matrix(s: mp.mpf) -> Mat:
        return _transpose(g_matrix(s))

    rows: list[list[Vec]] = []
    with mp.workdps(DIGITS):
        for time in times:
            s = mp.mpf(time)
            m = m_matrix(s)
            omega = w(s)
            alpha = _rate(w, s, ALPHA_STEP)
            rho = _times(m, rbar[0](s))
            r = _add(R[0](s), rho)
            lever = r if "full_position" in errors else rho
            m_rate = _times(m, rbar[1](s))
            v = _add(R[1](s), m_rate, _cross(omega, rho))
            a = _add(
                R[2](s),
                _times(m, rbar[2](s)),
                _cross(alpha, lever),
                _cross(_scale(2, omega), m_rate),
                _cross(omega, _cross(omega, lever)),
            )

            def report_r(u: mp.mpf) -> Vec:
                return r_of(u, m_matrix)

            def true_r(u: mp.mpf) -> Vec:
                return r_of(u, q_matrix)

            dr, ddr = _rate(report_r, s, DIRECT_STEP), _second(report_r, s, DIRECT_STEP)
            dr_true, ddr_true = _rate(true_r, s, DIRECT_STEP), _second(true_r, s, DIRECT_STEP)
            rows.append([v, a, dr, ddr, dr_true, ddr_true])
    arrays = [np.array([[float(x) for x in row[j]] for row in rows]) for j in range(6)]
    return MatlabSeries(*arrays)


def max_relative(x: np.ndarray, y: np.ndarray, truth: np.ndarray) -> tuple[float, int]:
    """``max |x - y| / max |truth|`` (norms per sample) and the index of the peak."""
    delta = np.sqrt(((x - y) ** 2).sum(axis=1))
    scale = np.sqrt((truth**2).sum(axis=1)).max()
    return float(delta.max() / scale), int(delta.argmax())
