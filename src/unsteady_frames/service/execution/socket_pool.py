"""Warm worker processes driven from the event loop over one socket each: no threads.

:class:`SocketWorkerPool` is the light lane's pool
(:mod:`unsteady_frames.service.execution.governed`).
It keeps the guarantees of :class:`unsteady_frames.service.execution.pool.WorkerPool` (a job runs in
a process that can be stopped; past its timeout or on a cancel the process is
killed, its CPU released at once, and a fresh worker takes its place) at a
fraction of pebble's cost per job: a job is one frame sent and one frame
received on a Unix socket pair, awaited by the event loop itself.  pebble
hands each job through a shared pipe, a lock, an acknowledgement and three
manager threads; on the report example that cost about 0.3 ms of the main
process's CPU per request (docs/benchmarks.md).

The frames and the worker's loop are in
:mod:`unsteady_frames.service.execution.socket_worker`; the server reads each answer's
frame straight into one buffer (:class:`_Channel`, a buffered
protocol whose socket stays registered with the event loop: no
registration per read, unlike ``loop.sock_recv``).
"""

from __future__ import annotations

import asyncio
import contextlib
import multiprocessing
import os
import pickle
import socket
from collections import deque
from collections.abc import Callable
from multiprocessing.process import BaseProcess
from typing import Any, cast

from unsteady_frames.service.execution.pool import WorkerAnswer
from unsteady_frames.service.execution.socket_worker import (
    FRAME_HEADER,
    POOL_SETTINGS,
    SOCKET_BUFFER_BYTES,
    serve,
    with_raw,
)
from unsteady_frames.service.ops.logger import logger
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.ops.startup import ensure_forkserver

JOIN_TIMEOUT_S = 1.0
"""How long a replacement waits for a killed worker to be reaped."""


class WorkerDied(Exception):
    """The worker running a job exited (killed from outside, out of memory, a crash)."""


class _Channel(asyncio.BufferedProtocol):
    """The server's end of a worker's socket: reads each answer's frame into one buffer.

    :meth:`expect` returns the future of the next frame, ``(pickle, raw
    bytes)``; it fails with :class:`WorkerDied` when the socket closes first.
    """

    def __init__(self) -> None:
        self.transport: asyncio.Transport | None = None
        self._head = bytearray(FRAME_HEADER.size)
        self._buffer = self._head
        self._got = 0
        self._pickle_size = -1  # -1: reading a header
        self._answer: asyncio.Future[tuple[memoryview, memoryview]] | None = None
        self._lost: WorkerDied | None = None

    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        """Keep the transport (to write jobs, and to abort)."""
        self.transport = cast(asyncio.Transport, transport)  # uvloop's is not a subclass

    def get_buffer(self, sizehint: int) -> memoryview:
        """Return the rest of the header, or of the frame, to read into."""
        return memoryview(self._buffer)[self._got :]

    def buffer_updated(self, nbytes: int) -> None:
        """Count what was read; a complete frame resolves the pending answer."""
        self._got += nbytes
        if self._got < len(self._buffer):
            return
        if self._pickle_size < 0:
            size, raw = FRAME_HEADER.unpack(self._head)
            self._pickle_size, self._buffer, self._got = size, bytearray(size + raw), 0
            if size + raw:
                return
        view = memoryview(self._buffer)
        frame = (view[: self._pickle_size], view[self._pickle_size :])
        self._buffer, self._got, self._pickle_size = self._head, 0, -1
        if self._answer is not None and not self._answer.done():
            self._answer.set_result(frame)

    def eof_received(self) -> bool:
        """Close on end of file (the worker exited)."""
        return False

    def connection_lost(self, exc: Exception | None) -> None:
        """Fail the pending answer: the worker is gone."""
        why = f" ({exc})" if exc else ""
        self._lost = WorkerDied(f"the worker process exited while computing{why}")
        if self._answer is not None and not self._answer.done():
            self._answer.set_exception(self._lost)

    def expect(self) -> asyncio.Future[tuple[memoryview, memoryview]]:
        """Return the future of the next answer's frame.

        Raises
        ------
        WorkerDied
            The socket has closed already.
        """
        if self._lost is not None or self.transport is None or self.transport.is_closing():
            raise self._lost or WorkerDied("the worker process is gone")
        self._answer = asyncio.get_running_loop().create_future()
        return self._answer


