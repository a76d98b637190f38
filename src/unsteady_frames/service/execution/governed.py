"""A request's work under its budget: admission, a worker process, deadline, disconnect.

:class:`Executor` (one per app, ``app.state.executor``) runs a plain function
of :mod:`unsteady_frames.service.execution.jobs` for a route::

    body = await run_governed(http_request, cost, analysis_bytes, request, settings, media)

- The budget is ``UNSTEADY_FRAMES_REQUEST_TIMEOUT_S`` from the request's
  arrival (queueing included).  Past it the worker running the job is
  terminated and the answer is 503 ``computation-timeout`` with
  ``Retry-After``.
- The job waits for a slot of its lane (:mod:`unsteady_frames.service.execution.admission`); a full
  queue is 503 ``server-busy``.
- When the client disconnects, the worker is terminated and nothing is
  answered (the access log shows 499).
- Long answers are spooled: the worker writes the body to a file a series at
  a time, and the route streams the file
  (:func:`unsteady_frames.service.execution.spooling.spooled_response`).
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import shutil
import tempfile
import time
import uuid
from collections.abc import Awaitable, Callable
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from fastapi import FastAPI, Request
from pebble import ProcessExpired
from starlette.responses import Response
from starlette.types import Receive, Scope

from unsteady_frames.core.warm import warm_up as warm_up_kernels
from unsteady_frames.service.errors.catalogue import (
    COMPUTATION_TIMEOUT,
    COMPUTATION_TOO_LARGE,
    SERVER_BUSY,
)
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.execution.admission import Lane
from unsteady_frames.service.execution.cost import Cost
from unsteady_frames.service.execution.pool import WorkerAnswer, WorkerPool
from unsteady_frames.service.execution.socket_pool import SocketWorkerPool, WorkerDied
from unsteady_frames.service.execution.spooling import SpoolLedger
from unsteady_frames.service.execution.warmup import analyse_report_example
from unsteady_frames.service.ops.logger import logger
from unsteady_frames.service.ops.metrics import record_samples, record_worker_cache
from unsteady_frames.service.ops.refusals import refuse
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.compression import EncodedBody, accepts_gzip, gzip_job

LIGHT_WORKERS = 1
"""Workers of the light lane: small requests never wait for a heavy one to finish."""
HEAVY_NICE = 10
"""Scheduling niceness of the heavy lane's workers: on a busy machine the light
lane's short jobs get the CPU first, so a burst of large requests does not
starve small ones."""
LIGHT_QUEUE_FACTOR = 4
"""The light lane queues this many times UNSTEADY_FRAMES_QUEUE_SIZE (its jobs are short)."""
GRACE_S = 0.5
"""How long past the budget the route waits for the pool's own timeout to fire."""
WARM_UP_TIMEOUT_S = 120.0
"""Longest a lane's warm-up job may take, the wait for its worker included (the forkserver's
preload compiles the kernels without a disk cache: ~7 s idle, over 60 s on a busy machine)."""
WORKER_FAILURES: tuple[type[BaseException], ...] = (
    ProcessExpired,
    WorkerDied,
    BrokenProcessPool,
    EOFError,
    ConnectionError,
)
"""What a job raises when its worker, its pool or the forkserver died under it."""
SUPERVISE_INTERVAL_S = 0.25
"""How often the supervisor checks that each lane can take work."""
STARTED_KEY = "unsteady_frames.started"
"""The request's arrival (``time.monotonic()``) in the scope: its budget starts there.

Set by :class:`unsteady_frames.service.api.middleware.RequestContextMiddleware`."""
CLIENT_CLOSED_REQUEST = 499
"""Status logged for a request whose client left before the answer (nginx's code)."""


class ClientDisconnected(Exception):
    """The client went away while its request was computing; the work was stopped."""


def started_at(scope: Scope) -> float:
    """When the request arrived (monotonic seconds); now if no middleware recorded it."""
    value = scope.get(STARTED_KEY)
    return value if isinstance(value, float) else time.monotonic()


async def _disconnected(receive: Receive) -> None:
    """Return when the client has gone (the body was read before: nothing else comes)."""
    while True:
        message = await receive()
        if message["type"] == "http.disconnect":
            return


