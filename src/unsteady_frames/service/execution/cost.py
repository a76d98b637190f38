"""What a request will cost, known before any work, and the refusals it earns.

:func:`analysis_cost` reads only the validated request: the grid's samples,
the data rows and the fits asked for.  It refuses with 422
``computation-too-large`` naming the field when the estimated memory is over
``UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB`` or a fit's work over
:data:`MAX_FIT_WORK`, and classes the request heavy or light for admission
control (:mod:`unsteady_frames.service.execution.admission`).  The size of an expression's
derivatives is known only as they are built: the core refuses it
(:class:`unsteady_frames.core.errors.ExpressionTooComplexError`) and the runner answers the
same problem type.
"""

from __future__ import annotations

from dataclasses import dataclass

from unsteady_frames.core.frames.attitude_fit import MIN_SMOOTH_SAMPLES
from unsteady_frames.service.errors.catalogue import COMPUTATION_TOO_LARGE
from unsteady_frames.service.errors.problem import FieldError
from unsteady_frames.service.ops.limits import MAX_FIT_WORK
from unsteady_frames.service.ops.refusals import refuse
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.bodies import BodyInput
from unsteady_frames.service.schemas.fit_options import FitOptions
from unsteady_frames.service.schemas.frames import AttitudeFrameInput, FrameInput, frame_kind
from unsteady_frames.service.schemas.requests import AnalysisRequest

MB = 1_000_000
RESULT_BYTES_PER_SAMPLE = 1_300
"""Peak memory of the analysis per grid sample: about 100 float64 series and their
masks, plus one chunk's work arrays (chunks of 32 768 samples; tracemalloc's peak
of ``unsteady_frames.core.analysis.analyze`` on the report example: 1 262, 1 228 and 948 bytes per
sample at 10^4, 32 768 and 10^5 samples)."""
JSON_BYTES_PER_SAMPLE = 2_000
"""Text of the full JSON answer per sample (196 MB at 10^5 samples)."""
DATA_BYTES_PER_ROW = 400
"""A row of sampled data: request lists, arrays, residuals and the fit's work."""
FIGURE_BYTES_PER_PIXEL = 16
"""An RGBA canvas and its encoding."""
SPOOL_SAMPLES = 4_000
"""Above this many samples the answer is written to a file a series at a time
(:func:`unsteady_frames.service.execution.jobs.write_analysis`), not built whole in memory."""
SPOOL_BLOCK_BYTES = 10 * MB
"""Most a spooled answer holds at once (a block of rows of one series and its text)."""
HEAVY_SAMPLES = 10_000
"""More grid samples or data rows than this make a request heavy."""


@dataclass(frozen=True)
class Cost:
    """What one request is expected to need.

    Attributes
    ----------
    samples : int
        Grid samples.
    data_rows : int
        Rows of sampled data over both bodies.
    memory_bytes : int
        Estimated peak memory of the work.
    heavy : bool
        Counted against UNSTEADY_FRAMES_MAX_CONCURRENT (long grids, much
        data, splines, figures, uncertainty bands); light requests have a
        lane of their own.
    spool : bool
        The answer is written to a file as it is encoded.
    """

    samples: int
    data_rows: int
    memory_bytes: int
    heavy: bool
    spool: bool

    @property
    def spool_bytes(self) -> int:
        """Most bytes the spooled answer's file may take (its JSON text); 0 when not spooled."""
        return self.samples * JSON_BYTES_PER_SAMPLE if self.spool else 0


def _rows(body: BodyInput) -> int:
    return 0 if body.samples is None else len(body.samples.t)


def _source(body: BodyInput, name: str) -> str:
    if body.samples is None:
        return f"{name}.position"
    return body.samples.source or f"{name}.samples"


def fit_work(rows: int, fit: FitOptions | None) -> int:
    """Work of fitting one body's 3 components: rows x candidates x basis size x 3."""
    options = fit or FitOptions()
    if options.method == "spline":
        return 3 * rows * (options.spline_degree + 1) ** 2
    degrees = options.degree if isinstance(options.degree, list) else [options.degree] * 3
    work = 0
    for degree in degrees:
        if degree == "auto":
            top = options.max_degree + 1
            work += rows * top * top  # one least-squares solve per candidate degree
        else:
            work += rows * (int(degree) + 1) ** 2
    return work


