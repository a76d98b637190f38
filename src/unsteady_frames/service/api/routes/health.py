"""``GET /healthz`` (liveness) and ``GET /readyz`` (readiness)."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, Request

from unsteady_frames.service.api.problem_examples import problem_responses
from unsteady_frames.service.errors.catalogue import NOT_READY
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.execution.governed import Executor, executor_of
from unsteady_frames.service.execution.warmup import WarmUp
from unsteady_frames.service.schemas.responses import Health, Readiness

router = APIRouter(tags=["health"])


async def _warm_up(request: Request) -> WarmUp:
    state = request.app.state.warm_up
    assert isinstance(state, WarmUp)
    return state


async def _executor(request: Request) -> Executor:
    return executor_of(request)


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
    summary="Readiness: the warm-up analysis has run and every lane can take work",
    description=(
        "200 once the report's example has been analysed at start-up (expressions\n"
        "compiled, numerics working) and while both lanes have a live worker; 503\n"
        "before that, if the warm-up failed, or while a dead worker or a broken\n"
        "worker pool is being replaced."
    ),
    response_model=Readiness,
    responses={
        503: problem_responses(
            "Warm-up still running or failed, or a lane is being repaired.", (NOT_READY,), "/readyz"
        )
    },
)
async def readyz(
    warm_up: Annotated[WarmUp, Depends(_warm_up)],
    executor: Annotated[Executor, Depends(_executor)],
) -> Readiness:
    """Answer ``GET /readyz``: 200 once warm and while every lane can take work, else 503."""
    if not warm_up.done.is_set():
        raise ApiProblem(NOT_READY, "The warm-up analysis is still running.")
    if warm_up.error is not None:
        raise ApiProblem(NOT_READY, f"The warm-up analysis failed: {warm_up.error}")
    if executor.unready:
        lanes = " and ".join(executor.unready)
        raise ApiProblem(
            NOT_READY, f"The {lanes} lane cannot take work now: its workers are being replaced."
        )
    return Readiness(status="ready")
