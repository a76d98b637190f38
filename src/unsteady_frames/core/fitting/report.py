"""What a fit reports: the fitted functions and how well they follow the data.

:class:`FitReport` holds one :class:`ComponentFitReport` per component; an
automatic polynomial degree adds its :class:`DegreeSelection`.  All are
frozen dataclasses with a JSON-ready ``to_dict``.

Components are numbered 1 to 3 in messages (like the columns x1, x2, x3 of a
file) and 0 to 2 in :attr:`ComponentFitReport.component` (like array indices).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from unsteady_frames.core.trajectory import FloatArray

Method = Literal["polynomial", "spline"]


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
class ComponentFitReport:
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
    components : tuple of ComponentFitReport
        One per component, in order 0, 1, 2.
    """

    components: tuple[ComponentFitReport, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: ``{"components": [ComponentFitReport.to_dict(), ...]}``."""
        return {"components": [c.to_dict() for c in self.components]}


def residual_quality(y: FloatArray, residual: FloatArray) -> dict[str, Any]:
    """Summarise one component's residuals: rms, max, R^2 and the number of points."""
    tss = float(np.sum((y - y.mean()) ** 2))
    rss = float(np.sum(residual**2))
    return {
        "rms_residual": math.sqrt(rss / y.shape[0]),
        "max_residual": float(np.max(np.abs(residual))),
        "r_squared": None if tss == 0.0 else 1.0 - rss / tss,
        "n_points": int(y.shape[0]),
    }
