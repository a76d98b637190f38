"""``POST /v1/analyses``: two trajectories in, every series and the consistency report out."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Depends
from starlette.responses import Response

from service.csv_output import CSV_CONTENT_TYPE, analysis_csv
from service.dependencies import app_settings, require_json_body, response_media_type
from service.negotiation import CSV_MEDIA_TYPE
from service.responses import AnalysisResponse, Problem
from service.runner import run_analysis
from service.schemas import ANALYSIS_EXAMPLES, AnalysisRequest
from service.serialize import JSONBytesResponse, analysis_json
from service.settings import Settings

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
        "(invalid expression, time grid, no usable sample, non-finite result)."
    ),
    500: _problem("A bug: the body hides it; the log has the request id."),
}
"""Documented responses; problem bodies are ``application/problem+json``."""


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
    the mothership's T, N, B.  `include` limits the response to named groups.
    """
    result = run_analysis(request, settings)
    headers = {"Vary": "Accept"}
    if media_type == CSV_MEDIA_TYPE:
        return Response(
            analysis_csv(result, request.include), media_type=CSV_CONTENT_TYPE, headers=headers
        )
    return JSONBytesResponse(analysis_json(result, request.include), headers=headers)
