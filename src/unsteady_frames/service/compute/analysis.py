"""The one call every route makes: a validated request in, a core result out.

``run_analysis`` turns the request's lists into numpy arrays and trajectories
(compiled expressions, or fits of sampled data) and calls
:func:`unsteady_frames.core.analysis.analyze`; it does no maths of its own.  Figures and
uploads reuse it, so it names the request field each core error concerns
(``mav.position[1]``, ``mav.samples.t[9]``, ``mav_file``, ``time``); the problem
type is the table's (:mod:`unsteady_frames.service.errors.table`).

Rules for data input (documented in the schema and the README):

- **Time grid left out**: the data's own times, the MAV's when the MAV is
  given as samples, else the mothership's; the report's grid when neither is.
- **Outside the data's time range**: not rejected.  The fit is extrapolated,
  and the core flags each run of such samples in ``consistency.degenerate``
  (reason ``extrapolated``) with a warning.
- **Degree too low** for the derivatives a body feeds (the mothership's 4th,
  the MAV's 2nd): a warning per component in ``consistency.warnings``.
- **Uncertain derivatives**: a warning when a fitted derivative's 1-sigma
  band is wider than 10 % of its magnitude over more than a tenth of the grid
  (:func:`unsteady_frames.core.fitting.bands.band_warnings`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.errors import (
    DataError,
    ExpressionError,
    FrameError,
    GridError,
    NoUsableSampleError,
)
from unsteady_frames.core.examples import REPORT_SAMPLES, REPORT_TIME_START, REPORT_TIME_STOP
from unsteady_frames.core.expressions.grammar import ExpressionLimits
from unsteady_frames.core.expressions.parameters import check_parameters
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.fitting.spline import fit_spline
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.frames import FrameSpec, FrenetSpec
from unsteady_frames.core.names import Body, Flag
from unsteady_frames.core.pipeline import MAV_RELATIVE_ORDER, MOTHERSHIP_ORDER
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.trajectory import FloatArray, Trajectory
from unsteady_frames.core.uncertainty import propagate
from unsteady_frames.service.errors.problem import ApiProblem, FieldError
from unsteady_frames.service.errors.table import core_problem, expression_issue
from unsteady_frames.service.inputs.frames import ATTITUDE_FILE, frame_spec
from unsteady_frames.service.inputs.limit_checks import check_limits
from unsteady_frames.service.inputs.log_parts import describe
from unsteady_frames.service.ops.limits import MAX_UNCERTAINTY_SAMPLES
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.bodies import BodyInput
from unsteady_frames.service.schemas.fit_options import FitOptions
from unsteady_frames.service.schemas.frames import AttitudeFrameInput
from unsteady_frames.service.schemas.requests import AnalysisRequest
from unsteady_frames.service.schemas.time_grid import TimeRange

_BODY_FIELDS: dict[Body, str] = {"mothership": "mothership", "mav_relative": "mav", "mav": "mav"}
"""Core body names (``FlaggedInterval.body``) -> request fields."""

BODIES = ("mothership", "mav")
"""The request's bodies, in request (and response) order."""

DERIVATIVE_ORDERS = {"mothership": MOTHERSHIP_ORDER, "mav": MAV_RELATIVE_ORDER}
"""Highest derivative compiled for each body's expressions: what the analysis consumes
(the MAV's 4th derivative is never used)."""


@dataclass(frozen=True)
class RunResult(AnalysisResult):
    """An :class:`~unsteady_frames.core.result.AnalysisResult` and the fits it was made from.

    It is an AnalysisResult (every figure and encoder takes it as one), with
    the fit's derivative warnings already in ``consistency.warnings``.

    Attributes
    ----------
    fits : mapping of str to FittedTrajectory
        The trajectory fitted to each body given as samples, keyed
        ``"mothership"`` and ``"mav"`` (only those, in that order); empty
        when both are expressions.  Each carries its ``samples``,
        ``residuals`` (N, 3) and ``report``.  Components: GS x, y, z for the
        mothership, along the mothership's T, N, B for the MAV.
    uncertainty : AnalysisResult or None
        The 1-sigma of every series (:func:`unsteady_frames.core.uncertainty.propagate`),
        when the request's ``include`` names ``uncertainty``; else None.
    logs : mapping of str to mapping
        For each fitted body read from an uploaded flight log, its origin and conventions
        (the ``fit`` report's ``log``: format, topic, axes, origin); ``"attitude"`` for an
        attitude frame read from one (``consistency.frame.attitude.log``).
    """

    fits: Mapping[str, FittedTrajectory] = field(default_factory=dict)
    uncertainty: AnalysisResult | None = None
    logs: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)


