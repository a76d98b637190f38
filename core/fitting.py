"""Fitting sampled trajectories with smooth functions (math.md section 9).

A fit turns :class:`~core.columnar.Samples` into a :class:`FittedTrajectory`,
which implements the :class:`~core.trajectory.Trajectory` protocol, so the
rest of the core differentiates it like an expression.  Each of the three
components is fitted on its own, either

- by a least-squares polynomial in a scaled variable
  (:func:`fit_polynomial`, ``numpy.polynomial.Polynomial.fit`` maps the data's
  time range onto [-1, 1]; raw-t fits of degree 7 are badly conditioned), or
- by a smoothing B-spline (:func:`fit_spline`: a penalised spline whose
  smoothing generalised cross-validation chooses, or FITPACK's
  ``scipy.interpolate.make_splrep`` for a given s).

Every fit is linear in the data, so it carries the covariance its noise
gives the derivatives (:meth:`FittedTrajectory.derivative_covariance`,
math.md section 12).

Derivatives are those of the fitted functions, exact to rounding; above the
fit's degree they are exactly zero.  :func:`derivative_warnings` says when
that starves a quantity of a derivative it needs (the mothership's R feeds
derivatives up to the 4th, the MAV's rbar up to the 2nd, math.md section 5).

Components are numbered 1 to 3 in messages (like the columns x1, x2, x3 of a
file) and 0 to 2 in :attr:`ComponentFit.component` (like array indices).
"""

from __future__ import annotations

import math
import operator
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol

import numpy as np
from numpy.polynomial import Polynomial
from numpy.polynomial.polynomial import polyvander
from scipy.interpolate import BSpline, make_splrep
from scipy.linalg import cho_factor, eigh, solve_triangular
from scipy.optimize import minimize_scalar
from threadpoolctl import threadpool_limits

from core.columnar import Samples
from core.errors import DataError
from core.trajectory import FloatArray

__all__ = [
    "NEEDED_ORDER",
    "ComponentFit",
    "DegreeSelection",
    "FitReport",
    "FittedTrajectory",
    "derivative_warnings",
    "quality_warnings",
    "estimate_noise",
    "fit_polynomial",
    "fit_spline",
]

Method = Literal["polynomial", "spline"]
DegreeSpec = int | Literal["auto"]

NEEDED_ORDER: dict[str, int] = {"mothership": 4, "mav": 2}
"""Highest derivative each body's trajectory must supply (math.md section 5)."""

COMPONENT_NAMES: dict[str, tuple[str, str, str]] = {
    "mothership": ("x", "y", "z"),
    "mav": ("T", "N", "B"),
}
"""How the components of each body are named in warnings."""

_CONSEQUENCES: dict[str, dict[int, tuple[str, ...]]] = {
    "mothership": {
        1: ("the speed", "the tangent"),
        2: ("the curvature", "the normal and binormal"),
        3: ("the torsion", "the angular velocity"),
        4: ("the angular acceleration",),
    },
    "mav": {1: ("the relative velocity",), 2: ("the relative acceleration",)},
}
"""What each derivative of a body's trajectory feeds, for the warnings."""

EXTRAPOLATION_RTOL = 1e-9
"""A time counts as inside the data's range if within this fraction of the range's length."""

EXACT_RESIDUAL_RTOL = 1e-13
"""Residuals below this fraction of max |y| count as exact in the AICc (see fit_polynomial)."""

_NOISE_DIFFERENCE_ORDER = 4
_MAX_SPLINE_DEGREE = 5


# ----------------------------------------------------------------------------
# the report