class _Worker:
    """One worker process and the server's end of its socket (non-blocking)."""

    def __init__(self, process: BaseProcess, sock: socket.socket) -> None:
        self.process = process
        self.sock = sock
        self.channel: _Channel | None = None

    async def attach(self) -> _Channel:
        """Return the channel of the socket, made on first use (in the event loop)."""
        if self.channel is None:
            loop = asyncio.get_running_loop()
            _, self.channel = await loop.create_unix_connection(_Channel, sock=self.sock)
        return self.channel

    def kill(self) -> None:
        """Stop the process at once (SIGKILL) and close the socket."""
        with contextlib.suppress(OSError, ValueError, AttributeError):
            self.process.kill()
        transport = self.channel.transport if self.channel is not None else None
        if transport is not None:
            try:
                transport.abort()  # closes the socket (the transport owns it)
                return
            except RuntimeError:  # its event loop is closed
                pass
        with contextlib.suppress(OSError):
            self.sock.close()

    def alive(self) -> bool:
        """Whether the process still runs.

        False too once the forkserver that started it died: its exit status would
        be lost with it, so such a worker is replaced (closing its socket ends it).
        """
        try:
            return bool(self.process.is_alive())
        except (OSError, ValueError, AssertionError):
            return False

    def reap(self) -> None:
        """Wait briefly for the killed process and free its handle (blocking: in a thread)."""
        with contextlib.suppress(OSError, ValueError, AssertionError):
            self.process.join(JOIN_TIMEOUT_S)
            if self.process.exitcode is not None:
                self.process.close()


