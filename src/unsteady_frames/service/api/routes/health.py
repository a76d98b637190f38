"""``GET /healthz`` (liveness) and ``GET /readyz`` (readiness)."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, Request

from unsteady_frames.service.api.problem_examples import problem_responses
from unsteady_frames.service.errors.catalogue import NOT_READY
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.execution.warmup import WarmUp
from unsteady_frames.service.schemas.responses import Health, Readiness

router = APIRouter(tags=["health"])


async def _warm_up(request: Request) -> WarmUp:
    state = request.app.state.warm_up
    assert isinstance(state, WarmUp)
    return state


@router.get(
    "/healthz",
    operation_id="getHealth",
    summary="Liveness: the process answers",
    description=("200 whenever the server runs; it does no work."),
    response_model=Health,
)
async def healthz() -> Health:
    """Answer ``GET /healthz``: 200 while the server runs."""
    return Health(status="ok")


@router.get(
    "/readyz",
    operation_id="getReadiness",
    summary="Readiness: the warm-up analysis has run",
    description=(
        "200 once the report's example has been analysed at start-up (expressions\n"
        "compiled, numerics working); 503 before that or if it failed."
    ),
    response_model=Readiness,
    responses={
        503: problem_responses("Warm-up still running, or failed.", (NOT_READY,), "/readyz")
    },
)
async def readyz(warm_up: Annotated[WarmUp, Depends(_warm_up)]) -> Readiness:
    """Answer ``GET /readyz``: 200 once the warm-up analysis has run, else 503."""
    if not warm_up.done.is_set():
        raise ApiProblem(NOT_READY, "The warm-up analysis is still running.")
    if warm_up.error is not None:
        raise ApiProblem(NOT_READY, f"The warm-up analysis failed: {warm_up.error}")
    return Readiness(status="ready")