@dataclass(frozen=True)
class DegreeSelection:
    """How an automatic polynomial degree was chosen.

    Attributes
    ----------
    criterion : str
        ``"AICc"``.
    scores : dict of int to float
        The criterion's value for every candidate degree; lower is better.
    chosen : int
        The degree with the lowest score.
    """

    criterion: str
    scores: dict[int, float]
    chosen: int

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form; the score keys become strings, as JSON requires."""
        return {
            "criterion": self.criterion,
            "scores": {str(d): s for d, s in self.scores.items()},
            "chosen": self.chosen,
        }


@dataclass(frozen=True)
class ComponentFit:
    """What was fitted to one component and how well it fits.

    To rebuild the fitted function: for a polynomial,
    ``numpy.polynomial.Polynomial(coefficients, domain=domain, window=window)``
    (coefficients in the scaled variable, lowest order first; ``.convert()``
    gives them in raw t); for a spline,
    ``scipy.interpolate.BSpline(knots, coefficients, degree)``.

    Attributes
    ----------
    component : int
        0, 1 or 2.
    method : {"polynomial", "spline"}
    degree : int
        Polynomial degree, or the spline's degree k.
    smoothing : float or None
        The spline's smoothing factor s (sum of squared residuals allowed, in
        length^2; for an automatic spline the sum it leaves); None for a
        polynomial.
    noise_sigma : float or None
        Automatic spline: the noise level its GCV fit implies,
        sqrt(RSS / (n - effective_parameters)) (length); None otherwise.
    coefficients : tuple of float
        Polynomial coefficients in the window variable, or B-spline coefficients.
    domain, window : tuple of float, or None
        The polynomial's map from t (domain, time) to its variable (window);
        None for a spline.
    knots : tuple of float, or None
        The spline's full knot vector (time); None for a polynomial.
    n_knots : int or None
        ``len(knots)``; None for a polynomial.
    rms_residual, max_residual : float
        Root mean square and largest absolute residual y - fit(t), length.
    r_squared : float or None
        1 - RSS / TSS; None when the data is constant (TSS = 0).
    n_points : int
        Number of samples fitted.
    time_range : tuple of float
        (t_min, t_max) of the samples.
    selection : DegreeSelection or None
        For an automatic degree, the scores of all candidates.
    notes : tuple of str
        What the fitting routine warned about (FITPACK not meeting s, say).
    penalty : float or None
        Automatic spline: lambda, the weight of the roughness penalty chosen
        by GCV (time^(2m), m = 3 for a quintic); None otherwise.
    effective_parameters : float or None
        Automatic spline: the trace of its hat matrix, the number of
        parameters the data effectively pays for; None otherwise.
    """

    component: int
    method: Method
    degree: int
    smoothing: float | None
    noise_sigma: float | None
    coefficients: tuple[float, ...]
    domain: tuple[float, float] | None
    window: tuple[float, float] | None
    knots: tuple[float, ...] | None
    n_knots: int | None
    rms_residual: float
    max_residual: float
    r_squared: float | None
    n_points: int
    time_range: tuple[float, float]
    selection: DegreeSelection | None = None
    notes: tuple[str, ...] = ()
    penalty: float | None = None
    effective_parameters: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (lists for tuples, plain floats and ints, None as null)."""
        return {
            "component": self.component,
            "method": self.method,
            "degree": self.degree,
            "smoothing": self.smoothing,
            "noise_sigma": self.noise_sigma,
            "coefficients": list(self.coefficients),
            "domain": None if self.domain is None else list(self.domain),
            "window": None if self.window is None else list(self.window),
            "knots": None if self.knots is None else list(self.knots),
            "n_knots": self.n_knots,
            "rms_residual": self.rms_residual,
            "max_residual": self.max_residual,
            "r_squared": self.r_squared,
            "n_points": self.n_points,
            "time_range": list(self.time_range),
            "selection": None if self.selection is None else self.selection.to_dict(),
            "notes": list(self.notes),
            "penalty": self.penalty,
            "effective_parameters": self.effective_parameters,
        }


