"""Smoothing B-spline fits (math.md section 9).

:func:`fit_spline` is the entry point: automatic smoothing is the penalised
spline of :mod:`unsteady_frames.core.fitting.penalized_spline`, a given smoothing s is
FITPACK's (``scipy.interpolate.make_splrep``).  :func:`spline_local_basis`
gives the few basis functions nonzero at each time, for the covariance of
the derivatives.
"""

from __future__ import annotations

import math
import warnings
from typing import Literal

import numpy as np
from scipy.interpolate import BSpline, make_splrep

from unsteady_frames.core.errors import DataError
from unsteady_frames.core.fitting.arguments import (
    non_negative_int,
    require_fit_range,
    require_points,
)
from unsteady_frames.core.fitting.noise import EXACT_RESIDUAL_RTOL, estimate_noise
from unsteady_frames.core.fitting.penalized_spline import penalized_spline
from unsteady_frames.core.fitting.report import ComponentFitReport, FitReport, residual_quality
from unsteady_frames.core.fitting.trajectory import FittedTrajectory, Model
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.trajectory import FloatArray

_MAX_SPLINE_DEGREE = 5


class SplineModel:
    """A scipy BSpline behind the :class:`Model` interface.

    ``covariance`` (n_c, n_c) is that of ``spline.c``; None for exact data,
    or when it was not computed (``covariance_known`` False).
    """

    def __init__(
        self, spline: BSpline, covariance: FloatArray | None = None, *, known: bool = True
    ) -> None:
        self.spline = spline
        self.covariance = covariance  # None: exact data (no uncertainty), or unknown
        self.covariance_known = known

    def __call__(self, t: FloatArray) -> FloatArray:
        """Return the spline's values at ``t`` (N,)."""
        return np.asarray(self.spline(t), dtype=np.float64)

    def derivative(self, k: int) -> SplineModel:
        """Return its k-th derivative (without covariance)."""
        return SplineModel(self.spline.derivative(k))

    def derivative_covariance(self, t: FloatArray, order: int) -> FloatArray:
        """Covariance of (f, f', ..., f^(order)) at each t, shape (N, order + 1, order + 1).

        At t in knot interval l only the k + 1 basis functions l - k .. l are
        nonzero; the covariance is L C_l L^T with C_l the matching block of
        the coefficients' covariance and L their derivatives (:func:`spline_local_basis`).
        """
        t = np.asarray(t, dtype=np.float64)
        if self.covariance is None:
            return np.zeros((t.shape[0], order + 1, order + 1))
        k = self.spline.k
        first, local = spline_local_basis(self.spline.t, k, t, order)
        window = first[:, None] + np.arange(k + 1)
        blocks = self.covariance[window[:, :, None], window[:, None, :]]
        covariance: FloatArray = np.einsum("ikw,iwv,ilv->ikl", local, blocks, local)
        return covariance


def spline_local_basis(
    knots: FloatArray, k: int, t: FloatArray, order: int
) -> tuple[np.ndarray, FloatArray]:
    """Evaluate the nonzero B-spline basis functions at t and their derivatives.

    Returns
    -------
    first : ndarray of int, shape (N,)
        Index of the first of the k + 1 basis functions nonzero at t[i]
        (l - k for t in knot interval l; the end intervals extrapolate).
    local : ndarray, shape (N, order + 1, k + 1)
        ``local[i, m, w]`` = d^m B_(first[i] + w) / dt^m at t[i].

    The k + 1 indices l - k .. l are distinct modulo k + 1, so one spline
    whose coefficients are the "comb" c[j, a] = [j mod (k + 1) = a] gives
    every one of them at once, by public BSpline evaluation.
    """
    n_c = knots.shape[0] - k - 1
    interval = np.clip(np.searchsorted(knots, t, side="right") - 1, k, n_c - 1)
    first = interval - k
    comb = (np.arange(n_c)[:, None] % (k + 1) == np.arange(k + 1)[None, :]).astype(np.float64)
    spline = BSpline(knots, comb, k, extrapolate=True)
    residue = (first[:, None] + np.arange(k + 1)[None, :]) % (k + 1)  # (N, k + 1)
    local = np.zeros((t.shape[0], order + 1, k + 1))
    rows = np.arange(t.shape[0])[:, None]
    for m in range(min(order, k) + 1):
        values = spline(t) if m == 0 else spline.derivative(m)(t)  # (N, k + 1) by residue
        local[:, m, :] = values[rows, residue]
    return first, local