def run_analysis(
    request: AnalysisRequest, settings: Settings, *, bands_if_fitted: bool = False
) -> RunResult:
    """Analyse one request.

    Parameters
    ----------
    request : AnalysisRequest
        Already validated against the schema.
    settings : Settings
        The app's limits; checked again here (the schema's come from the
        environment at import time and may differ for an app built in code).
    bands_if_fitted : bool
        Compute ``uncertainty`` when a body is fitted even if ``include``
        does not name it (the figures draw it), on grids of at most
        ``MAX_UNCERTAINTY_SAMPLES``.

    Returns
    -------
    RunResult
        The core's result with ``fits`` for the bodies given as samples.

    Raises
    ------
    ApiProblem
        422, naming the field: a limit exceeded, an invalid expression,
        invalid or unfittable data, an unusable time grid, or no usable sample.
    """
    check_limits(request, settings)
    try:
        check_parameters(request.parameters)
    except ExpressionError as exc:
        raise core_problem(exc, [FieldError("parameters", exc.message)]) from exc
    fits = fit_bodies(request, settings)
    limits = ExpressionLimits(max_length=settings.max_expression_length)
    mothership: Trajectory = (
        fits["mothership"]
        if "mothership" in fits
        else _trajectory(request.mothership, "mothership", request, limits)
    )
    mav: Trajectory = (
        fits["mav"] if "mav" in fits else _trajectory(request.mav, "mav", request, limits)
    )
    times = time_grid(request, fits)
    frame = frame_of(request, settings)
    try:
        result = analyze(mothership, mav, times, frame=frame)
    except GridError as exc:
        raise core_problem(exc, [FieldError("time", str(exc))]) from exc
    except NoUsableSampleError as exc:
        raise _no_usable_problem(exc, request) from exc
    except FrameError as exc:  # an initial normal along the track, an integration over budget
        raise core_problem(exc, [FieldError(exc.field or "frame", exc.message)]) from exc
    run = _with_fits(result, fits, _logs(request, fits))
    bands_for_figure = bands_if_fitted and fits and times.size <= MAX_UNCERTAINTY_SAMPLES
    if "uncertainty" in (request.include or ()) or bands_for_figure:
        bands = propagate(mothership, mav, run, frame=frame)
        run = dataclasses.replace(run, uncertainty=bands)
    return run


def frame_of(request: AnalysisRequest, settings: Settings) -> FrameSpec | None:
    """Return the core's spec of the request's ``frame``; None for Frenet (today's analysis).

    Raises
    ------
    ApiProblem
        422 ``invalid-frame`` naming the option (``frame.up``); ``invalid-data``
        naming the attitude samples' entry (``frame.quaternions.q[3]``) or the
        uploaded ``attitude_file`` with the line and column.
    """
    if request.frame is None:
        return None
    try:
        spec = frame_spec(
            request.frame, max_bytes=settings.max_upload_bytes, max_rows=settings.max_data_rows
        )
    except FrameError as exc:
        raise core_problem(exc, [FieldError(exc.field or "frame", exc.message)]) from exc
    except DataError as exc:
        uploaded = isinstance(request.frame, AttitudeFrameInput) and request.frame.file
        if uploaded:
            issue = FieldError(ATTITUDE_FILE, exc.message, exc.column, exc.line)
        else:
            issue = FieldError(exc.entry or "frame", exc.message)
        raise core_problem(exc, [issue]) from exc
    return None if isinstance(spec, FrenetSpec) else spec


def fit_bodies(request: AnalysisRequest, settings: Settings) -> dict[str, FittedTrajectory]:
    """Fit every body given as samples, without analysing.

    For callers that need the fits alone (a figure of the data and its
    fit); :func:`run_analysis` calls it too.

    Returns
    -------
    dict of str to FittedTrajectory
        Keyed ``"mothership"``, ``"mav"`` (only the bodies given as samples).

    Raises
    ------
    ApiProblem
        422 ``invalid-data`` naming the entry (``mav.samples.t[9]``) or the
        uploaded file (``mav_file``, with the column of the component that
        has too few points for its degree).
    """
    fits = {}
    for name in BODIES:
        body: BodyInput = getattr(request, name)
        if body.samples is not None:
            fits[name] = _fit(body, name, settings)
    return fits


