"""The FastAPI application: ``create_app()`` wires settings, middleware, handlers, routers."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib import metadata
from typing import Any

from fastapi import APIRouter, FastAPI
from fastapi.routing import APIRoute
from starlette.middleware.cors import CORSMiddleware

from unsteady_frames.service.api.docs_pages import install_docs
from unsteady_frames.service.api.middleware import BodySizeLimitMiddleware, RequestContextMiddleware
from unsteady_frames.service.api.openapi import build_openapi
from unsteady_frames.service.api.problem_handlers import install_problem_handlers
from unsteady_frames.service.api.routes import analyses, errata, examples, figures, health
from unsteady_frames.service.execution.governed import WORKER_FAILURES, install_executor
from unsteady_frames.service.execution.warmup import WarmUp
from unsteady_frames.service.ops import metrics
from unsteady_frames.service.ops.settings import Settings, get_settings
from unsteady_frames.service.outputs.compression import (
    GZIP_MINIMUM_BYTES,
    GZipMiddleware,
)

ROUTERS: list[APIRouter] = [
    analyses.router,
    examples.router,
    errata.router,  # before figures: /v1/figures/errata is not a /v1/figures/{name}
    figures.router,
    health.router,
    metrics.router,
]
"""Every router the app serves; a new resource module appends its router here."""

DISTRIBUTION = "unsteady-frames"
"""The service's distribution, whose installed metadata gives the app's (and OpenAPI's) version."""

DESCRIPTION = """\
Transforms a micro air vehicle's trajectory, given relative to a mothership's
moving Frenet-Serret frame, into ground-station (GS) components, and computes
its kinematics two independent ways (transport theorem; direct differentiation)
with a consistency report. Start with `GET /v1/examples/report` and POST it to
`/v1/analyses`. Every error is `application/problem+json` (RFC 9457).
"""


def operation_id(route: APIRoute) -> str:
    """Name a route that names none: its function's name in camelCase.

    Every route of the service gives its own (``operation_id="createAnalysis"``,
    verb then resource), which generated clients use as method names; this
    fallback keeps a route that forgot one readable (``create_thing`` ->
    ``createThing``).
    """
    head, *rest = route.name.split("_")
    return head + "".join(part[:1].upper() + part[1:] for part in rest)


class UnsteadyFramesApp(FastAPI):
    """The FastAPI app whose OpenAPI document is :func:`build_openapi`'s."""

    def openapi(self) -> dict[str, Any]:
        """Return the OpenAPI document (built once, then cached)."""
        return build_openapi(self)


@asynccontextmanager
async def _lifespan(app: FastAPI) -> AsyncIterator[None]:
    # Returns at once: the workers (and the forkserver's preload, compiling the kernels on a
    # cold cache) start in threads, so uvicorn binds the port now; /readyz waits for them.
    app.state.executor.start()
    app.state.warm_up.start(app.state.settings)
    try:
        yield
    finally:
        app.state.warm_up.stop()
        app.state.executor.close()  # after uvicorn's graceful drain: stops what is left


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the service, configured by ``settings`` (default: from the environment)."""
    settings = settings or get_settings()
    app = UnsteadyFramesApp(
        title="Unsteady Frames",
        version=metadata.version(DISTRIBUTION),  # written once: unsteady_frames_client/_version.py
        description=DESCRIPTION,
        generate_unique_id_function=operation_id,
        lifespan=_lifespan,
        docs_url=None,
        redoc_url=None,
    )
    app.state.settings = settings
    executor = install_executor(app, settings)
    app.state.warm_up = WarmUp(workers=executor.check, retry_on=WORKER_FAILURES)
    install_problem_handlers(app)
    for router in ROUTERS:
        app.include_router(router)
    install_docs(app)
    # Each add_middleware wraps the ones before it. Outermost first: metrics,
    # request id, CORS, gzip, body limit, then the app.
    app.add_middleware(
        BodySizeLimitMiddleware,
        max_body_bytes=settings.max_body_bytes,
        max_multipart_bytes=settings.max_multipart_bytes,
    )
    app.add_middleware(GZipMiddleware, minimum_size=GZIP_MINIMUM_BYTES)
    if settings.cors_origin_list:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=settings.cors_origin_list,
            allow_methods=["GET", "POST", "OPTIONS"],
            allow_headers=["Content-Type", "Accept", "X-Request-ID"],
            expose_headers=["X-Request-ID", "Content-Disposition"],
            max_age=600,
        )
    app.add_middleware(RequestContextMiddleware)
    app.add_middleware(metrics.MetricsMiddleware)
    return app