class Executor:
    """The two admission lanes, each with its own worker pool, and the spool directory.

    Heavy lane: ``UNSTEADY_FRAMES_MAX_CONCURRENT`` slots and as many pebble
    workers, at a lower CPU priority.  Light lane: :data:`LIGHT_WORKERS`
    workers of a :class:`~unsteady_frames.service.execution.socket_pool.SocketWorkerPool`, whose
    per-job cost is a fraction of pebble's (short jobs are dominated by it).
    """

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        slots = settings.concurrency
        self.heavy_pool = WorkerPool(slots, settings, nice=HEAVY_NICE)
        self.light_pool = SocketWorkerPool(LIGHT_WORKERS, settings)
        retry = max(1.0, settings.request_timeout_s / 2)
        self.heavy = Lane("heavy", slots, settings.queue_size, retry)
        self.light = Lane("light", LIGHT_WORKERS, LIGHT_QUEUE_FACTOR * settings.queue_size, retry)
        self._spool_dir: str | None = None
        self.spool = SpoolLedger(settings.max_spool_mb)
        """Bytes of this process's spool files, against UNSTEADY_FRAMES_MAX_SPOOL_MB."""
        self._supervisor: asyncio.Task[None] | None = None
        self.unready: tuple[str, ...] = ("light", "heavy")
        """The lanes that could not take work at the supervisor's last look."""

    def start(self) -> None:
        """Start both worker pools and, in the running event loop, their supervisor.

        A lane whose workers fail to start (a forkserver that died while it
        imported the numeric stack) is logged and started again by the
        supervisor: start-up never fails for it.
        """
        for name, pool in (("light", self.light_pool), ("heavy", self.heavy_pool)):
            try:
                pool.start()
            except Exception:
                logger.exception("%s lane: its workers could not be started; retrying", name)
        with contextlib.suppress(RuntimeError):  # no running loop: nobody to supervise for
            self._supervisor = asyncio.get_running_loop().create_task(self._supervise())

    async def _supervise(self) -> None:
        """Every :data:`SUPERVISE_INTERVAL_S`, replace dead workers and broken pools."""
        while True:
            try:
                unready = tuple(await self._heal())
            except Exception:  # never let the supervisor die: log, look again
                logger.exception("supervisor: checking the lanes failed")
                unready = ("light", "heavy")
            if unready != self.unready:  # a warning only when a lane was lost, not while starting
                log = logger.warning if set(unready) - set(self.unready) else logger.info
                log("lanes that cannot take work: %s", ", ".join(unready) or "none")
            self.unready = unready
            await asyncio.sleep(SUPERVISE_INTERVAL_S)

    async def _heal(self) -> list[str]:
        """Heal both lanes; the names of those that still cannot take work."""
        unready = []
        if not self.light_pool.heal():
            unready.append("light")
        if not await asyncio.to_thread(self.heavy_pool.heal):
            unready.append("heavy")
        return unready

    def check(self) -> str:
        """Warm both lanes (the warm-up calls it); the kernels' backend and compile count.

        The light lane's worker analyses the report's example
        (:func:`unsteady_frames.service.execution.warmup.analyse_report_example`: its error, if any,
        is raised here), and a heavy lane's worker loads the kernels.
        """
        kernels = self.light_pool.call_from_thread(
            analyse_report_example, (self.settings,), timeout=WARM_UP_TIMEOUT_S
        )
        job = self.heavy_pool.submit(warm_up_kernels, (), timeout=WARM_UP_TIMEOUT_S)
        job.result(timeout=WARM_UP_TIMEOUT_S)
        assert isinstance(kernels, str)
        return kernels

    def close(self) -> None:
        """Stop the supervisor and both worker pools; remove the spool directory."""
        if self._supervisor is not None:
            self._supervisor.cancel()
            self._supervisor = None
        self.light_pool.close()
        self.heavy_pool.close()
        if self._spool_dir is not None:
            shutil.rmtree(self._spool_dir, ignore_errors=True)
            self._spool_dir = None

    def spool_path(self, suffix: str) -> str:
        """Return a fresh file name in this app's spool directory."""
        if self._spool_dir is None:
            self._spool_dir = tempfile.mkdtemp(prefix="unsteady-frames-spool-")
        return os.path.join(self._spool_dir, f"{uuid.uuid4().hex}{suffix}")

    async def run(
        self, http_request: Request, cost: Cost, function: Callable[..., Any], *args: Any
    ) -> Any:
        """``function(*args)`` in a worker, under the request's budget and lane.

        The client's disconnect is watched from the start, queueing included:
        a request whose client left never takes a slot, and a running job is
        terminated.  The work runs in the request's own task; the watcher
        cancels that task when the client goes (one task per request, not two
        and an ``asyncio.wait``: about 30 us of CPU less on the report example).
        """
        task = asyncio.current_task()
        assert task is not None
        state = {"gone": False, "finished": False}

        def client_gone(watcher: asyncio.Future[None]) -> None:
            if state["finished"] or watcher.cancelled() or watcher.exception() is not None:
                return
            state["gone"] = True
            task.cancel()

        gone = asyncio.ensure_future(_disconnected(http_request.receive))
        gone.add_done_callback(client_gone)
        try:
            return await self._admitted(http_request, cost, function, args)
        except asyncio.CancelledError:
            if not state["gone"]:
                raise
            task.uncancel()  # the cancel was ours: the client left
            raise ClientDisconnected() from None
        finally:
            state["finished"] = True
            gone.cancel()

    async def _admitted(
        self, http_request: Request, cost: Cost, function: Callable[..., Any], args: tuple[Any, ...]
    ) -> Any:
        deadline = started_at(http_request.scope) + self.settings.request_timeout_s
        lane = self.heavy if cost.heavy else self.light
        async with lane.slot(deadline - time.monotonic()):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                self._timeout("waiting for a computation slot")
            if not cost.heavy:
                return await self._outcome(self.light_pool.run(function, args, remaining))
            future = self.heavy_pool.submit(function, args, remaining)
            result = asyncio.wrap_future(future)
            try:
                await asyncio.wait_for(asyncio.shield(result), timeout=remaining + GRACE_S)
            except TimeoutError:
                if not result.done():  # the pool's own timeout did not fire: stop it here
                    self._timeout("computing")
            except Exception:  # the job's own error, read from the future below
                pass
            finally:
                if not result.done():
                    result.cancel()
            return await self._outcome(result)

    async def _outcome(self, job: Awaitable[WorkerAnswer]) -> Any:
        """Return the job's value; answer its timeout, refusal or death as a problem."""
        try:
            answer = await job
            record_worker_cache(answer.cache_hits, answer.cache_misses)
            return answer.value
        except TimeoutError:
            self._timeout("computing")
        except ApiProblem as problem:
            if problem.kind == COMPUTATION_TOO_LARGE:  # a copy, unpickled
                refuse(COMPUTATION_TOO_LARGE, problem.detail, problem.errors)
            raise
        except WORKER_FAILURES as exc:
            logger.error("worker process died (%s) while computing a request", exc)
            refuse(
                SERVER_BUSY,
                "The worker computing this request stopped unexpectedly (out of memory?); "
                "retry later.",
                retry_after_s=self.settings.request_timeout_s,
            )

    def _timeout(self, doing: str) -> None:
        budget = self.settings.request_timeout_s
        refuse(
            COMPUTATION_TIMEOUT,
            f"The request ran past its budget of {budget:g} s while {doing} "
            "(UNSTEADY_FRAMES_REQUEST_TIMEOUT_S); the work was stopped. Ask for less "
            "(fewer samples, simpler expressions, fewer data rows) or retry later.",
            retry_after_s=budget,
        )


