"""Prometheus metrics: ``GET /metrics`` in the text exposition format (prometheus-client).

What is counted (all names start ``unsteady_frames_``):

- ``http_requests_total{method, route, status}``: every answered request, by the
  route template (``/v1/figures/{name}``; ``unmatched`` for a path no route
  serves, so a scanner cannot blow up the label set) and the status code.
- ``http_request_duration_seconds{method, route}``: latency histogram, from the
  request's arrival to its last body byte.
- ``problems_total{type, status}``: every problem response by its ``type`` URI and
  status: the requests refused by the limits (``body-too-large``,
  ``validation-error``, ...), and every other error.
- ``samples_analysed_total``: time samples analysed (analyses, figures, errata;
  counted once a request succeeded in its worker).
- ``compile_cache_hits_total``, ``compile_cache_misses_total``: the compiled
  trajectory cache of :mod:`unsteady_frames.core.expressions.trajectory`, in this process and in
  its worker processes (each job's change comes back with its answer,
  :func:`record_worker_cache`).
- prometheus-client's ``process_*`` (memory, CPU, open files) and ``python_*``.

The registry is per process: with several uvicorn workers each scrape reaches
one worker and reports that worker's counts.  The page is rendered in a thread,
never on the event loop, and at most once a second (:class:`CachedExposition`):
a hundred scrapers at once cost one render, and ``/healthz`` beside them waits
for none.
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Iterable

from fastapi import APIRouter
from prometheus_client import (
    CONTENT_TYPE_LATEST,
    CollectorRegistry,
    Counter,
    GCCollector,
    Histogram,
    PlatformCollector,
    ProcessCollector,
    generate_latest,
)
from prometheus_client.core import CounterMetricFamily
from prometheus_client.registry import Collector
from starlette.responses import Response
from starlette.routing import BaseRoute
from starlette.types import Message, Receive, Scope, Send

from unsteady_frames.core.expressions.trajectory import compile_cache_info
from unsteady_frames.service.errors.response import PROBLEM_TYPE_KEY
from unsteady_frames.service.ops.asgi import HttpMiddleware

PREFIX = "unsteady_frames"
REGISTRY = CollectorRegistry(auto_describe=True)
"""This process's metrics (not prometheus-client's global default registry)."""

ProcessCollector(registry=REGISTRY)
PlatformCollector(registry=REGISTRY)
GCCollector(registry=REGISTRY)

REQUESTS = Counter(
    f"{PREFIX}_http_requests",
    "HTTP requests answered, by route template and status code.",
    ("method", "route", "status"),
    registry=REGISTRY,
)
LATENCY = Histogram(
    f"{PREFIX}_http_request_duration_seconds",
    "Time from a request's arrival to its last body byte (s).",
    ("method", "route"),
    buckets=(0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 60.0),
    registry=REGISTRY,
)
PROBLEMS = Counter(
    f"{PREFIX}_problems",
    "Problem responses (RFC 9457), by problem type and status: refusals by the limits "
    "and every other error.",
    ("type", "status"),
    registry=REGISTRY,
)
SAMPLES_ANALYSED = Counter(
    f"{PREFIX}_samples_analysed",
    "Time samples analysed, over analyses and figures.",
    registry=REGISTRY,
)


_WORKER_CACHE = [0, 0]
"""Compile-cache hits and misses counted by the worker processes' jobs."""


def record_worker_cache(hits: int, misses: int) -> None:
    """Add one worker job's compile-cache hits and misses."""
    _WORKER_CACHE[0] += hits
    _WORKER_CACHE[1] += misses


