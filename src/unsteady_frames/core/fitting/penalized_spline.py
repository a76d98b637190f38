"""The penalised regression spline whose smoothing GCV chooses (O'Sullivan; math.md section 9).

:func:`penalized_spline` fits one component: B-spline knots at every few
samples (:func:`spline_knots`), a roughness penalty (:func:`penalty_matrix`)
weighted by the lambda that minimises the modified generalised
cross-validation, and the coefficients' covariance for the bands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline
from scipy.linalg import cho_factor, eigh, solve_triangular
from scipy.optimize import brentq, minimize_scalar
from threadpoolctl import threadpool_limits

from unsteady_frames.core.errors import DataError
from unsteady_frames.core.trajectory import FloatArray

MAX_SPLINE_INTERVALS = 250
"""Most knot intervals of an automatic spline: bounds its cost (O(n) + O(intervals^3))."""

POINTS_PER_INTERVAL = 3
"""Samples per knot interval of an automatic spline, below MAX_SPLINE_INTERVALS."""

GCV_GRID = 61
"""Penalties on the coarse log grid of the GCV search (before the bounded refinement)."""


@dataclass(frozen=True)
class PenalizedSpline:
    """A penalised regression spline and what its GCV chose.

    Attributes
    ----------
    spline : BSpline
    covariance : ndarray, shape (n_c, n_c)
        Of the coefficients, for the bands: the sampling covariance of the
        smoother with ``BAND_EXTRA_PARAMETERS`` more effective parameters
        than GCV chose (see there), length^2.
    penalty : float
        lambda, in length^0 time^(2m) (P integrates the squared m-th derivative).
    effective_parameters : float
        trace of the hat matrix (between m and n_c).
    rss : float
        Sum of squared residuals, length^2.
    sigma : float
        sqrt(rss / (n - effective_parameters)), the noise estimate, length.
    """

    spline: BSpline
    covariance: FloatArray
    penalty: float
    effective_parameters: float
    rss: float
    sigma: float


def spline_knots(t: FloatArray, k: int) -> FloatArray:
    """Knots of an automatic spline: interior knots at every POINTS_PER_INTERVAL-th sample.

    At most ``MAX_SPLINE_INTERVALS`` intervals (then at quantiles of the
    times), at most n - k of them, so there are no more coefficients than
    samples; the end knots are repeated k + 1 times.
    """
    n = t.shape[0]
    intervals = max(1, min(n // POINTS_PER_INTERVAL, MAX_SPLINE_INTERVALS, n - k))
    index = np.round(np.linspace(0, n - 1, intervals + 1)).astype(int)
    return np.concatenate([np.full(k + 1, t[0]), t[index[1:-1]], np.full(k + 1, t[-1])])


def penalty_matrix(knots: FloatArray, k: int, m: int) -> FloatArray:
    """P with c^T P c = integral of (d^m s / dt^m)^2 over the knots' span, shape (n_c, n_c).

    Gauss-Legendre with k - m + 1 nodes per knot interval is exact for the
    squared derivative (a polynomial of degree 2 (k - m) there).
    """
    n_c = knots.shape[0] - k - 1
    breaks = np.unique(knots)
    nodes, weights = np.polynomial.legendre.leggauss(k - m + 1)
    half = 0.5 * np.diff(breaks)[:, None]
    x = (half * nodes + 0.5 * (breaks[:-1] + breaks[1:])[:, None]).ravel()
    w = (half * weights).ravel()
    d = BSpline(knots, np.eye(n_c), k).derivative(m)(x)
    return np.asarray((d * w[:, None]).T @ d)


def penalty_order(k: int) -> int:
    """Choose the derivative a degree-k spline's roughness penalty integrates: the k-th.

    The k-th derivative is piecewise constant, so the penalty weighs its
    steps, as FITPACK's criterion does, and its null space is the
    polynomials of degree k - 1 (quartics for the default quintic).  On the
    smooth curves of tracking data this measured better for the 2nd
    derivative than the natural-spline order (k + 1) / 2: on issue 15's case
    (200 samples, sigma 1e-3, 30 seeds) the interior rbar'' error was 0.060
    of its largest value on average, against 0.076 for m = 4 and 0.11 for
    m = 3 (the polynomial of AICc degree: 0.068).
    """
    return k


BAND_EXTRA_PARAMETERS = 1.0
"""The automatic spline's bands are those of a smoother this many effective parameters rougher.

