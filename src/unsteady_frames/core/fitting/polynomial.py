"""Least-squares polynomial fits, with the degree chosen by AICc (math.md section 9).

Each component is ``numpy.polynomial.Polynomial.fit``: a polynomial in a
scaled variable (the data's time range maps onto [-1, 1]; raw-t fits of
degree 7 are badly conditioned).  :func:`fit_polynomial` is the entry point.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from numpy.polynomial import Polynomial
from numpy.polynomial.polynomial import polyvander
from scipy.linalg import solve_triangular
from threadpoolctl import threadpool_limits

from unsteady_frames.core.errors import DataError
from unsteady_frames.core.fitting.arguments import (
    non_negative_int,
    numeric_failure,
    require_fit_range,
    require_points,
)
from unsteady_frames.core.fitting.noise import EXACT_RESIDUAL_RTOL, estimate_noise
from unsteady_frames.core.fitting.report import (
    ComponentFitReport,
    DegreeSelection,
    FitReport,
    residual_quality,
)
from unsteady_frames.core.fitting.trajectory import FittedTrajectory, Model
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.trajectory import FloatArray

DegreeSpec = int | Literal["auto"]


class _PolynomialModel:
    """A numpy Polynomial behind the :class:`Model` interface.

    ``covariance`` (d + 1, d + 1) is that of ``polynomial.coef`` (window variable).
    """

    def __init__(self, polynomial: Polynomial, covariance: FloatArray | None = None) -> None:
        self.polynomial = polynomial
        d = polynomial.coef.shape[0]
        self.covariance = np.zeros((d, d)) if covariance is None else covariance

    def __call__(self, t: FloatArray) -> FloatArray:
        return np.asarray(self.polynomial(t), dtype=np.float64)

    def derivative(self, k: int) -> _PolynomialModel:
        return _PolynomialModel(self.polynomial.deriv(k))

    def derivative_covariance(self, t: FloatArray, order: int) -> FloatArray:
        """Covariance of (f, f', ..., f^(order)) at each t, shape (N, order + 1, order + 1)."""
        rows = polynomial_derivative_rows(self.polynomial, t, order, self.covariance.shape[0] - 1)
        covariance: FloatArray = np.einsum("ikp,pq,ilq->ikl", rows, self.covariance, rows)
        return covariance


def polynomial_derivative_rows(
    polynomial: Polynomial, t: FloatArray, order: int, d: int
) -> FloatArray:
    """d^k/dt^k of the window-variable monomials x^p, p <= d, at t: shape (N, order + 1, d + 1).

    With x = off + scl t (the polynomial's map), d^k x^p / dt^k = scl^k p!/(p - k)! x^(p - k).
    """
    off, scl = polynomial.mapparms()
    x = off + scl * np.asarray(t, dtype=np.float64)
    p = np.arange(d + 1)
    out = np.zeros((x.shape[0], order + 1, d + 1))
    for k in range(order + 1):
        falling = np.array([math.perm(int(q), k) for q in p], dtype=np.float64)
        powers = np.where(p >= k, x[:, None] ** np.clip(p - k, 0, None), 0.0)
        out[:, k, :] = scl**k * falling * powers
    return out


def fit_polynomial(
    samples: Samples,
    degree: Sequence[DegreeSpec] | DegreeSpec = "auto",
    *,
    max_degree: int = 12,
) -> FittedTrajectory:
    """Least-squares polynomial per component, in the scaled variable.

    Each component is ``numpy.polynomial.Polynomial.fit(t, y, d)``: the
    domain [t_min, t_max] maps onto the window [-1, 1].

    Automatic degree ("auto"): the degree d in 0 .. min(max_degree, n - 4)
    with the lowest corrected Akaike information criterion

        AICc(d) = n ln(RSS_d / n) + 2 K + 2 K (K + 1) / (n - K - 1),   K = d + 2,

    where RSS_d is the sum of squared residuals of the degree-d fit and K
    counts its d + 1 coefficients and the noise variance (Burnham and
    Anderson's convention for least squares).  The candidates stop at
    n - 4 so that n - K - 1 > 0.  RSS_d is floored at
    ``n (EXACT_RESIDUAL_RTOL max|y|)^2`` so that fits exact to rounding tie
    and the penalty picks the lowest of them.  The scores of all candidates
    are in ``report.components[j].selection``.

    Parameters
    ----------
    samples : Samples
        N samples; times in the data's time unit, positions in its length unit.
    degree : int, "auto", or a sequence of 3 of them
        One degree (or "auto") for all components, or one per component.
    max_degree : int
        Highest degree "auto" considers.

    Returns
    -------
    FittedTrajectory
        One polynomial per component; the chosen degrees and their scores in its report.

    Raises
    ------
    DataError
        A degree that is not an integer >= 0, fewer than degree + 1 samples
        ("component 2 needs at least 8 points for degree 7, got 5"), or fewer
        than 4 samples for "auto".
        Positions or times out of a fit's range, or steps too small
        (:func:`~unsteady_frames.core.fitting.arguments.require_fit_range`).
        An overflow or failed decomposition, naming the component.
    """
    specs = _degree_specs(degree)
    max_degree = non_negative_int(max_degree, "max_degree")
    require_fit_range(samples)
    # Small least-squares problems: one BLAS thread (threads only contend, see penalized_spline).
    with threadpool_limits(limits=1, user_api="blas"):
        return _fit_polynomial(samples, specs, max_degree)


def _fit_polynomial(samples: Samples, specs: list[DegreeSpec], max_degree: int) -> FittedTrajectory:
    models: list[Model] = []
    fits: list[ComponentFitReport] = []
    for j, spec in enumerate(specs):
        y = samples.position[:, j]
        selection = None
        with numeric_failure(j):
            if spec == "auto":
                selection = _select_degree(samples.t, y, max_degree, j)
                d = selection.chosen
            else:
                d = spec
                require_points(samples.n, d + 1, f"degree {d}", j)
            polynomial = Polynomial.fit(samples.t, y, d)
            band_degree = d
            if spec == "auto":
                band_degree = min(d + BAND_EXTRA_DEGREES, max_degree, samples.n - 2)
            covariance = _polynomial_covariance(polynomial, samples.t, y, max(d, band_degree))
            fits.append(_polynomial_report(j, polynomial, samples, selection))
        models.append(_PolynomialModel(polynomial, covariance))
    return FittedTrajectory(samples, models, FitReport(tuple(fits)))


BAND_EXTRA_DEGREES = 2
"""An automatic degree's bands are those of a fit this many degrees higher.

AICc stops where the bias it leaves is about as large as the variance one
more degree would add, so the bands of the chosen degree alone miss the
truth too often (Monte Carlo: the 2-sigma band held the truth's 2nd
derivative at 75 % to 90 % of the samples); the variance of degree d + 2
includes that bias's scale (90 % to 99 %).  A degree given by hand is the
user's model: its bands are its own.
"""


def _polynomial_covariance(
    polynomial: Polynomial, t: FloatArray, y: FloatArray, band_degree: int
) -> FloatArray:
    """sigma^2 (V^T V)^-1 of the coefficients of degree ``band_degree``, shape (D + 1, D + 1).

    V is the window-variable Vandermonde matrix of degree D = band_degree
    (>= the fit's degree d; the fit's own coefficients are those of degree
    d, the higher ones zero).  sigma^2 = RSS_d / (n - d - 1); with no
    residual degree of freedom (n = d + 1, interpolation) sigma comes from
    :func:`estimate_noise`.
    """
    off, scl = polynomial.mapparms()
    d = polynomial.coef.shape[0] - 1
    n = t.shape[0]
    residual = y - polynomial(t)
    if n > d + 1:
        variance = float(np.sum(residual**2)) / (n - d - 1)
    else:
        variance = estimate_noise(y) ** 2
    d = band_degree
    _, r = np.linalg.qr(polyvander(off + scl * t, d))
    r_inverse = solve_triangular(r, np.eye(d + 1))
    return np.asarray(variance * (r_inverse @ r_inverse.T))


def _degree_specs(degree: Sequence[DegreeSpec] | DegreeSpec) -> list[DegreeSpec]:
    """Three validated per-component degree specifications."""
    if isinstance(degree, str) or not isinstance(degree, Sequence):
        specs: list[Any] = [degree] * 3
    else:
        specs = list(degree)
        if len(specs) != 3:
            raise DataError(f"expected 3 degrees (one per component), got {len(specs)}")
    return [s if s == "auto" else non_negative_int(s, "degree (or 'auto')") for s in specs]


def _aicc(rss: float, n: int, degree: int) -> float:
    """Score a least-squares polynomial fit by the corrected AIC (formula in fit_polynomial)."""
    k = degree + 2
    return n * math.log(rss / n) + 2 * k + 2 * k * (k + 1) / (n - k - 1)


def _select_degree(
    t: FloatArray, y: FloatArray, max_degree: int, component: int
) -> DegreeSelection:
    """Score degrees 0 .. min(max_degree, n - 4) by AICc and keep the lowest."""
    n = t.shape[0]
    require_points(n, 4, "an automatic degree (AICc)", component)
    floor = n * (EXACT_RESIDUAL_RTOL * float(np.max(np.abs(y)))) ** 2
    floor = max(floor, np.finfo(np.float64).tiny)
    scores: dict[int, float] = {}
    for d in range(min(max_degree, n - 4) + 1):
        residual = y - Polynomial.fit(t, y, d)(t)
        scores[d] = _aicc(max(float(np.sum(residual**2)), floor), n, d)
    chosen = min(scores, key=scores.__getitem__)
    return DegreeSelection(criterion="AICc", scores=scores, chosen=chosen)


def _polynomial_report(
    j: int, polynomial: Polynomial, samples: Samples, selection: DegreeSelection | None
) -> ComponentFitReport:
    y = samples.position[:, j]
    return ComponentFitReport(
        component=j,
        method="polynomial",
        degree=int(polynomial.degree()),
        smoothing=None,
        noise_sigma=None,
        coefficients=tuple(float(c) for c in polynomial.coef),
        domain=(float(polynomial.domain[0]), float(polynomial.domain[1])),
        window=(float(polynomial.window[0]), float(polynomial.window[1])),
        knots=None,
        n_knots=None,
        time_range=(float(samples.t[0]), float(samples.t[-1])),
        selection=selection,
        **residual_quality(y, y - polynomial(samples.t)),
    )
