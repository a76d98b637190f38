"""A validated request in, the answer's bytes out: the work of one request, without HTTP.

These are plain functions of picklable arguments.  The routes run them in a
worker process (:mod:`unsteady_frames.service.execution.pool`) under the request's budget; a
command-line client or a script calls them directly::

    from unsteady_frames.service.execution.jobs import analysis_bytes
    body = analysis_bytes(AnalysisRequest.model_validate(data), Settings(), "application/json")

Each raises :class:`~unsteady_frames.service.errors.problem.ApiProblem` (422, naming the field) for
input the core rejects, exactly as the HTTP answer would say.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, BinaryIO

from unsteady_frames.service.compute.analysis import RunResult, run_analysis
from unsteady_frames.service.errors.catalogue import FIGURE_NEEDS_DATA
from unsteady_frames.service.errors.problem import ApiProblem, FieldError
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.negotiation import ARROW_MEDIA_TYPE, CSV_MEDIA_TYPE
from unsteady_frames.service.outputs.to_csv import iter_analysis_csv
from unsteady_frames.service.outputs.to_json import analysis_json, iter_analysis_json
from unsteady_frames.service.schemas.requests import AnalysisRequest
from unsteady_frames.service.schemas.time_grid import TimeRange

if TYPE_CHECKING:
    from unsteady_frames.service.compute.errata import DataReading
    from unsteady_frames.service.outputs.figures.options import FigureFormat, FigureName

BANDED_FIGURES = frozenset({"kinematics", "comparison"})
"""Figures drawn with the uncertainty bands of fitted bodies (``fit`` draws its own)."""

DENSE_SAMPLES = 2000
"""Expressions are drawn on at least this many equally spaced times (the curve, not
the grid); the requested samples are marked on the curves."""


def analysis_bytes(request: AnalysisRequest, settings: Settings, media_type: str) -> bytes:
    """Encode the body of ``POST /v1/analyses``: JSON, CSV or Arrow, as ``media_type`` says."""
    return encode_analysis(run_analysis(request, settings), request, media_type)


def encode_analysis(result: RunResult, request: AnalysisRequest, media_type: str) -> bytes:
    """Encode a result already computed as :func:`analysis_bytes` does.

    ``unsteady-frames batch`` reads the consistency report from the result as well.
    """
    if media_type == ARROW_MEDIA_TYPE:
        from unsteady_frames.service.outputs.to_arrow import (
            analysis_arrow,  # pyarrow: loaded where it is used
        )

        return analysis_arrow(result, request.include)
    if media_type == CSV_MEDIA_TYPE:
        return b"".join(iter_analysis_csv(result, request.include, block_rows=None))
    return analysis_json(result, request.include, result.fits, result.uncertainty)


def write_analysis(
    request: AnalysisRequest, settings: Settings, media_type: str, out: BinaryIO
) -> None:
    """Write the body of :func:`analysis_bytes` to ``out``, one series (or row block) at a time.

    Memory for the result, not for the whole text of a long grid.
    """
    result = run_analysis(request, settings)
    if media_type == ARROW_MEDIA_TYPE:
        from unsteady_frames.service.outputs.to_arrow import analysis_arrow

        out.write(analysis_arrow(result, request.include))
        return
    if media_type == CSV_MEDIA_TYPE:
        pieces = iter_analysis_csv(result, request.include)
    else:
        pieces = iter_analysis_json(result, request.include, result.fits, result.uncertainty)
    for piece in pieces:
        out.write(piece)


def analysis_to_file(
    request: AnalysisRequest, settings: Settings, media_type: str, path: str
) -> None:
    """:func:`write_analysis` into the file ``path`` (created or truncated)."""
    with open(path, "wb") as out:
        write_analysis(request, settings, media_type, out)


def needs_data_problem(name: str) -> ApiProblem:
    """422 for ``fit`` asked of expressions only: says where data input goes."""
    message = (
        f"The {name!r} figure needs data input (sampled positions fitted to a trajectory); "
        "this request gives expressions only. Give a body `samples` (with `fit`), or send "
        f"the data files to POST /v1/figures/{name}/upload."
    )
    return ApiProblem(FIGURE_NEEDS_DATA, message, [FieldError("path.name", message)])


def figure_image(
    name: FigureName,
    request: AnalysisRequest,
    settings: Settings,
    fmt: FigureFormat,
    width: int,
    height: int,
) -> bytes:
    """Draw the figure ``name`` of the analysis of ``request``, encoded as ``fmt`` (png or svg)."""
    from unsteady_frames.service.outputs.figures.fit import FitInput
    from unsteady_frames.service.outputs.figures.render import (
        render_figure,  # matplotlib: loaded where figures are drawn
    )

    result = run_analysis(request, settings, bands_if_fitted=name in BANDED_FIGURES)
    fits = [
        FitInput(fitted, "mothership" if body == "mothership" else "mav")
        for body, fitted in result.fits.items()
    ]
    if name == "fit" and not fits:
        raise needs_data_problem(name)
    dense = None if fits else dense_analysis(request, result, settings)
    return render_figure(
        name,
        dense or result,
        fit=fits or None,
        fmt=fmt,
        width=width,
        height=height,
        samples=result if dense else None,
    )


def dense_analysis(
    request: AnalysisRequest, result: RunResult, settings: Settings
) -> RunResult | None:
    """Analyse ``request`` on :data:`DENSE_SAMPLES` equally spaced times, for drawing.

    The dense grid spans the request's grid.  ``None`` when the grid is dense already
    or the dense one cannot be analysed (say a pole between two requested samples):
    then the request's own samples are drawn, as for data input.
    """
    times = result.time
    count = min(DENSE_SAMPLES, settings.max_samples)
    if times.shape[0] >= count or times.shape[0] < 2:
        return None
    grid = TimeRange(start=float(times[0]), stop=float(times[-1]), samples=count)
    try:
        return run_analysis(request.model_copy(update={"time": grid}), settings)
    except ApiProblem:
        return None


def errata_bytes(
    request: AnalysisRequest, settings: Settings, data_reading: DataReading | None = None
) -> bytes:
    """Encode the body of ``POST /v1/errata``: the published method beside the corrected one."""
    from unsteady_frames.service.compute.errata import run_errata
    from unsteady_frames.service.outputs.errata import errata_json

    return errata_json(run_errata(request, settings, data_reading), request.include)


def errata_image(
    request: AnalysisRequest,
    settings: Settings,
    data_reading: DataReading | None,
    fmt: str,
    width: int,
    height: int,
) -> bytes:
    """Draw the errata figure (the report's Fig. 5 as published and corrected, the ablation)."""
    from unsteady_frames.service.compute.errata import run_errata
    from unsteady_frames.service.outputs.figures.errata import (
        render_errata,  # matplotlib: loaded where figures are drawn
    )

    run = run_errata(request, settings, data_reading)
    return render_errata(run.errata, fmt=fmt, width=width, height=height)