class SocketWorkerPool:
    """``size`` warm worker processes (niceness ``nice``) from the forkserver.

    :meth:`run` is a coroutine of the event loop that serves the app; jobs
    beyond ``size`` wait for a free worker (the admission lane in front keeps
    them to ``size``).  A worker whose job timed out, was cancelled or died
    is killed and replaced in the background; :meth:`heal` (the executor's
    supervisor calls it) replaces idle workers that died and starts again any
    that could not be started.
    """

    def __init__(self, size: int, settings: Settings, nice: int = 0) -> None:
        self.size = size
        self.nice = nice
        self._settings = settings
        self._idle: list[_Worker] = []
        self._workers: set[_Worker] = set()
        self._waiting: deque[asyncio.Future[None]] = deque()
        self._replacing: set[asyncio.Future[_Worker | None]] = set()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._started = False
        self._closed = False

    def _spawn(self) -> _Worker:
        """Start one worker (blocking for a few ms: the forkserver forks it)."""
        context = multiprocessing.get_context("forkserver")
        ensure_forkserver()  # already running when the command started it early
        ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        for end in (ours, theirs):
            with contextlib.suppress(OSError):
                end.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, SOCKET_BUFFER_BYTES)
                end.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, SOCKET_BUFFER_BYTES)
        process = context.Process(
            target=serve, args=(theirs, self._settings, self.nice), daemon=True
        )
        try:
            process.start()
        finally:
            theirs.close()
        ours.setblocking(False)
        return _Worker(process, ours)

    def start(self) -> None:
        """Start the workers (otherwise at the first job); in an event loop, without blocking.

        Call it from the event loop that will run the jobs, or from none.  In a
        loop the workers start in threads (:meth:`_top_up`): a worker's start
        waits for the forkserver's preload, which compiles the kernels when
        numba's disk cache is cold, and the loop must answer ``/healthz``
        meanwhile.  From no loop they start here, one after the other.
        """
        if self._started:
            return
        with contextlib.suppress(RuntimeError):
            self._loop = asyncio.get_running_loop()
        self._started = True
        self._closed = False
        if self._loop is not None:
            self._top_up()  # a failed start is logged; heal starts it again
            return
        for _ in range(self.size - len(self._workers)):
            worker = self._spawn()  # may raise (the forkserver failed): heal tries again
            self._workers.add(worker)
            self._idle.append(worker)

    async def run(
        self, function: Callable[..., Any], args: tuple[Any, ...], timeout: float
    ) -> WorkerAnswer:
        """Run ``function(*args)`` in a worker, stopped after ``timeout`` seconds.

        The timeout counts the wait for a free worker too.

        Raises
        ------
        TimeoutError
            Past ``timeout``; the worker was killed.
        WorkerDied
            The worker exited before it answered.
        Exception
            The job's own error, as the worker raised it (an ApiProblem for a
            core error).
        """
        if not self._started:
            self.start()
        self._loop = asyncio.get_running_loop()
        own = self._settings
        args = tuple(POOL_SETTINGS if arg is own else arg for arg in args)
        job = pickle.dumps((function, args), protocol=pickle.HIGHEST_PROTOCOL)
        frame = FRAME_HEADER.pack(len(job), 0) + job
        async with asyncio.timeout(max(timeout, 0.01)):
            worker = await self._acquire()
            try:
                ok, answer = await self._exchange(worker, frame)
            except BaseException:  # timeout, cancel (client gone), death: never reuse it
                self._replace(worker)
                raise
            self._release(worker)
        if not ok:
            raise answer
        assert isinstance(answer, WorkerAnswer)
        return answer

    async def _exchange(self, worker: _Worker, frame: bytes) -> tuple[bool, Any]:
        channel = await worker.attach()
        answer = channel.expect()
        assert channel.transport is not None
        channel.transport.write(frame)
        pickled, raw = await answer
        ok, meta = pickle.loads(pickled)
        return bool(ok), with_raw(meta, bytes(raw)) if raw else meta

    async def _acquire(self) -> _Worker:
        while True:
            while not self._idle:
                if self._closed:
                    raise WorkerDied("the worker pool is closed")
                waiter = asyncio.get_running_loop().create_future()
                self._waiting.append(waiter)
                try:
                    await waiter
                finally:
                    with contextlib.suppress(ValueError):
                        self._waiting.remove(waiter)
            worker = self._idle.pop()
            if worker.alive():  # one poll of its sentinel: a few microseconds
                return worker
            self._replace_dead(worker)

    def _replace_dead(self, worker: _Worker) -> None:
        logger.warning(
            "light lane: worker %s died while idle; starting another", worker.process.pid
        )
        self._replace(worker)

    def heal(self) -> bool:
        """Replace dead idle workers, start missing ones; whether one can take work.

        Runs in the event loop.  A busy worker's death is found by its job
        (:class:`WorkerDied`), which replaces it.
        """
        if not self._started or self._closed:
            return False
        for worker in [worker for worker in self._idle if not worker.alive()]:
            self._idle.remove(worker)
            self._replace_dead(worker)
        self._top_up()
        return any(worker.alive() for worker in self._workers)

    def _release(self, worker: _Worker) -> None:
        if self._closed:
            worker.kill()
            self._workers.discard(worker)
            return
        self._idle.append(worker)
        while self._waiting:
            waiter = self._waiting.popleft()
            if not waiter.done():
                waiter.set_result(None)
                break

    def _replace(self, worker: _Worker) -> None:
        """Kill ``worker`` now; start its successor in a thread, then make it idle."""
        worker.kill()
        self._workers.discard(worker)

        def successor() -> _Worker | None:
            worker.reap()
            return None if self._closed else self._spawn()

        self._start_in_thread(successor)

    def _top_up(self) -> None:
        """Start workers in threads until ``size`` run or are starting."""
        for _ in range(self.size - len(self._workers) - len(self._replacing)):
            self._start_in_thread(lambda: None if self._closed else self._spawn())

    def _start_in_thread(self, make: Callable[[], _Worker | None]) -> None:
        """Run ``make`` in a thread; the worker it returns joins the idle ones."""

        def done(future: asyncio.Future[_Worker | None]) -> None:
            self._replacing.discard(future)
            if future.cancelled():
                return
            if future.exception() is not None:  # heal starts it again; jobs wait meanwhile
                logger.error("light lane: a worker could not be started: %r", future.exception())
                return
            fresh = future.result()
            if fresh is not None:
                self._workers.add(fresh)
                self._release(fresh)

        replacement = asyncio.get_running_loop().run_in_executor(None, make)
        self._replacing.add(replacement)
        replacement.add_done_callback(done)

    def call_from_thread(
        self, function: Callable[..., Any], args: tuple[Any, ...], timeout: float = 60.0
    ) -> Any:
        """Run ``function(*args)`` in a worker from another thread (the warm-up); its value."""
        loop = self._loop
        if loop is None:
            raise RuntimeError("the pool was not started from an event loop")
        future = asyncio.run_coroutine_threadsafe(self.run(function, args, timeout), loop)
        return future.result(timeout + 1.0).value

    def check(self, timeout: float = 60.0) -> int:
        """Run a trivial job from another thread: the pid of a worker."""
        value = self.call_from_thread(_pid, (), timeout)
        assert isinstance(value, int)
        return value

    def close(self) -> None:
        """Kill every worker, idle or busy (a running job's await fails)."""
        self._closed = True
        self._started = False
        workers, self._workers = list(self._workers), set()
        for worker in workers:
            worker.kill()
        for worker in workers:
            worker.reap()
        self._idle.clear()
        for waiter in self._waiting:
            if not waiter.done():
                waiter.set_result(None)


def _pid() -> int:
    return os.getpid()