The coefficients c = L^-T U diag(shrink) z (see :func:`penalized_spline`)
have the sampling covariance sigma^2 L^-T U diag(shrink^2) U^T L^-1 at the
penalty GCV chose; it ignores the bias the smoothing leaves, and where GCV
smooths hard the bias dominates.  At 50 samples with noise 1e-2 GCV takes
the quartic null space of the penalty (the largest penalty of its search)
for 0.3 cos 0.6t in 38 % of 200 draws, and those fits held the truth's 2nd
derivative inside their 2-sigma band at about half the interior samples.
GCV stops where one more effective parameter would add about as much
variance as it removes squared bias, so the variance of the smoother with
tr A one larger, at the penalty lambda_b where
sum 1 / (1 + lambda_b d_i) = tr A(lambda) + 1 (:func:`band_shrink`),
carries that bias's scale; the polynomial's ``BAND_EXTRA_DEGREES`` follows
the same rule.

Monte Carlo, 200 draws of issue 15's curve (seed 17), the truth's rbar''
inside the 2-sigma band, over 50, 200, 2 000 samples and noise 1e-4, 1e-3,
1e-2 (``python scripts/calibration_table.py``): 94.0 % to 98.0 % with 1;
86.9 % at 50 samples and 1e-2 with 0.5; 98.1 % to 99.4 % with 2 (eight of
the nine corners measured, three over 99 %).  Tried and measured worse
at 50 samples and 1e-2: the previous rule (the hat matrix's eigenvalues
to the power 1.3 at GCV's penalty) 81.8 %, the
Bayesian posterior sigma^2 (B^T B + lambda P)^-1 83.6 %, either with the
delta-method variance of GCV's penalty added 86.6 % to 88.4 %, and the
penalty chosen by REML 88.4 % (91.5 % with Wood's correction for its
uncertainty), but REML doubled the rbar'' error at 200 samples.
"""

GCV_GAMMA = 1.4
"""Weight of the effective parameters in the GCV denominator (modified GCV, Kim and Gu 2004).

Plain GCV (1.0) now and then picks a far too small penalty; 1.4 curbs that
(on issue 15's case the worst interior rbar'' error of 30 seeds fell from
0.58 to 0.12 of its largest value).
"""


def penalized_spline(t: FloatArray, y: FloatArray, k: int) -> PenalizedSpline:
    """Fit the spline minimising RSS + lambda integral (s^(m))^2, lambda by (modified) GCV.

    Knots from :func:`spline_knots`, m from :func:`penalty_order`.  With
    M = B^T B = L L^T and L^-1 P L^-T = U diag(d) U^T (Demmler-Reinsch),
    the hat matrix has eigenvalues 1 / (1 + lambda d_i), so for z = U^T
    L^-1 B^T y

        RSS(lambda) = RSS_ls + sum ((lambda d_i / (1 + lambda d_i)) z_i)^2,
        GCV(lambda) = n RSS / (n - gamma sum 1 / (1 + lambda d_i))^2,

    (gamma = ``GCV_GAMMA``), each O(n_c): a grid of ``GCV_GRID`` penalties spanning the eigenvalues,
    then a bounded Brent refinement around the best.  Everything that
    touches the n samples is one sparse pass (B is banded), so the cost is
    O(n k^2 + n_c^3).  The dense algebra on n_c <= 255 runs on one BLAS
    thread: threads buy nothing at that size and, on a loaded machine, made
    it 20 times slower.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _penalized_spline(t, y, k)


def _penalized_spline(t: FloatArray, y: FloatArray, k: int) -> PenalizedSpline:
    n = t.shape[0]
    knots = spline_knots(t, k)
    basis = BSpline.design_matrix(t, knots, k)
    gram = np.asarray((basis.T @ basis).toarray())
    factor = _cholesky(gram)
    penalty = penalty_matrix(knots, k, penalty_order(k))
    half = solve_triangular(factor, penalty, lower=True)
    d, u = eigh(solve_triangular(factor, half.T, lower=True))
    d = np.clip(d, 0.0, None)
    # Coefficients c = L^-T U diag(shrink) z; at shrink = 1 the least-squares fit.
    to_coefficients = solve_triangular(factor.T, u, lower=False)
    z = u.T @ solve_triangular(factor, basis.T @ y, lower=True)
    rss_ls = float(np.sum((y - basis @ (to_coefficients @ z)) ** 2))

    def parts(log_lambda: float) -> tuple[float, float, FloatArray]:
        shrink = 1.0 / (1.0 + 10.0**log_lambda * d)
        rss = rss_ls + float(np.sum(((1.0 - shrink) * z) ** 2))
        return rss, float(np.sum(shrink)), shrink

    def gcv(log_lambda: float) -> float:
        rss, edf, _ = parts(log_lambda)
        score: float = n * rss / max(n - GCV_GAMMA * edf, 1e-12) ** 2
        return score

    positive = d[d > d.max() * 1e-14] if d.max() > 0 else np.ones(1)
    lo, hi = math.log10(1e-6 / positive.max()), math.log10(1e6 / positive.min())
    grid = np.linspace(lo, hi, GCV_GRID)
    best = int(np.argmin([gcv(x) for x in grid]))
    bounds = (grid[max(best - 1, 0)], grid[min(best + 1, GCV_GRID - 1)])
    refined = minimize_scalar(gcv, bounds=bounds, method="bounded", options={"xatol": 1e-3})
    log_lambda = float(refined.x) if refined.fun <= gcv(grid[best]) else float(grid[best])
    rss, edf, shrink = parts(log_lambda)
    sigma = math.sqrt(rss / max(n - edf, 1.0))
    coefficients = to_coefficients @ (shrink * z)
    rougher = band_shrink(d, log_lambda, edf + BAND_EXTRA_PARAMETERS)
    covariance = sigma**2 * (to_coefficients * rougher**2) @ to_coefficients.T
    return PenalizedSpline(
        spline=BSpline(knots, coefficients, k),
        covariance=np.asarray(0.5 * (covariance + covariance.T)),
        penalty=10.0**log_lambda,
        effective_parameters=edf,
        rss=rss,
        sigma=sigma,
    )


def band_shrink(d: FloatArray, log_lambda: float, target: float) -> FloatArray:
    """Shrink factors 1 / (1 + lambda_b d_i) of the smoother with tr A = ``target``, shape (n_c,).

    lambda_b <= 10^log_lambda solves sum 1 / (1 + lambda_b d_i) = target
    (the trace falls as lambda grows); a target of n_c or more (no penalty
    left to lift) gives the least-squares fit's factors, all 1.

    Parameters
    ----------
    d : ndarray, shape (n_c,)
        The Demmler-Reinsch eigenvalues (>= 0), time^-(2m).
    log_lambda : float
        log10 of the chosen penalty; ``target`` is at least its trace.
    target : float
        The effective parameters wanted.
    """
    if target >= d.shape[0] or d.max(initial=0.0) == 0.0:
        return np.ones_like(d)

    def excess(x: float) -> float:
        return float(np.sum(1.0 / (1.0 + 10.0**x * d))) - target

    low = math.log10(1e-12 / float(d.max()))
    if excess(log_lambda) >= 0.0:
        return np.asarray(1.0 / (1.0 + 10.0**log_lambda * d))
    if excess(low) <= 0.0:
        return np.ones_like(d)
    x = brentq(excess, low, log_lambda, xtol=1e-6)
    return np.asarray(1.0 / (1.0 + 10.0**x * d))


def _cholesky(gram: FloatArray) -> FloatArray:
    """Lower Cholesky factor of B^T B, with a rounding-level ridge if it is singular."""
    ridge = 0.0
    for _ in range(4):
        try:
            factor, _ = cho_factor(gram + ridge * np.eye(gram.shape[0]), lower=True)
            return np.asarray(np.tril(factor), dtype=np.float64)
        except np.linalg.LinAlgError:
            ridge = max(ridge * 1e3, 1e-12 * float(np.max(np.diag(gram))))
    raise DataError("the samples are too few or too clustered for a spline of this degree")
