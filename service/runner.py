"""The one call every route makes: a validated request in, a core result out.

``run_analysis`` turns the request's lists into numpy arrays and trajectories
and calls :func:`core.analysis.analyze`; it does no maths of its own.
Figures and uploads reuse it, so it owns the mapping of core errors to
field-level problems (``mav.position[1]``, ``time``).
"""

from __future__ import annotations

import numpy as np

from core.analysis import analyze
from core.errors import ExpressionError, GridError, NoUsableSampleError
from core.examples import REPORT_SAMPLES, REPORT_TIME_START, REPORT_TIME_STOP
from core.expression_trajectory import compile_trajectory
from core.expressions import ExpressionLimits, check_parameters
from core.result import AnalysisResult
from core.trajectory import FloatArray, Trajectory
from service.problems import (
    INVALID_EXPRESSION,
    INVALID_TIME_GRID,
    NO_USABLE_SAMPLE,
    VALIDATION,
    ApiProblem,
    FieldError,
    expression_problem,
    summarize,
)
from service.schemas import AnalysisRequest, BodyInput, TimeRange, TimeValues
from service.settings import Settings

_BODY_FIELDS = {"mothership": "mothership", "mav_relative": "mav", "mav": "mav"}
"""Core body names (``DegenerateInterval.body``) -> request fields."""


def run_analysis(request: AnalysisRequest, settings: Settings) -> AnalysisResult:
    """Analyse one request.

    Parameters
    ----------
    request : AnalysisRequest
        Already validated against the schema.
    settings : Settings
        The app's limits; checked again here (the schema's come from the
        environment at import time and may differ for an app built in code).

    Raises
    ------
    ApiProblem
        422, naming the field: a limit exceeded, an invalid expression, an
        unusable time grid, or no usable sample.
    """
    check_limits(request, settings)
    try:
        check_parameters(request.parameters)
    except ExpressionError as exc:
        issue = FieldError("parameters", exc.message)
        raise ApiProblem(INVALID_EXPRESSION, summarize([issue]), [issue]) from exc
    limits = ExpressionLimits(max_length=settings.max_expression_length)
    mothership = _trajectory(request.mothership, "mothership", request, limits)
    mav = _trajectory(request.mav, "mav", request, limits)
    times = time_grid(request)
    try:
        return analyze(mothership, mav, times)
    except GridError as exc:
        issue = FieldError("time", str(exc))
        raise ApiProblem(INVALID_TIME_GRID, summarize([issue]), [issue]) from exc
    except NoUsableSampleError as exc:
        issues = [_reason_issue(reason) for reason in exc.reasons] or [
            FieldError("mothership.position", str(exc))
        ]
        raise ApiProblem(NO_USABLE_SAMPLE, str(exc), issues) from exc


def check_limits(request: AnalysisRequest, settings: Settings) -> None:
    """422 before any allocation when the request asks for more than ``settings`` allow."""
    issues: list[FieldError] = []
    grid = request.time
    if grid is None and REPORT_SAMPLES > settings.max_samples:
        issues.append(
            FieldError(
                "time",
                f"Left out, the grid has {REPORT_SAMPLES} samples; at most "
                f"{settings.max_samples} are allowed",
            )
        )
    if isinstance(grid, TimeRange) and grid.samples > settings.max_samples:
        issues.append(
            FieldError(
                "time.samples", f"At most {settings.max_samples} samples; got {grid.samples}"
            )
        )
    if isinstance(grid, TimeValues) and len(grid.values) > settings.max_samples:
        issues.append(
            FieldError(
                "time.values", f"At most {settings.max_samples} samples; got {len(grid.values)}"
            )
        )
    for name, body in (("mothership", request.mothership), ("mav", request.mav)):
        for index, text in enumerate(body.position):
            if len(text) > settings.max_expression_length:
                issues.append(
                    FieldError(
                        f"{name}.position[{index}]",
                        f"At most {settings.max_expression_length} characters; got {len(text)}",
                    )
                )
    if issues:
        raise ApiProblem(VALIDATION, summarize(issues), issues)


def time_grid(request: AnalysisRequest) -> FloatArray:
    """The request's times as a float64 array (the report's grid when left out)."""
    grid = request.time
    if grid is None:
        return np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, REPORT_SAMPLES)
    if isinstance(grid, TimeRange):
        return np.linspace(grid.start, grid.stop, grid.samples)
    return np.asarray(grid.values, dtype=np.float64)


def _trajectory(
    body: BodyInput, name: str, request: AnalysisRequest, limits: ExpressionLimits
) -> Trajectory:
    try:
        return compile_trajectory(body.position, request.parameters, limits=limits)
    except ExpressionError as exc:
        raise expression_problem(exc, f"{name}.position") from exc


def _reason_issue(reason: str) -> FieldError:
    body, _, what = reason.partition(": ")
    field = _BODY_FIELDS.get(body, "mothership")
    return FieldError(f"{field}.position", f"undefined: {what or reason}")
