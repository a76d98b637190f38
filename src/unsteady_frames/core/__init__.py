"""Unsteady Frames numeric core: kinematics through a moving Frenet-Serret frame.

Pure numpy, scipy and sympy; usable from a script::

    import numpy as np
    from unsteady_frames.core import analyze, compile_trajectory

    mothership = compile_trajectory(["t*cos(t)", "t*sin(2*t)", "t"])  # GS components
    mav_relative = compile_trajectory(["cos(t)", "sin(2*t)", "cos(2*t)"])  # along T, N, B
    result = analyze(mothership, mav_relative, np.linspace(0, 2 * np.pi, 100))
    result.series.data("mav.velocity.direct")  # (100, 3), GS components
    result.consistency.velocity.max_rel  # transport theorem vs direct differentiation

The mathematics is specified in the project's design notes (math.md).  Flight logs (PX4,
ArduPilot, ROS) are read by :mod:`unsteady_frames.core.logs` (docs/logs.md).
"""

from unsteady_frames.core.analysis import analyze, check_consistency, iter_analysis
from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.errors import (
    DataError,
    ExpressionError,
    GridError,
    NoUsableSampleError,
    UnsteadyFramesError,
)
from unsteady_frames.core.expressions.trajectory import ExpressionTrajectory, compile_trajectory
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.fitting.spline import fit_spline
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.samples import Samples, validate_samples
from unsteady_frames.core.trajectory import Trajectory
from unsteady_frames.core.uncertainty import propagate

__all__ = [
    "AnalysisResult",
    "DataError",
    "ExpressionError",
    "ExpressionTrajectory",
    "FittedTrajectory",
    "GridError",
    "NoUsableSampleError",
    "Samples",
    "Trajectory",
    "UnsteadyFramesError",
    "analyze",
    "check_consistency",
    "compile_trajectory",
    "fit_polynomial",
    "fit_spline",
    "iter_analysis",
    "propagate",
    "read_columnar",
    "validate_samples",
]