def executor_of(http_request: Request) -> Executor:
    """Return the executor of the app serving ``http_request``."""
    executor = http_request.app.state.executor
    assert isinstance(executor, Executor)
    return executor


async def run_governed(
    http_request: Request, cost: Cost, function: Callable[..., Any], *args: Any
) -> Any:
    """Run ``function(*args)`` under the budget, lane and cancellation of ``http_request``.

    Its grid's samples are counted in the metrics once it succeeded.
    """
    value = await executor_of(http_request).run(http_request, cost, function, *args)
    record_samples(cost.samples)
    return value


async def run_governed_body(
    http_request: Request, cost: Cost, function: Callable[..., bytes], *args: Any
) -> EncodedBody:
    """Run a job whose value is the answer's bytes, as :func:`run_governed` does.

    The bytes are gzip-compressed in the worker when the client accepts gzip,
    so the event loop only sends them.
    """
    if accepts_gzip(http_request.headers):
        body = await run_governed(http_request, cost, gzip_job, function, *args)
        assert isinstance(body, EncodedBody)
        return body
    return EncodedBody(await run_governed(http_request, cost, function, *args))


async def _client_gone(request: Request, exc: Exception) -> Response:
    return Response(status_code=CLIENT_CLOSED_REQUEST)


def install_executor(app: FastAPI, settings: Settings) -> Executor:
    """Give ``app`` its executor and the handler of :class:`ClientDisconnected`."""
    executor = Executor(settings)
    app.state.executor = executor
    app.add_exception_handler(ClientDisconnected, _client_gone)
    return executor
