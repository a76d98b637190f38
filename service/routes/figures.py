"""``POST /v1/figures/{name}``: one figure of an analysis, as PNG or SVG.

The body is the one ``POST /v1/analyses`` takes; the figure is drawn from
the same :func:`~service.runner.run_analysis` result.  Name, format and size
are checked by the route's types before any work (422 problems naming the
allowed values); rendering runs in FastAPI's thread pool (plain ``def``), and
each figure is private to its thread (:mod:`service.figures`).
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Depends, Path, Query
from starlette.responses import Response

from service.dependencies import app_settings, require_json_body
from service.figures import (
    FIGURE_NAMES,
    FORMATS,
    HEIGHT_RANGE,
    WIDTH_RANGE,
    FigureFormat,
    FigureName,
    render_figure,
)
from service.figures.render import DEFAULT_HEIGHT, DEFAULT_WIDTH, FIGURE_DESCRIPTIONS
from service.problems import ApiProblem, FieldError, ProblemKind
from service.responses import Problem
from service.runner import run_analysis
from service.schemas import ANALYSIS_EXAMPLES, AnalysisRequest
from service.settings import Settings

router = APIRouter(prefix="/v1/figures", tags=["figures"])

FIGURE_NEEDS_DATA = ProblemKind(
    "figure-needs-data",
    422,
    "Figure needs data input",
    "The `fit` figure draws data and its fit; an analysis of expressions has neither.",
)

_NAMES_DOC = "\n".join(f"- `{name}`: {FIGURE_DESCRIPTIONS[name]}" for name in FIGURE_NAMES)

NamePath = Annotated[FigureName, Path(description=f"Which figure:\n\n{_NAMES_DOC}")]
FormatQuery = Annotated[
    FigureFormat, Query(alias="format", description="`png` (default) or `svg`.")
]
WidthQuery = Annotated[
    int,
    Query(
        ge=WIDTH_RANGE[0],
        le=WIDTH_RANGE[1],
        description=f"Width in pixels, {WIDTH_RANGE[0]} to {WIDTH_RANGE[1]}.",
    ),
]
HeightQuery = Annotated[
    int,
    Query(
        ge=HEIGHT_RANGE[0],
        le=HEIGHT_RANGE[1],
        description=f"Height in pixels, {HEIGHT_RANGE[0]} to {HEIGHT_RANGE[1]}.",
    ),
]


def _problem(description: str) -> dict[str, Any]:
    return {"model": Problem, "description": description}


RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "The figure: `image/png` or `image/svg+xml` (per `format`).",
        "content": {
            media: {"schema": {"type": "string", "format": "binary"}} for media in FORMATS.values()
        },
    },
    400: _problem("The body is not valid JSON."),
    413: _problem("The body is larger than UNSTEADY_FRAMES_MAX_BODY_BYTES."),
    415: _problem("The body is not application/json."),
    422: _problem(
        "An unknown figure name, format or a size out of range (the message names the "
        "allowed values); the body does not match the schema or the core rejected it; "
        "or `fit` was asked of an analysis without data input "
        f"(`{FIGURE_NEEDS_DATA.type}`)."
    ),
    500: _problem("A bug: the body hides it; the log has the request id."),
}
"""Documented responses; problem bodies are ``application/problem+json``."""


def figure_response(image: bytes, name: str, fmt: FigureFormat) -> Response:
    """The image with its media type, shown inline under a telling file name."""
    return Response(
        image,
        media_type=FORMATS[fmt],
        headers={"Content-Disposition": f'inline; filename="{name}.{fmt}"'},
    )


def needs_data_problem(name: str) -> ApiProblem:
    """422 for ``fit`` asked of expressions: says where data input goes."""
    message = (
        f"The {name!r} figure needs data input (sampled positions fitted to a trajectory); "
        "this request gives expressions only. Send the data to the upload variant, "
        f"POST /v1/figures/{name}/upload."
    )
    return ApiProblem(FIGURE_NEEDS_DATA, message, [FieldError("path.name", message)])


@router.post(
    "/{name}",
    summary="Draw one figure of an analysis (PNG or SVG)",
    response_class=Response,
    responses=RESPONSES,
    dependencies=[Depends(require_json_body)],
)
def create_figure(
    name: NamePath,
    request: Annotated[AnalysisRequest, Body(openapi_examples=ANALYSIS_EXAMPLES)],
    settings: Annotated[Settings, Depends(app_settings)],
    fmt: FormatQuery = "png",
    width: WidthQuery = DEFAULT_WIDTH,
    height: HeightQuery = DEFAULT_HEIGHT,
) -> Response:
    """Analyse the body as `POST /v1/analyses` does and draw one figure of it:
    the report's Figs. 2-5 (corrected) from `frames`, `kinematics`,
    `trajectory` and `comparison`.  Axes carry quantity, units and frame;
    undefined samples are gaps.  `fit` needs data input (422 here).
    """
    if name == "fit":
        raise needs_data_problem(name)
    result = run_analysis(request, settings)
    image = render_figure(name, result, fmt=fmt, width=width, height=height)
    return figure_response(image, name, fmt)
