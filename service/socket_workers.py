"""Warm worker processes driven from the event loop over one socket each: no threads.

:class:`SocketWorkerPool` is the light lane's pool (:mod:`service.execution`).
It keeps the guarantees of :class:`service.workers.WorkerPool` (a job runs in
a process that can be stopped; past its timeout or on a cancel the process is
killed, its CPU released at once, and a fresh worker takes its place) at a
fraction of pebble's cost per job: a job is one frame sent and one frame
received on a Unix socket pair, awaited by the event loop itself.  pebble
hands each job through a shared pipe, a lock, an acknowledgement and three
manager threads; on the report example that cost about 0.3 ms of the main
process's CPU per request (docs/benchmarks.md).

A frame is an 8-byte big-endian length and a pickle.  The answer's pickle is
``(True, WorkerAnswer)`` or ``(False, exception)``.
"""

from __future__ import annotations

import asyncio
import contextlib
import multiprocessing
import os
import pickle
import signal
import socket
import struct
from collections import deque
from collections.abc import Callable
from multiprocessing.process import BaseProcess
from typing import Any

from service.logger import logger
from service.settings import Settings
from service.startup import ensure_forkserver
from service.workers import WorkerAnswer, _init_worker, call

_HEADER = struct.Struct("!Q")
SOCKET_BUFFER_BYTES = 1 << 20
"""Asked-for socket buffers: an answer of a few hundred kB goes in one or two writes
(the kernel caps it at ``net.core.wmem_max``)."""
JOIN_TIMEOUT_S = 1.0
"""How long a replacement waits for a killed worker to be reaped."""


class WorkerDied(Exception):
    """The worker running a job exited (killed from outside, out of memory, a crash)."""


def _receive_frame(sock: socket.socket) -> bytes | None:
    """One frame from a blocking socket; None at end of file."""
    head = sock.recv(_HEADER.size, socket.MSG_WAITALL)
    if len(head) < _HEADER.size:
        return None
    (size,) = _HEADER.unpack(head)
    payload = sock.recv(size, socket.MSG_WAITALL) if size else b""
    return payload if len(payload) == size else None


def _answer_frame(ok: bool, answer: object) -> bytes:
    try:
        return pickle.dumps((ok, answer), protocol=pickle.HIGHEST_PROTOCOL)
    except Exception as exc:  # an unpicklable value or error: say what it was
        error = RuntimeError(f"the worker's answer could not be pickled: {exc!r} ({answer!r})")
        return pickle.dumps((False, error), protocol=pickle.HIGHEST_PROTOCOL)


def serve(sock: socket.socket, settings: Settings, nice: int) -> None:
    """Live as a worker: initialise like a pebble worker, then answer jobs until end of file."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the terminal's Ctrl-C is the server's
    _init_worker(settings, nice)
    with sock:
        while (frame := _receive_frame(sock)) is not None:
            function, args = pickle.loads(frame)
            try:
                payload = _answer_frame(True, call(function, args))
            except Exception as exc:
                payload = _answer_frame(False, exc)
            sock.sendmsg([_HEADER.pack(len(payload)), payload])


class _Worker:
    """One worker process and the server's end of its socket (non-blocking)."""

    def __init__(self, process: BaseProcess, sock: socket.socket) -> None:
        self.process = process
        self.sock = sock

    def kill(self) -> None:
        """Stop the process at once (SIGKILL) and close the socket."""
        with contextlib.suppress(OSError, ValueError, AttributeError):
            self.process.kill()
        self.sock.close()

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
    is killed and replaced in the background.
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
        """Start the workers now (otherwise at the first job).

        Call it from the event loop that will run the jobs, or from none.
        """
        if self._started:
            return
        with contextlib.suppress(RuntimeError):
            self._loop = asyncio.get_running_loop()
        self._started = True
        self._closed = False
        for _ in range(self.size):
            worker = self._spawn()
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
        frame = pickle.dumps((function, args), protocol=pickle.HIGHEST_PROTOCOL)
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
        loop = asyncio.get_running_loop()
        try:
            await loop.sock_sendall(worker.sock, _HEADER.pack(len(frame)) + frame)
            head = await self._read(loop, worker.sock, _HEADER.size)
            payload = await self._read(loop, worker.sock, _HEADER.unpack(head)[0])
        except OSError as exc:  # a worker killed while idle: broken pipe, reset
            raise WorkerDied(f"the worker process is gone ({exc})") from exc
        ok, answer = pickle.loads(payload)
        return bool(ok), answer

    @staticmethod
    async def _read(loop: asyncio.AbstractEventLoop, sock: socket.socket, size: int) -> bytearray:
        buffer = bytearray(size)
        view = memoryview(buffer)
        got = 0
        while got < size:
            count = await loop.sock_recv_into(sock, view[got:])
            if count == 0:
                raise WorkerDied("the worker process exited while computing")
            got += count
        return buffer

    async def _acquire(self) -> _Worker:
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
        return self._idle.pop()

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
        loop = asyncio.get_running_loop()

        def successor() -> _Worker | None:
            worker.reap()
            return None if self._closed else self._spawn()

        def done(future: asyncio.Future[_Worker | None]) -> None:
            self._replacing.discard(future)
            if future.cancelled():
                return
            if future.exception() is not None:  # the lane's jobs wait, then time out
                logger.error("a worker could not be started: %r", future.exception())
                return
            fresh = future.result()
            if fresh is not None:
                self._workers.add(fresh)
                self._release(fresh)

        replacement = loop.run_in_executor(None, successor)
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
