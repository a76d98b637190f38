"""Long-lived worker processes where a request's work can be stopped.

Symbolic differentiation, lambdify and fits cannot be interrupted from
another thread; a process can.  :class:`WorkerPool` keeps warm workers
(pebble's ``ProcessPool``, started from a forkserver that has imported the
numeric stack, each worker having compiled the report's example), runs one
job per worker, and on a timeout or a cancel terminates the worker that runs
it: its CPU is released at once and a fresh worker takes its place.

pebble replaces a worker that dies while it runs a job, but a worker that
dies idle (or the forkserver, which takes every worker's exit status with it)
leaves its pool broken for good: every later job fails at once.
:meth:`WorkerPool.heal` finds such a pool and builds a new one; the executor's
supervisor calls it every fraction of a second, and :meth:`WorkerPool.submit`
before each job.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import multiprocessing
import os
import threading
from collections.abc import Callable
from concurrent.futures import Future
from dataclasses import dataclass
from typing import Any, ClassVar, cast

from pebble import ProcessPool

from unsteady_frames.core.errors import UnsteadyFramesError
from unsteady_frames.core.expressions.trajectory import compile_cache_info
from unsteady_frames.core.warm import warm_up as warm_up_kernels
from unsteady_frames.service.errors.table import core_problem
from unsteady_frames.service.ops.logger import logger
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.ops.startup import ensure_forkserver


def init_worker(settings: Settings, nice: int) -> None:
    """Prepare each new worker: lower its priority by ``nice``, warm the light lane.

    A worker of normal priority (the light lane's, where the report's example runs)
    compiles that example, so its first request is warm.
    """
    _fixed_mmap_threshold()
    try:
        warm_up_kernels()  # every worker: the JIT's code, from numba's disk cache
    except Exception:  # the request that needs them will say what is wrong
        pass
    if nice:
        os.nice(nice)
        return
    from unsteady_frames.service.execution.warmup import analyse_report_example

    try:
        analyse_report_example(settings)
    except Exception:  # the warm-up's own call of it, or the request, says what is wrong
        pass


def _libc_function(name: str) -> Callable[..., int] | None:
    library = ctypes.util.find_library("c")
    try:
        return getattr(ctypes.CDLL(library), name) if library else None
    except (OSError, AttributeError):  # not glibc
        return None


_TRIM = _libc_function("malloc_trim")
_MALLOPT = _libc_function("mallopt")
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD_BYTES = 256 * 1024
"""Allocations from this size up (numpy arrays of a long grid) get their own mapping,
returned to the system when freed.  glibc would otherwise raise the threshold after
the first large free, serve later arrays from the heap and keep it fragmented: a
worker's memory grew by 100 MB per large request."""


def _fixed_mmap_threshold() -> None:
    if _MALLOPT is not None:
        _MALLOPT(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)


TRIM_FREE_BYTES = 4 << 20
"""A worker hands freed heap back to the system (``malloc_trim``) after a job that left
more than this much of it free.  Trimming after every job cost a small job (the report
example) about 0.12 ms of system CPU: ten ``madvise`` calls, then some 70 page faults to
take the same pages back for the next job, which leaves no more free than it found."""


class _MallInfo2(ctypes.Structure):
    """glibc's ``struct mallinfo2`` (every field a ``size_t``, in bytes or counts)."""

    _fields_: ClassVar[list[tuple[str, type[ctypes.c_size_t]]]] = [
        (name, ctypes.c_size_t)
        for name in (
            "arena",
            "ordblks",
            "smblks",
            "hblks",
            "hblkhd",
            "usmblks",
            "fsmblks",
            "uordblks",
            "fordblks",
            "keepcost",
        )
    ]


def _mallinfo2() -> Callable[[], _MallInfo2] | None:
    function: Any = _libc_function("mallinfo2")  # glibc 2.33 and later
    if function is None:
        return None
    function.restype = _MallInfo2
    return cast("Callable[[], _MallInfo2]", function)


_MALLINFO2 = _mallinfo2()


def free_heap_bytes() -> int | None:
    """Bytes of freed memory the heap holds (glibc's ``fordblks``); None without ``mallinfo2``."""
    return None if _MALLINFO2 is None else int(_MALLINFO2().fordblks)


def trim_heap(free_before: int | None) -> None:
    """Give freed heap back to the system if the job left over :data:`TRIM_FREE_BYTES` free.

    ``free_before`` is :func:`free_heap_bytes` when the job started.  Without
    ``mallinfo2`` it always trims.
    """
    if _TRIM is None:
        return
    free_after = free_heap_bytes()
    if free_before is None or free_after is None or free_after - free_before > TRIM_FREE_BYTES:
        _TRIM(0)