class CompileCacheCollector(Collector):
    """Hits and misses of the compiled-trajectory cache, read at scrape time."""

    def collect(self) -> Iterable[CounterMetricFamily]:
        """Yield the compile cache's hit and miss counters (this process and its workers)."""
        hits, misses = compile_cache_info()
        hits += _WORKER_CACHE[0]
        misses += _WORKER_CACHE[1]
        yield CounterMetricFamily(
            f"{PREFIX}_compile_cache_hits",
            "Trajectory compilations answered from the cache.",
            value=hits,
        )
        yield CounterMetricFamily(
            f"{PREFIX}_compile_cache_misses",
            "Trajectory compilations that parsed and differentiated the expressions.",
            value=misses,
        )


REGISTRY.register(CompileCacheCollector())

UNMATCHED = "unmatched"
METHODS = frozenset({"GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS"})
"""Methods counted by name; any other token a client sends is counted as ``other``."""


def record_samples(count: int) -> None:
    """Count ``count`` analysed time samples."""
    SAMPLES_ANALYSED.inc(count)


def route_label(scope: Scope) -> str:
    """Return the template of the route that served ``scope`` (``unmatched`` if none did)."""
    route = scope.get("route")
    if isinstance(route, BaseRoute):
        path = getattr(route, "path", None)
        if isinstance(path, str):
            return path
    return UNMATCHED


class MetricsMiddleware(HttpMiddleware):
    """Count and time every HTTP request, and count its problem response, if any.

    Outermost, so that it sees the status of every answer, the last-resort 500
    and the body-limit 413 included.
    """

    async def serve(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve the request, then count it by route and status and time it."""
        started = time.perf_counter()
        status = 500

        async def send_counting(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = int(message["status"])
            await send(message)

        try:
            await self.app(scope, receive, send_counting)
        finally:
            method = str(scope.get("method", ""))
            method = method if method in METHODS else "other"
            route = route_label(scope)
            REQUESTS.labels(method, route, str(status)).inc()
            LATENCY.labels(method, route).observe(time.perf_counter() - started)
            problem = scope.get(PROBLEM_TYPE_KEY)
            if isinstance(problem, str):
                PROBLEMS.labels(problem, str(status)).inc()


class CachedExposition:
    """The text exposition of a registry, rendered in a thread and kept ``max_age_s`` seconds.

    :meth:`page` answers from the cache while it is fresh, without leaving
    the event loop; a stale cache is rendered again in a worker thread, once
    however many scrapes wait for it (the others find it fresh under the lock).
    """

    def __init__(self, registry: CollectorRegistry, max_age_s: float = 1.0) -> None:
        self._registry = registry
        self.max_age_s = max_age_s
        self._lock = threading.Lock()
        self._page = b""
        self._rendered_at = -float("inf")

    def _fresh(self) -> bool:
        return time.monotonic() - self._rendered_at < self.max_age_s

    def _render_if_stale(self) -> bytes:
        with self._lock:
            if not self._fresh():
                self._page = generate_latest(self._registry)
                self._rendered_at = time.monotonic()
            return self._page

    async def page(self) -> bytes:
        """Return the exposition, at most ``max_age_s`` seconds old."""
        if self._fresh():
            return self._page
        return await asyncio.to_thread(self._render_if_stale)


EXPOSITION = CachedExposition(REGISTRY)
"""What ``GET /metrics`` serves: :data:`REGISTRY`'s text, at most a second old."""

router = APIRouter(tags=["health"])


@router.get(
    "/metrics",
    summary="Prometheus metrics (text exposition format)",
    description=(
        "Requests by route and status, latency, samples analysed, compile-cache hits and\n"
        "misses, problem responses by type and status, and the process's resources;\n"
        "rendered at most once a second (a scrape may be up to a second old)."
    ),
    response_class=Response,
    responses={
        200: {
            "description": "The metrics, Prometheus text format 0.0.4.",
            "content": {CONTENT_TYPE_LATEST.split(";")[0]: {"schema": {"type": "string"}}},
        }
    },
)
async def metrics() -> Response:
    """Serve this process's metrics in the Prometheus text format (at most a second old)."""
    return Response(await EXPOSITION.page(), media_type=CONTENT_TYPE_LATEST)
