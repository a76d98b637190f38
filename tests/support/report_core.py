"""The core's own answer to the report's example, for the tests that hold a service to it."""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.examples import (
    REPORT_MAV,
    REPORT_MOTHERSHIP,
    REPORT_SAMPLES,
    REPORT_TIME_START,
    REPORT_TIME_STOP,
)
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.result import AnalysisResult


def report_times(samples: int = REPORT_SAMPLES) -> np.ndarray:
    """Return ``samples`` evenly spaced times over the report's span (its example's grid)."""
    return np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, samples)


def core_report(samples: int = REPORT_SAMPLES) -> AnalysisResult:
    """Return ``analyze`` of the report's mothership and MAV on :func:`report_times`."""
    mothership, mav = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    return analyze(mothership, mav, report_times(samples))