@dataclass(frozen=True)
class WorkerAnswer:
    """A job's value, with the compile-cache hits and misses the job made (for metrics)."""

    value: Any
    cache_hits: int
    cache_misses: int


def call(function: Callable[..., Any], args: tuple[Any, ...]) -> WorkerAnswer:
    """Run ``function(*args)`` in a worker; core errors come back as problems (picklable).

    Afterwards the worker hands the memory the job freed back to the system
    (``malloc_trim``) when it is over :data:`TRIM_FREE_BYTES`: otherwise each
    worker would keep the peak of the largest job it ever ran.
    """
    hits, misses = compile_cache_info()
    free_before = free_heap_bytes()
    try:
        value = function(*args)
        after_hits, after_misses = compile_cache_info()
        return WorkerAnswer(value, after_hits - hits, after_misses - misses)
    except UnsteadyFramesError as exc:
        raise core_problem(exc) from None
    finally:
        # No gc.collect(): with SymPy loaded a full collection takes 0.1 s; refcounting
        # has already freed the job's arrays; trim_heap takes 1 us unless it trims.
        trim_heap(free_before)


class WorkerPool:
    """``size`` warm worker processes (niceness ``nice``), started on first use.

    ``submit`` returns a future; ``future.cancel()`` on a running job
    terminates its worker, and a job running past ``timeout`` seconds is
    terminated by the pool (the future raises :class:`TimeoutError`).
    """

    def __init__(self, size: int, settings: Settings, nice: int = 0) -> None:
        self.size = size
        self.nice = nice
        self._settings = settings
        self._pool: ProcessPool | None = None
        self._lock = threading.Lock()
        self._wanted = False  # started, and not closed since
        self.rebuilds = 0
        """How many times a broken pool was replaced by a new one."""

    def _started(self) -> ProcessPool:
        with self._lock:
            if self._pool is not None and not self._pool.active:
                self._discard_broken()
            if self._pool is None:
                context = multiprocessing.get_context("forkserver")
                ensure_forkserver()  # restarts a forkserver that died
                self._pool = ProcessPool(
                    max_workers=self.size,
                    context=context,
                    initializer=init_worker,
                    initargs=(self._settings, self.nice),
                )
            return self._pool

    def _discard_broken(self) -> None:
        """Drop the broken pool (its manager threads stopped in the background)."""
        broken, self._pool = self._pool, None
        assert broken is not None
        self.rebuilds += 1
        logger.warning(
            "heavy lane: the worker pool broke (a worker or the forkserver died); "
            "starting a new one (rebuild %d)",
            self.rebuilds,
        )

        def stop() -> None:
            broken.stop()
            broken.join(timeout=5.0)

        threading.Thread(target=stop, name="unsteady-frames-pool-stop", daemon=True).start()

    def start(self) -> None:
        """Start the workers now (otherwise at the first job)."""
        self._wanted = True
        self._started()

    def heal(self) -> bool:
        """Replace the pool if it broke, start it if it failed to; whether it can take work.

        Blocking (a new forkserver imports the numeric stack): call it in a thread.
        False before :meth:`start` and after :meth:`close`.
        """
        if not self._wanted:
            return False
        try:
            return bool(self._started().active)
        except Exception:  # the forkserver could not start: the next call tries again
            logger.exception("heavy lane: its worker pool could not be started")
            return False

    def submit(
        self, function: Callable[..., Any], args: tuple[Any, ...], timeout: float
    ) -> Future[Any]:
        """Run ``function(*args)`` in a worker, stopped after ``timeout`` seconds.

        A pool found broken is replaced first, so the job runs in a new one.
        """
        pool = self._started()
        try:
            return pool.schedule(call, args=(function, args), timeout=max(timeout, 0.01))
        except RuntimeError:  # it broke since _started looked: once more, in a new one
            with self._lock:
                if self._pool is pool:
                    self._discard_broken()
            pool = self._started()
            return pool.schedule(call, args=(function, args), timeout=max(timeout, 0.01))

    def close(self, timeout: float = 5.0) -> None:
        """Stop every worker (running jobs are terminated) and wait for them."""
        with self._lock:
            pool, self._pool = self._pool, None
            self._wanted = False
        if pool is not None:
            pool.stop()
            pool.join(timeout=timeout)