@dataclass(frozen=True)
class FitReport:
    """The fits of the three components.

    Attributes
    ----------
    components : tuple of ComponentFit
        One per component, in order 0, 1, 2.
    """

    components: tuple[ComponentFit, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: ``{"components": [ComponentFit.to_dict(), ...]}``."""
        return {"components": [c.to_dict() for c in self.components]}


# ----------------------------------------------------------------------------
# the fitted trajectory


class _Model(Protocol):
    """A fitted scalar function of time, with the covariance of its derivatives."""

    def __call__(self, t: FloatArray) -> FloatArray: ...

    def derivative(self, k: int) -> _Model: ...

    def derivative_covariance(self, t: FloatArray, order: int) -> FloatArray: ...


class _PolynomialModel:
    """A numpy Polynomial behind the :class:`_Model` interface.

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
        return np.einsum("ikp,pq,ilq->ikl", rows, self.covariance, rows)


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


class _SplineModel:
    """A scipy BSpline behind the :class:`_Model` interface.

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
        return np.asarray(self.spline(t), dtype=np.float64)

    def derivative(self, k: int) -> _SplineModel:
        return _SplineModel(self.spline.derivative(k))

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
        return np.einsum("ikw,iwv,ilv->ikl", local, blocks, local)


def spline_local_basis(
    knots: FloatArray, k: int, t: FloatArray, order: int
) -> tuple[np.ndarray, FloatArray]:
    """The nonzero B-spline basis functions at t and their derivatives.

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


class FittedTrajectory:
    """A trajectory fitted to samples; implements :class:`~core.trajectory.Trajectory`.

    Built by :func:`fit_polynomial` and :func:`fit_spline`, not by hand.

    Attributes
    ----------
    time_range : tuple of float
        (t_min, t_max) of the samples, time.  Evaluating outside it
        extrapolates; :meth:`extrapolated` says where.
    report : FitReport
        What was fitted and how well.
    samples : Samples
        The data that was fitted.
    residuals : ndarray, shape (N, 3)
        ``samples.position - fit(samples.t)``, length, per component.
    """

    time_range: tuple[float, float] | None

    def __init__(self, samples: Samples, models: Sequence[_Model], report: FitReport) -> None:
        self.samples = samples
        self.report = report
        self.time_range = (float(samples.t[0]), float(samples.t[-1]))
        # _derivatives[j][k] is the k-th derivative of component j, k = 0 .. degree; built
        # once here so that evaluating never mutates the object (safe to share across threads).
        self._derivatives = tuple(
            tuple([model] + [model.derivative(k) for k in range(1, fit.degree + 1)])
            for model, fit in zip(models, report.components, strict=True)
        )
        self._models = tuple(models)
        fitted = np.column_stack([derivatives[0](samples.t) for derivatives in self._derivatives])
        self.residuals: FloatArray = samples.position - fitted
        self.residuals.flags.writeable = False

    def __repr__(self) -> str:
        methods = ", ".join(f"{c.method} {c.degree}" for c in self.report.components)
        return f"FittedTrajectory({methods}; time_range={self.time_range})"

    def derivatives(self, t: FloatArray, order: int) -> FloatArray:
        """Position and its time derivatives, exact for the fitted functions.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Times, in the data's time unit.  Times outside ``time_range``
            extrapolate the fit (see :meth:`extrapolated`).
        order : int
            Highest derivative wanted, >= 0 (the core asks for up to 4).

        Returns
        -------
        ndarray, shape (order + 1, N, 3)
            ``out[k]`` is d^k X / dt^k in length/time^k.  Derivatives above a
            component's degree are exactly zero.
        """
        order = operator.index(order)
        if order < 0:
            raise ValueError(f"expected a derivative order >= 0, got {order}")
        t = np.asarray(t, dtype=np.float64)
        if t.ndim != 1:
            raise ValueError(f"expected t of shape (N,), got shape {t.shape}")
        out = np.zeros((order + 1, t.shape[0], 3))
        for j, derivatives in enumerate(self._derivatives):
            for k, model in enumerate(derivatives[: order + 1]):
                out[k, :, j] = model(t)
        return out

    @property
    def covariance_known(self) -> bool:
        """False when a component's covariance was not computed (see ``MAX_DENSE_COEFFICIENTS``)."""
        return all(getattr(m, "covariance_known", True) for m in self._models)

    def derivative_covariance(self, t: FloatArray, order: int) -> FloatArray:
        """Covariance of the fitted derivatives caused by the data's noise.

        The fit is linear in the data, so the coefficients have a covariance
        (least squares for a polynomial, the penalised spline's posterior for
        a spline; :class:`ComponentFit` ``noise_sigma`` scales it) and each
        derivative is a linear function of them.  Components are fitted
        independently, so they are uncorrelated.

        Parameters
        ----------
        t : ndarray, shape (N,)
        order : int
            Highest derivative, >= 0.

        Returns
        -------
        ndarray, shape (N, 3, order + 1, order + 1)
            ``out[i, j, k, m]`` = Cov(d^k X_j/dt^k, d^m X_j/dt^m) at t[i],
            length^2/time^(k + m).
        """
        order = operator.index(order)
        t = np.asarray(t, dtype=np.float64)
        return np.stack([m.derivative_covariance(t, order) for m in self._models], axis=1)

    def extrapolated(self, t: FloatArray) -> np.ndarray:
        """Which times lie outside the data's time range.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Times, in the data's time unit.

        Returns
        -------
        ndarray of bool, shape (N,)
            True where t is below t_min or above t_max by more than
            ``EXTRAPOLATION_RTOL * (t_max - t_min)``.
        """
        assert self.time_range is not None
        lo, hi = self.time_range
        tol = EXTRAPOLATION_RTOL * (hi - lo)
        t = np.asarray(t, dtype=np.float64)
        return np.asarray((t < lo - tol) | (t > hi + tol))


def _quality(y: FloatArray, residual: FloatArray) -> dict[str, Any]:
    """rms and max residual and R^2 of one component."""
    tss = float(np.sum((y - y.mean()) ** 2))
    rss = float(np.sum(residual**2))
    return {
        "rms_residual": math.sqrt(rss / y.shape[0]),
        "max_residual": float(np.max(np.abs(residual))),
        "r_squared": None if tss == 0.0 else 1.0 - rss / tss,
        "n_points": int(y.shape[0]),
    }


# ----------------------------------------------------------------------------
# polynomials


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

    Raises
    ------
    DataError
        A degree that is not an integer >= 0, fewer than degree + 1 samples
        ("component 2 needs at least 8 points for degree 7, got 5"), or fewer
        than 4 samples for "auto".
    """
    specs = _degree_specs(degree)
    max_degree = _non_negative_int(max_degree, "max_degree")
    # Small least-squares problems: one BLAS thread (threads only contend, see penalized_spline).
    with threadpool_limits(limits=1, user_api="blas"):
        return _fit_polynomial(samples, specs, max_degree)


def _fit_polynomial(samples: Samples, specs: list[DegreeSpec], max_degree: int) -> FittedTrajectory:
    models: list[_Model] = []
    fits: list[ComponentFit] = []
    for j, spec in enumerate(specs):
        y = samples.position[:, j]
        selection = None
        if spec == "auto":
            selection = _select_degree(samples.t, y, max_degree, j)
            d = selection.chosen
        else:
            d = spec
            _require_points(samples.n, d + 1, f"degree {d}", j)
        polynomial = Polynomial.fit(samples.t, y, d)
        band_degree = d
        if spec == "auto":
            band_degree = min(d + BAND_EXTRA_DEGREES, max_degree, samples.n - 2)
        covariance = _polynomial_covariance(polynomial, samples.t, y, max(d, band_degree))
        models.append(_PolynomialModel(polynomial, covariance))
        fits.append(_polynomial_report(j, polynomial, samples, selection))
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
    return [s if s == "auto" else _non_negative_int(s, "degree (or 'auto')") for s in specs]


def _non_negative_int(value: Any, name: str) -> int:
    """``value`` as an int >= 0, or a DataError."""
    expected = f"expected {name} to be an integer >= 0"
    if isinstance(value, bool | float | str):
        raise DataError(f"{expected}, got {value!r}")
    try:
        number = operator.index(value)
    except TypeError:
        raise DataError(f"{expected}, got {value!r}") from None
    if number < 0:
        raise DataError(f"{expected}, got {number}")
    return number


def _require_points(n: int, needed: int, what: str, component: int) -> None:
    if n < needed:
        raise DataError(
            f"component {component + 1} needs at least {needed} points for {what}, got {n}",
            component=component,
        )


def _aicc(rss: float, n: int, degree: int) -> float:
    """The corrected AIC of a least-squares polynomial fit (formula in fit_polynomial)."""
    k = degree + 2
    return n * math.log(rss / n) + 2 * k + 2 * k * (k + 1) / (n - k - 1)


def _select_degree(
    t: FloatArray, y: FloatArray, max_degree: int, component: int
) -> DegreeSelection:
    """Score degrees 0 .. min(max_degree, n - 4) by AICc and keep the lowest."""
    n = t.shape[0]
    _require_points(n, 4, "an automatic degree (AICc)", component)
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
) -> ComponentFit:
    y = samples.position[:, j]
    return ComponentFit(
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
        **_quality(y, y - polynomial(samples.t)),
    )


# ----------------------------------------------------------------------------
# splines


def estimate_noise(y: FloatArray, order: int = _NOISE_DIFFERENCE_ORDER) -> float:
    """Standard deviation of white noise on smooth data, from differences.

    The m-th differences of independent noise of variance sigma^2 have
    variance C(2m, m) sigma^2, while those of a smooth signal sampled at
    step h shrink like h^m; so

        sigma^2 ~ mean((Delta^m y)^2) / C(2m, m),   m = 4 (70 = C(8, 4)).

    The signal's part makes this an overestimate when the sampling is coarse
    for the signal's wiggles.  m drops to N - 1 for fewer than 5 samples.

    Parameters
    ----------
    y : ndarray, shape (N,)
        Samples of one component, in time order, N >= 2.
    order : int
        The difference order m.

    Returns
    -------
    float
        sigma, in the unit of y.
    """
    m = max(1, min(order, y.shape[0] - 1))
    differences = np.diff(y, m)
    return math.sqrt(float(np.mean(differences**2)) / math.comb(2 * m, m))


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
    go to ``ComponentFit.notes``, not to the caller.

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
    """
    degree = _non_negative_int(degree, "degree")
    if not 1 <= degree <= _MAX_SPLINE_DEGREE:
        raise DataError(f"expected a spline degree from 1 to {_MAX_SPLINE_DEGREE}, got {degree}")
    if smoothing != "auto":
        if isinstance(smoothing, bool | str) or not math.isfinite(smoothing) or smoothing < 0:
            raise DataError(f"expected smoothing to be a number >= 0 or 'auto', got {smoothing!r}")
    models: list[_Model] = []
    fits: list[ComponentFit] = []
    for j in range(3):
        _require_points(samples.n, degree + 1, f"a spline of degree {degree}", j)
        y = samples.position[:, j]
        exact = estimate_noise(y) <= EXACT_RESIDUAL_RTOL * float(np.max(np.abs(y)))
        if smoothing == "auto" and not exact:
            fit = penalized_spline(samples.t, y, degree)
            models.append(_SplineModel(fit.spline, fit.covariance))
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
        models.append(_SplineModel(spline, covariance, known=known))
        fits.append(_spline_report(j, spline, samples, s, None, notes))
    return FittedTrajectory(samples, models, FitReport(tuple(fits)))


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
    """The derivative a degree-k spline's roughness penalty integrates: the k-th.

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
    """The spline minimising RSS + lambda integral (s^(m))^2, lambda by (modified) GCV.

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
        return n * rss / max(n - GCV_GAMMA * edf, 1e-12) ** 2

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
) -> ComponentFit:
    y = samples.position[:, j]
    knots = tuple(float(x) for x in spline.t)
    return ComponentFit(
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
        **_quality(y, y - spline(samples.t)),
    )


