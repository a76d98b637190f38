"""``POST /v1/analyses``: two trajectories in, every series and the consistency report out.

``POST /v1/analyses/upload`` is the same analysis with one or both bodies
given as uploaded data files (:mod:`service.uploads`).
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Depends
from starlette.responses import Response

from service.answers import analysis_body
from service.csv_output import CSV_CONTENT_TYPE
from service.dependencies import app_settings, require_json_body, response_media_type
from service.negotiation import CSV_MEDIA_TYPE
from service.responses import AnalysisResponse, Problem
from service.schemas import ANALYSIS_EXAMPLES, AnalysisRequest
from service.serialize import JSONBytesResponse
from service.settings import Settings
from service.uploads import upload_request

router = APIRouter(prefix="/v1", tags=["analyses"])


def _problem(description: str) -> dict[str, Any]:
    return {"model": Problem, "description": description}


_CSV_EXAMPLE = (
    "time,mothership.position.x,mothership.position.y,...,mav.velocity.direct.x,...\r\n"
    "0.0,0.0,0.0,...,0.0,...\r\n"
)

RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "model": AnalysisResponse,
        "description": (
            "The analysis. `application/json` (default) or, with `Accept: text/csv`, "
            "one row per sample and one column per scalar."
        ),
        "content": {CSV_MEDIA_TYPE: {"schema": {"type": "string"}, "example": _CSV_EXAMPLE}},
    },
    400: _problem("The body is not valid JSON."),
    406: _problem("The Accept header allows neither application/json nor text/csv."),
    413: _problem("The body is larger than UNSTEADY_FRAMES_MAX_BODY_BYTES."),
    415: _problem("The body is not application/json."),
    422: _problem(
        "The body does not match the schema, exceeds a limit, or the core rejected it "
        "(invalid expression, invalid or unfittable samples, time grid, no usable sample, "
        "non-finite result)."
    ),
    500: _problem("A bug: the body hides it; the log has the request id."),
}
"""Documented responses; problem bodies are ``application/problem+json``."""

UPLOAD_RESPONSES: dict[int | str, dict[str, Any]] = {
    **RESPONSES,
    400: _problem(
        "The `request` field is not valid JSON (the error names its line and column), "
        "or the multipart body is malformed."
    ),
    413: _problem(
        "A file is larger than UNSTEADY_FRAMES_MAX_UPLOAD_BYTES (`file-too-large`, naming "
        "the file), or the whole body larger than twice that plus "
        "UNSTEADY_FRAMES_MAX_BODY_BYTES."
    ),
    415: _problem("The body is not multipart/form-data."),
    422: _problem(
        "A file cannot be read or fitted (`invalid-data`: the field is the file, with the "
        "line and column of the bad cell or row), the `request` field does not match the "
        "schema (fields `request.<path>`), no file was uploaded, a body is given both as a "
        "file and in `request`, or the core rejected the analysis."
    ),
}
"""Documented responses of the upload route."""


def _answer(request: AnalysisRequest, settings: Settings, media_type: str) -> Response:
    """The answer; its body is :func:`service.answers.analysis_body`'s (the CLI's too)."""
    headers = {"Vary": "Accept"}
    body = analysis_body(request, settings, media_type)
    if media_type == CSV_MEDIA_TYPE:
        return Response(body, media_type=CSV_CONTENT_TYPE, headers=headers)
    return JSONBytesResponse(body, headers=headers)


@router.post(
    "/analyses",
    summary="Analyse a MAV trajectory through the mothership's moving frame",
    response_class=JSONBytesResponse,
    responses=RESPONSES,
    dependencies=[Depends(require_json_body)],
)
def create_analysis(
    request: Annotated[AnalysisRequest, Body(openapi_examples=ANALYSIS_EXAMPLES)],
    media_type: Annotated[str, Depends(response_media_type)],
    settings: Annotated[Settings, Depends(app_settings)],
) -> Response:
    """Transform the MAV's trajectory into GS components and compute its kinematics
    two independent ways (transport theorem; direct differentiation), with the
    mothership's Frenet frame, its motion and a consistency report.

    The mothership's position is given in GS components x, y, z, the MAV's along
    the mothership's T, N, B, either as expressions (`position`) or as sampled
    data (`samples`, fitted as `fit` says; the response then has `fit`, the fit
    report).  `include` limits the response to named groups.
    """
    return _answer(request, settings, media_type)


@router.post(
    "/analyses/upload",
    summary="Analyse uploaded data files (multipart/form-data)",
    response_class=JSONBytesResponse,
    responses=UPLOAD_RESPONSES,
)
def create_analysis_upload(
    request: Annotated[AnalysisRequest, Depends(upload_request)],
    media_type: Annotated[str, Depends(response_media_type)],
    settings: Annotated[Settings, Depends(app_settings)],
) -> Response:
    """The analysis of `POST /v1/analyses` with a body's trajectory from a data file.

    Parts: `mav_file` and/or `mothership_file`, columnar text (a time column,
    then the three components; whitespace, comma, semicolon or tab separated;
    an optional header row; `#` comments; times strictly increasing, never
    sorted), and `request`, the rest of the JSON body: expressions for a body
    not uploaded, `time`, `parameters`, `include`, and `{"mav": {"fit": ...}}`
    for an uploaded body (no fit: polynomial, degree `auto`).  Left out,
    `time` is the data's own times (the MAV's when it is uploaded); times
    outside the data's range are flagged `extrapolated`.  Bad data answers a
    problem naming the file with the line and column.
    """
    return _answer(request, settings, media_type)
