"""``POST /v1/analyses``: two trajectories in, every series and the consistency report out.

``POST /v1/analyses/upload`` is the same analysis with one or both bodies
given as uploaded data files (:mod:`unsteady_frames.service.inputs.uploads`).
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Depends, Request
from starlette.responses import Response

from unsteady_frames.service.api.dependencies import (
    JsonAnswerContext,
    json_answer_context,
    response_media_type,
)
from unsteady_frames.service.api.problem_examples import ANALYSIS_422, BODY_400, route_problems
from unsteady_frames.service.api.routes.common import AnalysisBody, Served, UploadedAnalysis
from unsteady_frames.service.api.upload_form import UPLOAD_REQUEST_BODY
from unsteady_frames.service.errors.catalogue import (
    BODY_TOO_LARGE,
    FILE_TOO_LARGE,
    NOT_ACCEPTABLE,
    UNSUPPORTED_MEDIA_TYPE,
)
from unsteady_frames.service.execution.cost import analysis_cost
from unsteady_frames.service.execution.governed import (
    executor_of,
    run_governed,
    run_governed_body,
)
from unsteady_frames.service.execution.jobs import analysis_bytes, analysis_to_file
from unsteady_frames.service.execution.spooling import discard, disk_full_is_busy, spooled_response
from unsteady_frames.service.inputs.json_body import StrictJsonRoute
from unsteady_frames.service.inputs.limit_checks import check_limits
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.negotiation import (
    ARROW_MEDIA_TYPE,
    CSV_MEDIA_TYPE,
    JSON_MEDIA_TYPE,
)
from unsteady_frames.service.outputs.to_csv import CSV_CONTENT_TYPE
from unsteady_frames.service.outputs.to_json import JSONBytesResponse
from unsteady_frames.service.schemas.requests import AnalysisRequest
from unsteady_frames.service.schemas.responses import AnalysisResponse

router = APIRouter(prefix="/v1", tags=["analyses"], route_class=StrictJsonRoute)

ResponseMediaType = Annotated[str, Depends(response_media_type)]
"""The answer's media type: JSON, CSV or Arrow, as ``Accept`` asks (406 when none)."""


_CSV_EXAMPLE = (
    "time,mothership.position.x,mothership.position.y,...,mav.velocity.direct.x,...\r\n"
    "0.0,0.0,0.0,...,0.0,...\r\n"
)

ANALYSIS_MEDIA_TYPES: dict[str, dict[str, Any]] = {
    JSON_MEDIA_TYPE: {},  # the schema is AnalysisResponse (the route's model)
    CSV_MEDIA_TYPE: {
        "schema": {
            "type": "string",
            "description": (
                "RFC 4180 CSV with a header row and CRLF line ends: one row per sample, a "
                "column per scalar named by its JSON path and component "
                "(`mav.velocity.direct.x`); undefined values are empty cells; no consistency."
            ),
        },
        "example": _CSV_EXAMPLE,
    },
    ARROW_MEDIA_TYPE: {
        "schema": {
            "type": "string",
            "format": "binary",
            "description": (
                "Apache Arrow IPC stream: the CSV's columns and names, float64, null where "
                "the CSV has an empty cell; no consistency. Read it with "
                "`pyarrow.ipc.open_stream(body)` or `polars.read_ipc_stream(body)`."
            ),
        },
    },
}
"""Every media type an analysis answers with (``Accept``), as OpenAPI media-type objects.

The one place to declare an encoding of the analysis: its key must be in
:data:`unsteady_frames.service.outputs.negotiation.OFFERED` (a test checks both agree), its value
the schema and example of the bytes.  Both analysis routes and their 200
use it.
"""

_SUCCESS = {
    "model": AnalysisResponse,
    "description": (
        "The analysis. `application/json` (default), or another encoding chosen by "
        "`Accept` (`text/csv`: one row per sample and one column per scalar; "
        "`application/vnd.apache.arrow.stream`: the same columns as an Arrow IPC stream)."
    ),
    "content": ANALYSIS_MEDIA_TYPES,
}
_PATH = "/v1/analyses"
_NOT_ACCEPTABLE = (NOT_ACCEPTABLE,)

RESPONSES: dict[int | str, dict[str, Any]] = {
    200: _SUCCESS,
    **route_problems(
        _PATH,
        {
            400: ("The body is empty, does not decode, or is not valid JSON.", BODY_400),
            406: ("The Accept header allows none of the analysis's media types.", _NOT_ACCEPTABLE),
            413: ("The body is larger than UNSTEADY_FRAMES_MAX_BODY_BYTES.", (BODY_TOO_LARGE,)),
            415: ("The body is not application/json.", (UNSUPPORTED_MEDIA_TYPE,)),
            422: (
                "The body does not match the schema, exceeds a limit, or the core rejected it "
                "(invalid expression, invalid or unfittable samples, time grid, no usable "
                "sample, non-finite result).",
                ANALYSIS_422,
            ),
        },
    ),
}
"""Documented responses; problem bodies are ``application/problem+json``."""

_UPLOAD_PATH = "/v1/analyses/upload"