def may_smooth_attitude(frame: FrameInput | None) -> bool:
    """Whether the frame is an attitude that its fit may smooth (four penalised splines).

    True unless its ``fit.method`` is ``interpolate`` or it has fewer inline
    samples than the smoother needs; an uploaded ``attitude_file`` may.
    """
    if frame == "attitude":  # the shorthand: samples uploaded, fit auto
        return True
    if not isinstance(frame, AttitudeFrameInput):
        return False
    if frame.fit is not None and frame.fit.method == "interpolate":
        return False
    series = frame.quaternions or frame.euler_321
    return series is None or len(series.t) >= MIN_SMOOTH_SAMPLES


def analysis_cost(request: AnalysisRequest, settings: Settings, *, figure_pixels: int = 0) -> Cost:
    """Estimate the cost of analysing ``request`` (and drawing a figure of ``figure_pixels``).

    Raises
    ------
    ApiProblem
        422 ``computation-too-large`` naming the grid's field (or the data)
        when the estimated memory is over the limit, or the fit field when a
        fit's work is.
    """
    samples, grid_field, _ = request.grid_size()
    bodies = (("mothership", request.mothership), ("mav", request.mav))
    rows = sum(_rows(body) for _, body in bodies)
    spool = samples > SPOOL_SAMPLES and not figure_pixels
    answer = SPOOL_BLOCK_BYTES if spool else samples * JSON_BYTES_PER_SAMPLE
    memory = (
        samples * RESULT_BYTES_PER_SAMPLE
        + answer
        + rows * DATA_BYTES_PER_ROW
        + figure_pixels * FIGURE_BYTES_PER_PIXEL
    )
    limit = settings.max_request_memory_mb * MB
    if memory > limit:
        largest = grid_field
        if rows * DATA_BYTES_PER_ROW > samples * RESULT_BYTES_PER_SAMPLE:
            largest = max(bodies, key=lambda item: _rows(item[1]))[0]
            largest = _source(dict(bodies)[largest], largest)
        message = (
            f"The request needs about {memory / MB:.0f} MB ({samples} samples, {rows} data "
            f"rows); the limit is {settings.max_request_memory_mb:g} MB "
            "(UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB)"
        )
        refuse(COMPUTATION_TOO_LARGE, f"{largest}: {message}", [FieldError(largest, message)])
    splines = False
    for name, body in bodies:
        if body.samples is None:
            continue
        splines = splines or (body.fit is not None and body.fit.method == "spline")
        work = fit_work(_rows(body), body.fit)
        if work > MAX_FIT_WORK:
            where = f"{name}.fit"
            message = (
                f"Fitting {_rows(body)} rows this way costs about {work / 1e9:.1f} G "
                f"operations; at most {MAX_FIT_WORK / 1e9:.0f} G: lower max_degree or "
                "give fewer rows"
            )
            refuse(COMPUTATION_TOO_LARGE, f"{where}: {message}", [FieldError(where, message)])
    # Uncertainty bands re-run the analysis once per covariance direction (13x to 104x
    # its cost): never in the light lane that small requests rely on.
    bands = request.include is not None and "uncertainty" in request.include
    # A Bishop frame is integrated step by step along the path (0.1 s to 2 s, by how
    # much it turns, whatever the grid): never in the light lane either.
    integrated = frame_kind(request.frame) == "bishop"
    # A smoothed attitude fits a penalised spline per quaternion component (0.3 s for
    # 6 000 samples here): a heavy request too.
    heavy = (
        bool(figure_pixels)
        or splines
        or bands
        or integrated
        or may_smooth_attitude(request.frame)
        or samples > HEAVY_SAMPLES
        or rows > HEAVY_SAMPLES
    )
    return Cost(samples, rows, memory, heavy, spool)


def upload_cost(sizes: list[int]) -> Cost:
    """Estimate the cost of reading uploaded files of ``sizes`` bytes (about 20 bytes a row)."""
    total = sum(sizes)
    rows = total // 20
    return Cost(0, rows, total * 20, rows > HEAVY_SAMPLES, False)
