"""The body of an analysis answer, for the routes and the command line alike.

``POST /v1/analyses`` and ``/v1/analyses/upload`` answer
``analysis_body(request, settings, media_type)``; ``unsteady-frames analyze``
and ``batch`` write the same bytes, so a file written locally and an answer
over HTTP for the same request are identical.
"""

from __future__ import annotations

from service.csv_output import analysis_csv
from service.negotiation import CSV_MEDIA_TYPE, JSON_MEDIA_TYPE
from service.runner import RunResult, run_analysis
from service.schemas import AnalysisRequest
from service.serialize import analysis_json
from service.settings import Settings


def encode_analysis(result: RunResult, request: AnalysisRequest, media_type: str) -> bytes:
    """The answer's body for a result already computed (JSON or CSV, per ``media_type``)."""
    if media_type == CSV_MEDIA_TYPE:
        return analysis_csv(result, request.include)
    return analysis_json(result, request.include, result.fits, result.uncertainty)


def analysis_body(
    request: AnalysisRequest, settings: Settings, media_type: str = JSON_MEDIA_TYPE
) -> bytes:
    """Analyse ``request`` and encode the answer (raises ApiProblem as the routes do)."""
    return encode_analysis(run_analysis(request, settings), request, media_type)