def _fit(body: BodyInput, name: str, settings: Settings) -> FittedTrajectory:
    assert body.samples is not None
    source = body.samples.source
    where = source or f"{name}.samples"
    try:
        samples = body.samples.to_samples(settings.max_data_rows)
    except DataError as exc:
        field_name = f"{where}.{exc.entry}" if exc.entry and source is None else where
        issue = FieldError(field_name, exc.message, exc.column, exc.line)
        raise core_problem(exc, [issue]) from exc
    options = body.fit or FitOptions()
    try:
        if options.method == "spline":
            return fit_spline(samples, degree=options.spline_degree, smoothing=options.smoothing)
        return fit_polynomial(samples, options.degree, max_degree=options.max_degree)
    except DataError as exc:
        # In a file, component j (0-based) is column j + 2: the time is column 1.
        column = None
        if exc.component is not None and source is not None:
            column = exc.component + 2
        raise core_problem(exc, [FieldError(where, exc.message, column)]) from exc


def _logs(
    request: AnalysisRequest, fits: Mapping[str, FittedTrajectory]
) -> dict[str, Mapping[str, Any]]:
    """Return the flight-log description of each body (and attitude) read from a log."""
    logs = {}
    for name in fits:
        samples = getattr(request, name).samples
        if samples is not None and samples.log is not None:
            logs[name] = samples.log
    if isinstance(request.frame, AttitudeFrameInput) and request.frame.log is not None:
        logs["attitude"] = describe(request.frame.log)
    return logs


def _with_fits(
    result: AnalysisResult,
    fits: Mapping[str, FittedTrajectory],
    logs: Mapping[str, Mapping[str, Any]] | None = None,
) -> RunResult:
    """Attach ``fits`` to the result, the core's fit warnings after ``consistency.warnings``.

    The response has one list of warnings (``consistency.warnings``); the
    core decides them (:func:`unsteady_frames.core.analysis.fit_warnings`), this only lays them out.
    """
    consistency = result.consistency
    if result.warnings:
        consistency = dataclasses.replace(
            consistency, warnings=[*consistency.warnings, *result.warnings]
        )
    parts = {f.name: getattr(result, f.name) for f in dataclasses.fields(AnalysisResult)}
    return RunResult(
        **{**parts, "consistency": consistency}, fits=dict(fits), logs=dict(logs or {})
    )


def time_grid(
    request: AnalysisRequest, fits: Mapping[str, FittedTrajectory] | None = None
) -> FloatArray:
    """Return the request's times as a float64 array.

    Left out: the data's own times, the MAV's if it is fitted, else the
    mothership's (``fits`` as from :func:`fit_bodies`); the report's grid
    when neither body is fitted.
    """
    grid = request.time
    if grid is None:
        for name in ("mav", "mothership"):
            fitted = (fits or {}).get(name)
            if fitted is not None:
                return np.array(fitted.samples.t, dtype=np.float64)
        return np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, REPORT_SAMPLES)
    if isinstance(grid, TimeRange):
        return np.linspace(grid.start, grid.stop, grid.samples)
    return np.asarray(grid.values, dtype=np.float64)


def _trajectory(
    body: BodyInput, name: str, request: AnalysisRequest, limits: ExpressionLimits
) -> Trajectory:
    assert body.position is not None  # the schema gives exactly one of position and samples
    try:
        return compile_trajectory(
            body.position, request.parameters, max_order=DERIVATIVE_ORDERS[name], limits=limits
        )
    except ExpressionError as exc:  # ExpressionTooComplexError too: the table tells them apart
        raise core_problem(exc, [expression_issue(exc, f"{name}.position")]) from exc


def _source_field(request: AnalysisRequest, name: str) -> str:
    """Where a body's trajectory came from: ``mav.position``, ``mav.samples`` or ``mav_file``."""
    samples = getattr(request, name).samples
    if samples is None:
        return f"{name}.position"
    return samples.source or f"{name}.samples"


def _no_usable_problem(error: NoUsableSampleError, request: AnalysisRequest) -> ApiProblem:
    """422 for a grid with no usable sample.

    ``non-finite-result`` when every sample is lost to values that are not
    finite (the expressions overflow, e.g. ``exp(1000)``, or divide by zero
    on the whole grid); ``no-usable-sample`` when a degenerate frame (zero
    speed, zero curvature) is among the reasons.
    """
    issues = [_reason_issue(reason, request) for reason in error.reasons] or [
        FieldError(_source_field(request, "mothership"), str(error))
    ]
    return core_problem(error, issues)


def _reason_issue(flag: Flag, request: AnalysisRequest) -> FieldError:
    body, reason = flag
    name = _BODY_FIELDS.get(body, "mothership")
    return FieldError(_source_field(request, name), f"undefined: {reason}")