# ----------------------------------------------------------------------------
# warnings


def derivative_warnings(
    report: FitReport,
    needed_order: int,
    body: str,
    *,
    component_names: Sequence[str] | None = None,
) -> list[str]:
    """Flag fits whose degree is too low for the derivatives they must supply.

    A polynomial of degree d < needed_order has identically zero derivatives
    above d (not flagged when ``"auto"`` chose d and the fit reproduces the
    data to rounding: such data has no higher derivatives); a spline of
    degree k <= needed_order has a piecewise-constant k-th derivative (it
    jumps at the knots) and zero ones above.

    Parameters
    ----------
    report : FitReport
    needed_order : int
        Highest derivative the body's trajectory feeds: ``NEEDED_ORDER[body]``
        (4 for the mothership R, 2 for the MAV rbar).
    body : str
        Named in the messages; ``"mothership"`` and ``"mav"`` also choose the
        component names (x, y, z and T, N, B) and the consequences named.
    component_names : sequence of 3 str, optional
        Overrides the component names.

    Returns
    -------
    list of str
        One message per deficient component, e.g. "mothership component x:
        polynomial degree 3 makes the 4th derivative identically zero; the
        angular acceleration will miss it".
    """
    names = component_names or COMPONENT_NAMES.get(body, ("1", "2", "3"))
    feeds = _CONSEQUENCES.get(body, {})
    messages = []
    for fit in report.components:
        if _exact_automatic_polynomial(fit):
            continue
        zero = list(range(fit.degree + 1, needed_order + 1))
        parts = []
        if fit.method == "spline" and fit.degree <= needed_order:
            parts.append(
                (
                    f"the {_orders([fit.degree])} piecewise constant (it jumps at the knots)",
                    f"{_named([fit.degree], feeds)} will jump at the knots",
                )
            )
        if zero:
            pronoun = "it" if len(zero) == 1 else "them"
            parts.append(
                (
                    f"the {_orders(zero)} identically zero",
                    f"{_named(zero, feeds)} will miss {pronoun}",
                )
            )
        if parts:
            effects = " and ".join(effect for effect, _ in parts)
            consequences = "; ".join(consequence for _, consequence in parts)
            messages.append(
                f"{body} component {names[fit.component]}: {fit.method} degree {fit.degree} "
                f"makes {effects}; {consequences}"
            )
    return messages