UPLOAD_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: _SUCCESS,
    **route_problems(
        _UPLOAD_PATH,
        {
            400: (
                "The `request` field is not valid JSON (the error names its line and column), "
                "or the multipart body is malformed, empty or does not decode.",
                BODY_400,
            ),
            406: ("The Accept header allows none of the analysis's media types.", _NOT_ACCEPTABLE),
            413: (
                "A file is larger than UNSTEADY_FRAMES_MAX_UPLOAD_BYTES (`file-too-large`, "
                "naming the file), or the whole body larger than twice that plus "
                "UNSTEADY_FRAMES_MAX_BODY_BYTES.",
                (FILE_TOO_LARGE, BODY_TOO_LARGE),
            ),
            415: ("The body is not multipart/form-data.", (UNSUPPORTED_MEDIA_TYPE,)),
            422: (
                "A file cannot be read or fitted (`invalid-data`: the field is the file, with "
                "the line and column of the bad cell or row), the `request` field does not "
                "match the schema (fields `request.<path>`), no file was uploaded, a body is "
                "given both as a file and in `request`, or the core rejected the analysis.",
                ANALYSIS_422,
            ),
        },
    ),
}
"""Documented responses of the upload route."""


async def answer_analysis(
    http_request: Request, request: AnalysisRequest, settings: Settings, media_type: str
) -> Response:
    """Answer the analysis of ``request``, computed in a worker under the request's budget.

    Limits and the cost estimate are checked first (422 before any work); a
    long grid's answer is written to a spool file a series at a time and
    streamed from there (503 ``server-busy`` when the spool's cap or the disk
    is full).
    """
    check_limits(request, settings)  # 422 before any work
    cost = analysis_cost(request, settings)
    headers = {"Vary": "Accept"}
    content_type = {CSV_MEDIA_TYPE: CSV_CONTENT_TYPE}.get(media_type, media_type)
    suffix = {CSV_MEDIA_TYPE: ".csv", ARROW_MEDIA_TYPE: ".arrow"}.get(media_type, ".json")
    if cost.spool:
        executor = executor_of(http_request)
        reservation = executor.spool.reserve(cost.spool_bytes)  # 503 before any work
        path = executor.spool_path(suffix)
        try:
            with disk_full_is_busy("the answer's spool file"):
                await run_governed(
                    http_request, cost, analysis_to_file, request, settings, media_type, path
                )
            rate, grace = settings.min_send_bytes_per_s, settings.send_grace_s
            return spooled_response(path, reservation, content_type, headers, rate, grace)
        except BaseException:
            discard(path)
            reservation.release()
            raise
    body = await run_governed_body(
        http_request, cost, analysis_bytes, request, settings, media_type
    )
    headers = body.merged_headers(headers)
    if media_type != JSON_MEDIA_TYPE:
        return Response(body.content, media_type=content_type, headers=headers)
    return JSONBytesResponse(body.content, headers=headers)


@router.post(
    "/analyses",
    operation_id="createAnalysis",
    summary="Analyse a MAV trajectory through the mothership's moving frame",
    description=(
        "Transform the MAV's trajectory into GS components and compute its kinematics\n"
        "two independent ways (transport theorem; direct differentiation), with the\n"
        "mothership's Frenet frame, its motion and a consistency report.\n"
        "\n"
        "The mothership's position is given in GS components x, y, z, the MAV's along\n"
        "the mothership's T, N, B, either as expressions (`position`) or as sampled\n"
        "data (`samples`, fitted as `fit` says; the response then has `fit`, the fit\n"
        "report).  `include` limits the response to named groups."
    ),
    response_class=JSONBytesResponse,
    responses=RESPONSES,
)
async def create_analysis(
    http_request: Request,
    request: AnalysisBody,
    context: Annotated[JsonAnswerContext, Depends(json_answer_context)],
) -> Response:
    """Answer ``POST /v1/analyses``: analyse the body, in the media type ``Accept`` asks for."""
    return await answer_analysis(http_request, request, context.settings, context.media_type)


@router.post(
    "/analyses/upload",
    operation_id="createAnalysisUpload",
    summary="Analyse uploaded data files (multipart/form-data)",
    description=(
        "The analysis of `POST /v1/analyses` with a body's trajectory from a data file.\n"
        "\n"
        "Parts: `mav_file` and/or `mothership_file`, columnar text (a time column,\n"
        "then the three components; whitespace, comma, semicolon or tab separated;\n"
        "an optional header row; `#` comments; times strictly increasing, never\n"
        "sorted), and `request`, the rest of the JSON body: expressions for a body\n"
        'not uploaded, `time`, `parameters`, `include`, and `{"mav": {"fit": ...}}`\n'
        "for an uploaded body (no fit: polynomial, degree `auto`).  Left out,\n"
        "`time` is the data's own times (the MAV's when it is uploaded); times\n"
        "outside the data's range are flagged `extrapolated`.  Bad data answers a\n"
        "problem naming the file with the line and column."
    ),
    response_class=JSONBytesResponse,
    responses=UPLOAD_RESPONSES,
    openapi_extra={"requestBody": UPLOAD_REQUEST_BODY},
)
async def create_analysis_upload(
    request: UploadedAnalysis, media_type: ResponseMediaType, served: Served
) -> Response:
    """Answer ``POST /v1/analyses/upload``: analyse a request whose trajectories are files."""
    return await answer_analysis(served.http_request, request, served.settings, media_type)
