"""The light lane's pool (:class:`service.execution.socket_pool.SocketWorkerPool`) on its own.

Each case runs real worker processes from the forkserver and checks what the
executor relies on: values and errors come back, a job past its timeout or
cancelled (the client left) kills its worker at once, a dead worker is a
:class:`WorkerDied`, and in every case a fresh worker takes the next job.
Every case runs on asyncio's own event loop and on uvloop's (the server's:
uvicorn picks it), whose transports are not asyncio's classes.
"""

from __future__ import annotations

import asyncio
import gzip
import os
import time
from collections.abc import Awaitable, Callable, Iterator

import psutil
import pytest
import uvloop

from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.execution.jobs import analysis_bytes
from unsteady_frames.service.execution.socket_pool import SocketWorkerPool, WorkerDied
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.compression import EncodedBody, gzip_job
from unsteady_frames.service.schemas.requests import AnalysisRequest

SETTINGS = Settings()
GONE_WITHIN_S = 1.0


@pytest.fixture(autouse=True, params=["asyncio", "uvloop"])
def event_loop_kind(request: pytest.FixtureRequest) -> Iterator[str]:
    """Run the case's ``asyncio.run`` on asyncio's loop, then on uvloop's."""
    before = asyncio.get_event_loop_policy()
    if request.param == "uvloop":
        asyncio.set_event_loop_policy(uvloop.EventLoopPolicy())
    try:
        yield str(request.param)
    finally:
        asyncio.set_event_loop_policy(before)


@pytest.fixture
def pool() -> Iterator[SocketWorkerPool]:
    """One worker at niceness 10 (which skips the report's warm-up compile, not needed here)."""
    workers = SocketWorkerPool(1, SETTINGS, nice=10)
    yield workers
    workers.close()


def scenario(pool: SocketWorkerPool, steps: Callable[[SocketWorkerPool], Awaitable[None]]) -> None:
    """Run ``steps`` in one event loop, as the app's lifespan and requests share one."""

    async def main() -> None:
        pool.start()
        await steps(pool)

    asyncio.run(main())


async def worker_pid(pool: SocketWorkerPool) -> int:
    pid = (await pool.run(os.getpid, (), 30.0)).value
    assert isinstance(pid, int)
    return pid


def assert_gone(pid: int) -> None:
    deadline = time.monotonic() + GONE_WITHIN_S
    while time.monotonic() < deadline:
        try:
            if psutil.Process(pid).status() == psutil.STATUS_ZOMBIE:
                return
        except psutil.NoSuchProcess:
            return
        time.sleep(0.02)
    raise AssertionError(f"worker {pid} still running {GONE_WITHIN_S} s after it was stopped")


def test_a_value_comes_back_from_another_process(pool: SocketWorkerPool) -> None:
    async def steps(p: SocketWorkerPool) -> None:
        assert (await p.run(divmod, (17, 5), 30.0)).value == (3, 2)
        assert await worker_pid(p) != os.getpid()

    scenario(pool, steps)


def test_the_jobs_error_is_raised_and_the_worker_kept(pool: SocketWorkerPool) -> None:
    async def steps(p: SocketWorkerPool) -> None:
        before = await worker_pid(p)
        with pytest.raises(ValueError, match="invalid literal"):
            await p.run(int, ("x",), 30.0)
        assert await worker_pid(p) == before

    scenario(pool, steps)


def test_the_jobs_error_carries_the_workers_traceback(pool: SocketWorkerPool) -> None:
    async def steps(p: SocketWorkerPool) -> None:
        with pytest.raises(ValueError, match="invalid literal") as caught:
            await p.run(int, ("x",), 30.0)
        (note,) = caught.value.__notes__
        assert note.startswith("In the light-lane worker:\nTraceback (most recent call last):")
        assert "ValueError: invalid literal" in note

    scenario(pool, steps)


def test_a_job_past_its_timeout_kills_its_worker(pool: SocketWorkerPool) -> None:
    async def steps(p: SocketWorkerPool) -> None:
        before = await worker_pid(p)
        started = time.monotonic()
        with pytest.raises(TimeoutError):
            await p.run(time.sleep, (30.0,), 0.3)
        assert time.monotonic() - started < 0.3 + GONE_WITHIN_S
        assert_gone(before)
        assert await worker_pid(p) not in (before, os.getpid())  # a fresh worker took over

    scenario(pool, steps)


