"""``GET /v1/examples/report``: the report's request body, ready to POST."""

from __future__ import annotations

import orjson
from fastapi import APIRouter
from starlette.responses import Response

from unsteady_frames.service.outputs.to_json import JSONBytesResponse
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE
from unsteady_frames.service.schemas.requests import AnalysisRequest

router = APIRouter(prefix="/v1/examples", tags=["examples"])

_REPORT_BODY = orjson.dumps(REPORT_EXAMPLE)


@router.get(
    "/report",
    operation_id="getReportExample",
    summary="The report's example as a request body",
    description=(
        "R = (t cos t, t sin 2t, t) in GS components, rbar = (cos t, sin 2t, cos 2t)\n"
        "along the mothership's T, N, B, 100 samples from 0 to 2 pi."
    ),
    response_class=JSONBytesResponse,
    responses={200: {"model": AnalysisRequest, "description": "POST it to /v1/analyses."}},
)
async def report_example() -> Response:
    """Answer ``GET /v1/examples/report``: the report's example request body."""
    return JSONBytesResponse(_REPORT_BODY)