def fit_spline(
    samples: Samples,
    *,
    degree: int = 5,
    smoothing: float | Literal["auto"] = "auto",
) -> FittedTrajectory:
    """Smoothing B-spline per component.

    Automatic smoothing ("auto", the default): a penalised regression spline
    (O'Sullivan's, the smoothing spline on a bounded knot set) whose
    penalty is chosen by generalised cross-validation, see
    :func:`penalized_spline`.  Its cost is linear in the number of samples
    (at most ``MAX_SPLINE_INTERVALS`` knot intervals, a bounded search over
    the penalty).  Exact data (4th differences at rounding level) is
    interpolated instead (FITPACK, s = 0).  The default quintic has
    continuous derivatives up to the 4th, as the mothership needs.

    An explicit ``smoothing`` s is FITPACK's (``scipy.interpolate.make_splrep``):
    the smoothest spline whose sum of squared residuals is at most s.  Its
    covariance is approximated by the least-squares one at FITPACK's knots
    with sigma from :func:`estimate_noise` (an overestimate: FITPACK's
    smoothing only narrows it).  Warnings of FITPACK (an s it cannot meet)
    go to ``ComponentFitReport.notes``, not to the caller.

    Parameters
    ----------
    samples : Samples
        N samples; times in the data's time unit, positions in its length unit.
    degree : int
        Spline degree k, 1 to 5.
    smoothing : float >= 0 or "auto"
        s in length^2, the same for all components; 0 interpolates.

    Returns
    -------
    FittedTrajectory

    Raises
    ------
    DataError
        A degree outside 1 .. 5, a negative or non-finite smoothing, or
        fewer than degree + 1 samples.
        Positions or times out of a fit's range, or steps too small
        (:func:`~unsteady_frames.core.fitting.arguments.require_fit_range`).
    """
    degree = non_negative_int(degree, "degree")
    if not 1 <= degree <= _MAX_SPLINE_DEGREE:
        raise DataError(f"expected a spline degree from 1 to {_MAX_SPLINE_DEGREE}, got {degree}")
    if smoothing != "auto":
        if isinstance(smoothing, bool | str) or not math.isfinite(smoothing) or smoothing < 0:
            raise DataError(f"expected smoothing to be a number >= 0 or 'auto', got {smoothing!r}")
    require_fit_range(samples)
    models: list[Model] = []
    fits: list[ComponentFitReport] = []
    for j in range(3):
        require_points(samples.n, degree + 1, f"a spline of degree {degree}", j)
        y = samples.position[:, j]
        exact = estimate_noise(y) <= EXACT_RESIDUAL_RTOL * float(np.max(np.abs(y)))
        if smoothing == "auto" and not exact:
            fit = penalized_spline(samples.t, y, degree)
            models.append(SplineModel(fit.spline, fit.covariance))
            fits.append(
                _spline_report(
                    j,
                    fit.spline,
                    samples,
                    fit.rss,
                    fit.sigma,
                    (),
                    penalty=fit.penalty,
                    effective_parameters=fit.effective_parameters,
                )
            )
            continue
        s = 0.0 if smoothing == "auto" else float(smoothing)
        spline, notes = _smoothing_spline(samples.t, y, degree, s)
        covariance = None if exact else _least_squares_covariance(spline, samples.t, y)
        known = exact or covariance is not None
        models.append(SplineModel(spline, covariance, known=known))
        fits.append(_spline_report(j, spline, samples, s, None, notes))
    return FittedTrajectory(samples, models, FitReport(tuple(fits)))


MAX_DENSE_COEFFICIENTS = 1000
"""A spline of given smoothing with more coefficients has no covariance (it would be dense)."""


def _least_squares_covariance(spline: BSpline, t: FloatArray, y: FloatArray) -> FloatArray | None:
    """sigma^2 (B^T B)^+ at the spline's knots, sigma from :func:`estimate_noise`.

    None (unknown) beyond ``MAX_DENSE_COEFFICIENTS`` coefficients: a small
    given s on many rows puts a knot at nearly every sample.
    """
    if spline.c.shape[0] > MAX_DENSE_COEFFICIENTS:
        return None
    basis = BSpline.design_matrix(t, spline.t, spline.k)
    gram = np.asarray((basis.T @ basis).toarray())
    return np.asarray(estimate_noise(y) ** 2 * np.linalg.pinv(gram, hermitian=True))


def _smoothing_spline(
    t: FloatArray, y: FloatArray, degree: int, s: float
) -> tuple[BSpline, tuple[str, ...]]:
    """``make_splrep`` with its warnings turned into notes for the report."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        spline = make_splrep(t, y, k=degree, s=s)
    notes = tuple(" ".join(str(w.message).split()) for w in caught)
    return spline, notes


def _spline_report(
    j: int,
    spline: BSpline,
    samples: Samples,
    s: float,
    sigma: float | None,
    notes: tuple[str, ...],
    *,
    penalty: float | None = None,
    effective_parameters: float | None = None,
) -> ComponentFitReport:
    y = samples.position[:, j]
    knots = tuple(float(x) for x in spline.t)
    return ComponentFitReport(
        component=j,
        method="spline",
        degree=int(spline.k),
        smoothing=float(s),
        noise_sigma=sigma,
        coefficients=tuple(float(c) for c in spline.c),
        domain=None,
        window=None,
        knots=knots,
        n_knots=len(knots),
        time_range=(float(samples.t[0]), float(samples.t[-1])),
        notes=notes,
        penalty=penalty,
        effective_parameters=effective_parameters,
        **residual_quality(y, y - spline(samples.t)),
    )
