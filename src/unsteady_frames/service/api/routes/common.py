"""What the computing routes share: their parameters and the governed run of their work."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any

from fastapi import Body, Depends, Request

from unsteady_frames.service.api.dependencies import app_settings
from unsteady_frames.service.api.upload_form import upload_request
from unsteady_frames.service.execution.cost import analysis_cost
from unsteady_frames.service.execution.governed import run_governed
from unsteady_frames.service.inputs.limit_checks import check_limits
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import ANALYSIS_EXAMPLES
from unsteady_frames.service.schemas.requests import AnalysisRequest

AnalysisBody = Annotated[AnalysisRequest, Body(openapi_examples=ANALYSIS_EXAMPLES)]
"""The JSON body of ``POST /v1/analyses`` (and of the figures and errata)."""
UploadedAnalysis = Annotated[AnalysisRequest, Depends(upload_request)]
"""The same request read from the multipart form of an upload route."""


@dataclass(frozen=True)
class Serving:
    """The HTTP request a route serves (its budget, its client) and the app's settings."""

    http_request: Request
    settings: Settings


async def serving(http_request: Request) -> Serving:
    """Return the request being served with the app's settings (one dependency, not two)."""
    return Serving(http_request, await app_settings(http_request))


Served = Annotated[Serving, Depends(serving)]
"""What every computing route serves under: the HTTP request and the settings."""


async def governed(
    served: Serving,
    request: AnalysisRequest,
    function: Callable[..., Any],
    *args: Any,
    figure_pixels: int = 0,
) -> bytes:
    """Check ``request``'s limits, cost it, run ``function(*args)`` in a worker under its budget.

    Returns
    -------
    bytes
        What ``function`` returned: the answer's body.
    """
    check_limits(request, served.settings)  # 422 before any work
    cost = analysis_cost(request, served.settings, figure_pixels=figure_pixels)
    body = await run_governed(served.http_request, cost, function, *args)
    assert isinstance(body, bytes)
    return body
