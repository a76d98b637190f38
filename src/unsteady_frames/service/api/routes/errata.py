"""``POST /v1/errata``: the course report's method as published, beside the corrected one.

The body is the one ``POST /v1/analyses`` takes (expressions or data); the
upload variants take its multipart form, where ``data_reading`` says how a
MAV file is read for the published series.  ``POST /v1/figures/errata``
draws the report's Fig. 5 as published beside the corrected one, with the
ablation table as bars.  These routes are registered before the generic
``/v1/figures/{name}`` ones, so ``errata`` is not taken for a figure name.
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Depends, Query
from starlette.responses import Response

from unsteady_frames.service.api.dependencies import require_json_body
from unsteady_frames.service.api.routes.analyses import RESPONSES as ANALYSIS_RESPONSES
from unsteady_frames.service.api.routes.analyses import (
    UPLOAD_RESPONSES as ANALYSIS_UPLOAD_RESPONSES,
)
from unsteady_frames.service.api.routes.common import (
    AnalysisBody,
    Served,
    Serving,
    UploadedAnalysis,
    governed,
)
from unsteady_frames.service.api.routes.figures import RESPONSES as FIGURE_RESPONSES
from unsteady_frames.service.api.routes.figures import UPLOAD_RESPONSES as FIGURE_UPLOAD_RESPONSES
from unsteady_frames.service.api.routes.figures import (
    CanvasQuery,
    answer_figure,
)
from unsteady_frames.service.api.upload_form import UPLOAD_REQUEST_BODY
from unsteady_frames.service.compute.errata import DataReading
from unsteady_frames.service.execution.jobs import errata_bytes, errata_image
from unsteady_frames.service.inputs.json_body import StrictJsonRoute
from unsteady_frames.service.outputs.to_json import JSONBytesResponse
from unsteady_frames.service.schemas.errata import ErrataResponse
from unsteady_frames.service.schemas.requests import AnalysisRequest

router = APIRouter(prefix="/v1", tags=["errata"], route_class=StrictJsonRoute)


RESPONSES: dict[int | str, dict[str, Any]] = {
    **{status: doc for status, doc in ANALYSIS_RESPONSES.items() if status != 406},
    200: {"model": ErrataResponse, "description": "The published series, ours, and the table."},
}
"""Documented responses: those of POST /v1/analyses (JSON only here, so no 406)."""

UPLOAD_RESPONSES: dict[int | str, dict[str, Any]] = {
    **{status: doc for status, doc in ANALYSIS_UPLOAD_RESPONSES.items() if status != 406},
    200: RESPONSES[200],
}
"""Documented responses of the upload form: those of POST /v1/analyses/upload."""

ReadingQuery = Annotated[
    DataReading,
    Query(
        description=(
            "How `mav_file` is read for the published series: `published` (default), as the "
            "report's code does, taking rbar_B from column 1 (the time: `bread = "
            "Pos_read(:,1)`), which adds the data-code error to the table; or `corrected` "
            "(column 4). The corrected series always read it right."
        )
    ),
]


@router.post(
    "/errata",
    operation_id="createErrata",
    summary="The report's method as published, beside the corrected one",
    description=(
        "The series as the course report computes them (r = R + G rbar; omega from its\n"
        "`atan` Euler angles, body components used as GS ones; alpha x r and\n"
        "omega x (omega x r); its first sample moved from 0 to 1e-4 as its code does),\n"
        "the corrected series (the answer of `POST /v1/analyses`, `include` applying to\n"
        "it), and the ablation table: for the report as published, each error fixed\n"
        "alone, each left in alone, and all fixed, the largest relative difference of\n"
        "v and a between the two approaches and against the corrected truth, with\n"
        "the time and sample index of the peak."
    ),
    response_class=JSONBytesResponse,
    responses=RESPONSES,
    dependencies=[Depends(require_json_body)],
)
async def create_errata(request: AnalysisBody, served: Served) -> Response:
    """Answer ``POST /v1/errata``: the report's method as published beside the corrected one."""
    return JSONBytesResponse(await _errata(served, request, None))


async def _errata(
    served: Serving, request: AnalysisRequest, data_reading: DataReading | None
) -> bytes:
    """Compute the errata body in a worker under the request's budget."""
    return await governed(served, request, errata_bytes, request, served.settings, data_reading)


@router.post(
    "/errata/upload",
    operation_id="createErrataUpload",
    summary="The errata for uploaded data files (multipart/form-data)",
    description=(
        "`POST /v1/errata` for the form of `POST /v1/analyses/upload`.  Only here\n"
        "can the MAV's file be read as the report's code reads it (`data_reading`)."
    ),
    response_class=JSONBytesResponse,
    responses=UPLOAD_RESPONSES,
    openapi_extra={"requestBody": UPLOAD_REQUEST_BODY},
)
async def create_errata_upload(
    request: UploadedAnalysis, served: Served, data_reading: ReadingQuery = "published"
) -> Response:
    """Answer ``POST /v1/errata/upload``: the errata of an upload, its file read as asked."""
    return JSONBytesResponse(await _errata(served, request, data_reading))


@router.post(
    "/figures/errata",
    operation_id="createErrataFigure",
    summary="The report's Fig. 5 as published beside the corrected one, and the ablation",
    description=(
        "Top row: the MAV's speed, a_T and a_N from the report's two approaches as\n"
        "it computes them (its Fig. 5).  Middle row: the same, corrected (they agree).\n"
        "Bottom: the ablation table of `POST /v1/errata` as bars on a log axis."
    ),
    response_class=Response,
    responses=FIGURE_RESPONSES,
    dependencies=[Depends(require_json_body)],
)
async def create_errata_figure(
    request: AnalysisBody, served: Served, canvas: CanvasQuery
) -> Response:
    """Answer ``POST /v1/figures/errata``: draw the errata figure of the body."""
    job = (request, served.settings, None)
    return await answer_figure(served, request, errata_image, job, "errata", canvas)


@router.post(
    "/figures/errata/upload",
    operation_id="createErrataFigureUpload",
    summary="The errata figure for uploaded data files (multipart/form-data)",
    description="`POST /v1/figures/errata` for the upload form, with `data_reading`.",
    response_class=Response,
    responses=FIGURE_UPLOAD_RESPONSES,
    openapi_extra={"requestBody": UPLOAD_REQUEST_BODY},
)
async def create_errata_figure_upload(
    request: UploadedAnalysis,
    served: Served,
    canvas: CanvasQuery,
    data_reading: ReadingQuery = "published",
) -> Response:
    """Answer ``POST /v1/figures/errata/upload``: draw the errata figure of an upload."""
    job = (request, served.settings, data_reading)
    return await answer_figure(served, request, errata_image, job, "errata", canvas)
