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
from scipy.optimize import minimize_scalar
from threadpoolctl import threadpool_limits

from core.errors import DataError
from core.trajectory import FloatArray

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
        Of the coefficients: between the Bayesian posterior
        sigma^2 (B^T B + lambda P)^-1 (Wahba 1983), which includes the
        smoothing's average bias, and the frequentist covariance of the
        estimate, which does not; see ``BAND_EXPONENT``.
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


BAND_EXPONENT = 1.3
"""The automatic spline's covariance is sigma^2 L^-T U diag(shrink^p) U^T L^-1 with p this.

p = 1 is the Bayesian posterior sigma^2 (B^T B + lambda P)^-1 (Wahba 1983),
which allows for the smoothing's average bias; p = 2 the frequentist
covariance of the estimate, which ignores the bias.  Monte Carlo (200
draws of issue 15's curve, 50 to 2 000 samples, noise 1e-4 to 1e-2) put the
truth's 2nd derivative inside the 2-sigma band at 99.3 % to 99.4 % of the
samples with p = 1 at 2 000 samples (too wide) and 86 % to 98 % with p = 1.3.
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
    covariance = sigma**2 * (to_coefficients * shrink**BAND_EXPONENT) @ to_coefficients.T
    return PenalizedSpline(
        spline=BSpline(knots, coefficients, k),
        covariance=np.asarray(0.5 * (covariance + covariance.T)),
        penalty=10.0**log_lambda,
        effective_parameters=edf,
        rss=rss,
        sigma=sigma,
    )


def _cholesky(gram: FloatArray) -> FloatArray:
    """Lower Cholesky factor of B^T B, with a rounding-level ridge if it is singular."""
    ridge = 0.0
    for _ in range(4):
        try:
            factor, _ = cho_factor(gram + ridge * np.eye(gram.shape[0]), lower=True)
            return np.tril(factor)
        except np.linalg.LinAlgError:
            ridge = max(ridge * 1e3, 1e-12 * float(np.max(np.diag(gram))))
    raise DataError("the samples are too few or too clustered for a spline of this degree")