def test_a_cancelled_job_kills_its_worker(pool: SocketWorkerPool) -> None:
    async def steps(p: SocketWorkerPool) -> None:
        before = await worker_pid(p)
        job = asyncio.ensure_future(p.run(time.sleep, (30.0,), 60.0))
        await asyncio.sleep(0.3)
        job.cancel()
        with pytest.raises(asyncio.CancelledError):
            await job
        assert_gone(before)
        assert await worker_pid(p) != before

    scenario(pool, steps)


def test_a_worker_that_dies_is_worker_died_and_replaced(pool: SocketWorkerPool) -> None:
    async def steps(p: SocketWorkerPool) -> None:
        before = await worker_pid(p)
        with pytest.raises(WorkerDied):
            await p.run(os._exit, (3,), 30.0)
        assert await worker_pid(p) != before

    scenario(pool, steps)


def test_a_waiting_job_keeps_its_timeout(pool: SocketWorkerPool) -> None:
    async def steps(p: SocketWorkerPool) -> None:
        busy = asyncio.ensure_future(p.run(time.sleep, (0.5,), 30.0))
        await asyncio.sleep(0.05)
        with pytest.raises(TimeoutError):  # the only worker is busy for longer than this
            await p.run(os.getpid, (), 0.2)
        assert (await busy).value is None

    scenario(pool, steps)


def test_problems_come_back_as_problems(pool: SocketWorkerPool) -> None:
    request = AnalysisRequest.model_validate(
        {"mothership": {"position": ["t", "t**2", "sin("]}, "mav": {"position": ["1", "0", "0"]}}
    )

    async def steps(p: SocketWorkerPool) -> None:
        with pytest.raises(ApiProblem) as caught:
            await p.run(analysis_bytes, (request, SETTINGS, "application/json"), 30.0)
        assert caught.value.kind.status == 422
        assert caught.value.errors[0].field == "mothership.position[2]"

    scenario(pool, steps)


def test_gzip_job_compresses_large_bodies_only(pool: SocketWorkerPool) -> None:
    async def steps(p: SocketWorkerPool) -> None:
        large = (await p.run(gzip_job, (bytes, 5000), 30.0)).value
        assert isinstance(large, EncodedBody)
        assert large.headers["Content-Encoding"] == "gzip"
        assert gzip.decompress(large.content) == bytes(5000)
        assert large.merged_headers({"Vary": "Accept"})["Vary"] == "Accept, Accept-Encoding"
        small = (await p.run(gzip_job, (bytes, 10), 30.0)).value
        assert small == EncodedBody(bytes(10))
        assert small.merged_headers({"Vary": "Accept"}) == {"Vary": "Accept"}

    scenario(pool, steps)


def _constant(value: object) -> object:
    return value


@pytest.mark.parametrize("size", [0, 1, 300_000])
def test_bytes_answers_come_back_whole(pool: SocketWorkerPool, size: int) -> None:
    """Bytes travel beside the answer's pickle, raw: empty, short and long ones arrive equal."""
    body = os.urandom(size)
    encoded = EncodedBody(body, {"Content-Encoding": "gzip"})

    async def steps(p: SocketWorkerPool) -> None:
        answer = await p.run(_constant, (body,), 30.0)
        assert type(answer.value) is bytes
        assert answer.value == body
        again = await p.run(_constant, (encoded,), 30.0)
        assert again.value == encoded
        assert type(again.value.content) is bytes
        assert (await p.run(_constant, ([body, size],), 30.0)).value == [body, size]

    scenario(pool, steps)


def _settings_field(settings: Settings, name: str) -> object:
    return getattr(settings, name)


def test_the_pools_settings_reach_the_job_as_the_workers_copy() -> None:
    """The pool's own settings are not pickled with each job; the job still gets them."""
    own = Settings(max_samples=1234)
    workers = SocketWorkerPool(1, own, nice=10)
    other = Settings(max_samples=4321)

    async def steps(p: SocketWorkerPool) -> None:
        assert (await p.run(_settings_field, (own, "max_samples"), 30.0)).value == 1234
        assert (await p.run(_settings_field, (other, "max_samples"), 30.0)).value == 4321

    try:
        scenario(workers, steps)
    finally:
        workers.close()