EXACT_R_SQUARED = 1.0 - 1e-12
"""An automatic polynomial fit this good (or of constant data) is the data's own law."""


POOR_FIT_R_SQUARED = 0.9
"""Below this R^2 a fit explains too little of its data to be trusted silently."""


def quality_warnings(
    report: FitReport, body: str, *, component_names: Sequence[str] | None = None
) -> list[str]:
    """Flag fits that do not follow their data: R^2 below ``POOR_FIT_R_SQUARED``.

    The report's own choice, a quadratic for rbar_B = cos 2t, has R^2 = 0.08:
    its kinematics would describe the fit, not the vehicle.

    Returns
    -------
    list of str
        One message per poor component, e.g. "mav component B: the polynomial
        of degree 2 explains 8% of the data's variance (R^2 = 0.076, residual
        rms 0.687); raise the degree or use "auto"".
    """
    names = component_names or COMPONENT_NAMES.get(body, ("1", "2", "3"))
    messages = []
    for fit in report.components:
        if fit.r_squared is None or fit.r_squared >= POOR_FIT_R_SQUARED:
            continue
        what = f"polynomial of degree {fit.degree}" if fit.method == "polynomial" else "spline"
        messages.append(
            f"{body} component {names[fit.component]}: the {what} explains "
            f"{max(fit.r_squared, 0.0):.0%} of the data's variance (R^2 = {fit.r_squared:.3g}, "
            f'residual rms {fit.rms_residual:.3g}); raise the degree or use "auto"'
        )
    return messages


