"""Fitting sampled trajectories with smooth functions (math.md section 9).

A fit turns :class:`~core.columnar.Samples` into a
:class:`~core.fitting.trajectory.FittedTrajectory`, which implements the
:class:`~core.trajectory.Trajectory` protocol.  Each of the three components
is fitted on its own.  Where things live:

- :mod:`~core.fitting.polynomial`: least-squares polynomials, the AICc degree choice.
- :mod:`~core.fitting.spline`: smoothing B-splines (``fit_spline``), their covariance.
- :mod:`~core.fitting.penalized_spline`: the penalised spline whose smoothing GCV chooses.
- :mod:`~core.fitting.noise`: the noise level of a component, and when data counts as exact.
- :mod:`~core.fitting.report`: what a fit reports (``FitReport``, one per component).
- :mod:`~core.fitting.trajectory`: ``FittedTrajectory``, the fit as a Trajectory.
- :mod:`~core.fitting.warnings`: the prose of the derivative and fit-quality warnings.
- :mod:`~core.fitting.arguments`: checks of the degree and sample-count arguments.

The names below are re-exported for convenience; new code imports from the submodules.
"""

from core.fitting.noise import estimate_noise
from core.fitting.polynomial import fit_polynomial
from core.fitting.report import ComponentFitReport, DegreeSelection, FitReport
from core.fitting.spline import fit_spline
from core.fitting.trajectory import FittedTrajectory
from core.fitting.warnings import NEEDED_ORDER, derivative_warnings, quality_warnings

__all__ = [
    "NEEDED_ORDER",
    "ComponentFitReport",
    "DegreeSelection",
    "FitReport",
    "FittedTrajectory",
    "derivative_warnings",
    "estimate_noise",
    "fit_polynomial",
    "fit_spline",
    "quality_warnings",
]
