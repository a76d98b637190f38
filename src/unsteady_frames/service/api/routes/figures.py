"""``POST /v1/figures/{name}``: one figure of an analysis, as PNG or SVG.

The body is the one ``POST /v1/analyses`` takes; the figure is drawn from
the same :func:`~unsteady_frames.service.compute.analysis.run_analysis` result.  Name, format and
size are checked by the route's types before any work (422 problems naming the
allowed values); the analysis and the rendering run in a worker process under
the request's budget (:mod:`unsteady_frames.service.execution.governed`), and each figure is private
to its thread (:mod:`unsteady_frames.service.outputs.figures`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Path, Query, Request
from starlette.responses import Response

from unsteady_frames.service.api.dependencies import require_json_body
from unsteady_frames.service.api.problem_examples import ANALYSIS_422, BODY_400, route_problems
from unsteady_frames.service.api.routes.common import (
    AnalysisBody,
    Served,
    Serving,
    UploadedAnalysis,
    governed,
)
from unsteady_frames.service.api.upload_form import UPLOAD_REQUEST_BODY
from unsteady_frames.service.errors.catalogue import (
    BODY_TOO_LARGE,
    FIGURE_NEEDS_DATA,
    FILE_TOO_LARGE,
    NOT_ACCEPTABLE,
    UNSUPPORTED_MEDIA_TYPE,
)
from unsteady_frames.service.errors.problem import ApiProblem, FieldError
from unsteady_frames.service.execution.jobs import figure_image
from unsteady_frames.service.inputs.json_body import StrictJsonRoute
from unsteady_frames.service.outputs.figures.options import (
    DEFAULT_HEIGHT,
    DEFAULT_WIDTH,
    FIGURE_DESCRIPTIONS,
    FIGURE_NAMES,
    FORMATS,
    HEIGHT_RANGE,
    WIDTH_RANGE,
    FigureFormat,
    FigureName,
)
from unsteady_frames.service.outputs.negotiation import choose_media_type
from unsteady_frames.service.schemas.requests import AnalysisRequest

router = APIRouter(prefix="/v1/figures", tags=["figures"], route_class=StrictJsonRoute)

_NAMES_DOC = "\n".join(f"- `{name}`: {FIGURE_DESCRIPTIONS[name]}" for name in FIGURE_NAMES)

NamePath = Annotated[FigureName, Path(description=f"Which figure:\n\n{_NAMES_DOC}")]
FormatQuery = Annotated[
    FigureFormat,
    Query(
        alias="format",
        description=(
            "`png` or `svg`; left out, the `Accept` header chooses (`image/png`, "
            "`image/svg+xml`; PNG when it allows both or is absent)."
        ),
    ),
]

_FORMAT_OF_MEDIA = {media: fmt for fmt, media in FORMATS.items()}


async def figure_format(
    request: Request,
    # None when absent (not validated): documented as the plain enum, not required, and a
    # bad value is an error of query.format alone.
    fmt: FormatQuery = None,  # type: ignore[assignment]
) -> FigureFormat:
    """``?format=``, else the format ``Accept`` prefers; 406 when it allows neither."""
    if fmt is not None:
        return fmt
    accept = request.headers.get("accept")
    media = choose_media_type(accept, tuple(FORMATS.values()))
    if media is None:
        offered = ", ".join(FORMATS.values())
        message = f"Accept '{accept}' allows none of {offered}; or give ?format=png|svg."
        raise ApiProblem(NOT_ACCEPTABLE, message, [FieldError("header.accept", message)])
    return _FORMAT_OF_MEDIA[media]


ChosenFormat = Annotated[FigureFormat, Depends(figure_format)]
"""The figure's format: ``?format=``, else the one ``Accept`` prefers."""


def _pixels_query(what: str, bounds: tuple[int, int]) -> Any:
    """Return the ``Query`` of a figure's size in pixels (``what``: ``Width`` or ``Height``)."""
    low, high = bounds
    return Query(ge=low, le=high, description=f"{what} in pixels, {low} to {high}.")


WidthQuery = Annotated[int, _pixels_query("Width", WIDTH_RANGE)]
HeightQuery = Annotated[int, _pixels_query("Height", HEIGHT_RANGE)]


@dataclass(frozen=True)
class Canvas:
    """What a figure is drawn on: its format and its size in pixels."""

    fmt: FigureFormat
    width: int
    height: int


async def figure_canvas(
    fmt: ChosenFormat, width: WidthQuery = DEFAULT_WIDTH, height: HeightQuery = DEFAULT_HEIGHT
) -> Canvas:
    """``?format=`` (else ``Accept``), ``?width=`` and ``?height=`` of a figure route."""
    return Canvas(fmt, width, height)


CanvasQuery = Annotated[Canvas, Depends(figure_canvas)]
"""The figure's canvas, from the query and the ``Accept`` header."""

_PATH = "/v1/figures/comparison"
_UPLOAD_PATH = "/v1/figures/fit/upload"

_NOT_ACCEPTABLE = (
    "No `format`, and the Accept header allows neither image/png nor image/svg+xml.",
    (NOT_ACCEPTABLE,),
)

RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "description": (
            "The figure: `image/png` or `image/svg+xml` (per `format`, else `Accept`)."
        ),
        "content": {
            media: {"schema": {"type": "string", "format": "binary"}} for media in FORMATS.values()
        },
    },
    **route_problems(
        _PATH,
        {
            400: ("The body is empty, does not decode, or is not valid JSON.", BODY_400),
            406: _NOT_ACCEPTABLE,
            413: ("The body is larger than UNSTEADY_FRAMES_MAX_BODY_BYTES.", (BODY_TOO_LARGE,)),
            415: ("The body is not application/json.", (UNSUPPORTED_MEDIA_TYPE,)),
            422: (
                "An unknown figure name, format or a size out of range (the message names the "
                "allowed values); the body does not match the schema or the core rejected it; "
                "or `fit` was asked of an analysis without data input "
                f"(`{FIGURE_NEEDS_DATA.type}`).",
                (*ANALYSIS_422, FIGURE_NEEDS_DATA),
            ),
        },
    ),
}
"""Documented responses; problem bodies are ``application/problem+json``."""

UPLOAD_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: RESPONSES[200],
    **route_problems(
        _UPLOAD_PATH,
        {
            400: (
                "The `request` field is not valid JSON, or the multipart body is malformed, "
                "empty or does not decode.",
                BODY_400,
            ),
            406: _NOT_ACCEPTABLE,
            413: (
                "A file is larger than UNSTEADY_FRAMES_MAX_UPLOAD_BYTES (naming the file).",
                (FILE_TOO_LARGE, BODY_TOO_LARGE),
            ),
            415: ("The body is not multipart/form-data.", (UNSUPPORTED_MEDIA_TYPE,)),
            422: (
                "A bad figure name, format or size; a file that cannot be read or fitted "
                "(`invalid-data`, naming the file, line and column); a `request` field that "
                "does not match the schema; or the core rejected the analysis.",
                ANALYSIS_422,
            ),
        },
    ),
}
"""Documented responses of the upload variant."""


def figure_response(image: bytes, name: str, fmt: FigureFormat) -> Response:
    """Return the image with its media type, shown inline under a telling file name."""
    return Response(
        image,
        media_type=FORMATS[fmt],
        headers={"Content-Disposition": f'inline; filename="{name}.{fmt}"', "Vary": "Accept"},
    )


async def answer_figure(
    served: Serving,
    request: AnalysisRequest,
    draw: Callable[..., bytes],
    args: tuple[Any, ...],
    name: str,
    canvas: Canvas,
) -> Response:
    """Draw ``draw(*args, format, width, height)`` in a worker under the request's budget.

    The budget counts the canvas's pixels; the answer is :func:`figure_response`'s,
    named ``name``.
    """
    job = (*args, canvas.fmt, canvas.width, canvas.height)
    pixels = canvas.width * canvas.height
    image = await governed(served, request, draw, *job, figure_pixels=pixels)
    return figure_response(image, name, canvas.fmt)


@router.post(
    "/{name}",
    operation_id="createFigure",
    summary="Draw one figure of an analysis (PNG or SVG)",
    description=(
        "Analyse the body as `POST /v1/analyses` does and draw one figure of it:\n"
        "the report's Figs. 2-6 (corrected) from `frames`, `kinematics`,\n"
        "`trajectory`, `comparison` and `fit`.  Axes carry quantity, units and\n"
        "frame; undefined samples are gaps.  `fit` needs a body given as `samples`\n"
        "(422 otherwise).  Expressions are drawn on 2000 equally spaced times over the\n"
        "request's span (the curve, not the grid), the requested samples as dots;\n"
        "data input is drawn at the requested times."
    ),
    response_class=Response,
    responses=RESPONSES,
    dependencies=[Depends(require_json_body)],
)
async def create_figure(
    name: NamePath, request: AnalysisBody, served: Served, canvas: CanvasQuery
) -> Response:
    """Answer ``POST /v1/figures/{name}``: analyse the body and draw the figure ``name``."""
    job = (name, request, served.settings)
    return await answer_figure(served, request, figure_image, job, name, canvas)


@router.post(
    "/{name}/upload",
    operation_id="createFigureUpload",
    summary="Draw one figure of an analysis of uploaded data files (multipart/form-data)",
    description=(
        "The figures of `POST /v1/figures/{name}` for the form of\n"
        "`POST /v1/analyses/upload`: files `mav_file` and/or `mothership_file` and\n"
        "the field `request`.  `fit` shows the data points, the fitted curves and\n"
        "the residuals per component (the report's Fig. 6)."
    ),
    response_class=Response,
    responses=UPLOAD_RESPONSES,
    openapi_extra={"requestBody": UPLOAD_REQUEST_BODY},
)
async def create_figure_upload(
    name: NamePath, request: UploadedAnalysis, served: Served, canvas: CanvasQuery
) -> Response:
    """Answer ``POST /v1/figures/{name}/upload``: draw the figure ``name`` of an upload."""
    job = (name, request, served.settings)
    return await answer_figure(served, request, figure_image, job, name, canvas)