def _exact_automatic_polynomial(fit: ComponentFit) -> bool:
    """True for a degree chosen by AICc that reproduces the data to rounding.

    Such a component (``z = t`` sampled without noise, a constant) really has
    zero higher derivatives, so a low degree is no reason for a warning.
    """
    exact = fit.r_squared is None or fit.r_squared >= EXACT_R_SQUARED
    return fit.method == "polynomial" and fit.selection is not None and exact


def _ordinal(k: int) -> str:
    return f"{k}{ {1: 'st', 2: 'nd', 3: 'rd'}.get(k if k < 20 else k % 10, 'th') }"


def _orders(ks: list[int]) -> str:
    """'4th derivative', '3rd and 4th derivatives', '2nd to 4th derivatives'."""
    if len(ks) == 1:
        return f"{_ordinal(ks[0])} derivative"
    if len(ks) == 2:
        return f"{_ordinal(ks[0])} and {_ordinal(ks[1])} derivatives"
    return f"{_ordinal(ks[0])} to {_ordinal(ks[-1])} derivatives"


def _named(ks: list[int], feeds: dict[int, tuple[str, ...]]) -> str:
    """What the derivatives ks feed: 'the torsion, the angular velocity and ...'."""
    named = [name for k in ks for name in feeds.get(k, ())]
    if not named:
        return f"everything built from the {_orders(ks)}"
    return named[0] if len(named) == 1 else ", ".join(named[:-1]) + " and " + named[-1]
