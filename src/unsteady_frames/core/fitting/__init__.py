"""Fitting sampled trajectories with smooth functions (math.md section 9).

A fit turns :class:`~unsteady_frames.core.samples.Samples` into a
:class:`~unsteady_frames.core.fitting.trajectory.FittedTrajectory`, which implements the
:class:`~unsteady_frames.core.trajectory.Trajectory` protocol.  Each of the three components
is fitted on its own.  Where things live:

- :mod:`~unsteady_frames.core.fitting.polynomial`: least-squares polynomials, the AICc degree
  choice.
- :mod:`~unsteady_frames.core.fitting.spline`: smoothing B-splines (``fit_spline``), their
  covariance.
- :mod:`~unsteady_frames.core.fitting.penalized_spline`: the penalised spline whose smoothing GCV
  chooses.
- :mod:`~unsteady_frames.core.fitting.noise`: the noise level of a component, and when data counts
  as exact.
- :mod:`~unsteady_frames.core.fitting.report`: what a fit reports (``FitReport``, one per
  component).
- :mod:`~unsteady_frames.core.fitting.trajectory`: ``FittedTrajectory``, the fit as a Trajectory.
- :mod:`~unsteady_frames.core.fitting.warnings`: the prose of the derivative and fit-quality
  warnings.
- :mod:`~unsteady_frames.core.fitting.arguments`: checks of the degree and sample-count arguments.
- :mod:`~unsteady_frames.core.fitting.bands`: the 1-sigma bands of a fit's derivatives, and the
  warnings where they are wide.

The names below are re-exported for convenience; new code imports from the submodules.
"""

from unsteady_frames.core.fitting.noise import estimate_noise
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.fitting.report import ComponentFitReport, DegreeSelection, FitReport
from unsteady_frames.core.fitting.spline import fit_spline
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.fitting.warnings import (
    NEEDED_ORDER,
    derivative_warnings,
    quality_warnings,
)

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
