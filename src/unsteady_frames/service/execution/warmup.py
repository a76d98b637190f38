"""The start-up analysis that /readyz waits for.

The report's example is analysed once at start-up in a background thread,
without delaying liveness: in the light lane's worker process, which serves
it (:meth:`unsteady_frames.service.execution.governed.Executor.check`), and a heavy lane's worker
loads the kernels.  Only then is the service ready: the kernels are compiled
or loaded from numba's disk cache (:mod:`unsteady_frames.core.warm`), the example's
expressions compiled (cached by the core), the numerics exercised, in the
processes that answer requests.  The app's own process computes nothing.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from unsteady_frames.core.examples import REPORT_SAMPLES
from unsteady_frames.core.expressions.grammar import ExpressionLimits
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.kernels import backend
from unsteady_frames.core.warm import compiled_in_this_process
from unsteady_frames.core.warm import warm_up as warm_up_kernels
from unsteady_frames.service.compute.analysis import BODIES, DERIVATIVE_ORDERS, run_analysis
from unsteady_frames.service.ops.logger import logger
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.ops.startup import since_start
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE
from unsteady_frames.service.schemas.requests import AnalysisRequest


def compile_report_loops(settings: Settings) -> None:
    """Compile the numba loops of the report example's expressions, as the app compiles them.

    The report's example is the documented first request; its loops
    (:mod:`unsteady_frames.core.expressions.compiled`) load from numba's disk cache in some 40 ms.
    """
    limits = ExpressionLimits(max_length=settings.max_expression_length)
    for name in BODIES:
        texts = REPORT_EXAMPLE[name]["position"]
        order = DERIVATIVE_ORDERS[name]
        trajectory = compile_trajectory(
            texts, REPORT_EXAMPLE["parameters"], max_order=order, limits=limits
        )
        trajectory.compile_loop()


def analyse_report_example(settings: Settings) -> str:
    """Load the kernels, analyse the report's example and compile its loops.

    Returns the kernels' backend and how many kernel signatures numba had to
    compile rather than load from its disk cache, e.g. ``"numba, 0 compiled"``
    (the container's start needs 0: scripts/container_check.sh).

    The report's grid even when the app's limits are smaller: this is not a
    user's request.  The same expression limits, so the core's cache is warm
    for the user's first report example.  Runs in a worker process (or in this
    one when the app has no workers).
    """
    own = settings.model_copy(update={"max_samples": max(settings.max_samples, REPORT_SAMPLES)})
    warm_up_kernels()  # compiled or loaded from numba's disk cache
    run_analysis(AnalysisRequest.model_validate(REPORT_EXAMPLE), own)
    compile_report_loops(own)
    return f"{backend()}, {compiled_in_this_process()} compiled"


WARM_UP_ATTEMPTS = 3
"""Tries of the warm-up when a worker dies under it (a first start that compiles the kernels)."""
WARM_UP_RETRY_S = 1.0
"""Pause before the next try, while the supervisor replaces the worker."""


@dataclass
class WarmUp:
    """``done`` is set when the warm-up finished; ``error`` says why it failed.

    ``workers``, when given, runs the warm-up in the worker processes and
    checks that they answer (:meth:`unsteady_frames.service.execution.governed.Executor.check`);
    without it the report example is analysed in this process.
    """

    done: threading.Event = field(default_factory=threading.Event)
    error: str | None = None
    workers: Callable[[], str] | None = None
    retry_on: tuple[type[BaseException], ...] = ()
    """The errors of a dead worker, after which the warm-up is tried again."""
    stopping: threading.Event = field(default_factory=threading.Event)

    def stop(self) -> None:
        """Mark the app as shutting down: a warm-up cut short by it is not a failure."""
        self.stopping.set()

    def start(self, settings: Settings) -> threading.Thread:
        """Run the warm-up analysis in a daemon thread."""
        thread = threading.Thread(
            target=self._run, args=(settings,), name="unsteady-frames-warm-up", daemon=True
        )
        thread.start()
        return thread

    def _run(self, settings: Settings) -> None:
        started = time.perf_counter()
        try:
            kernels = self._attempts(settings)
            logger.info(
                "ready %.2f s after the process started: the report example analysed in %.2f s "
                "(kernels: %s)",
                since_start(),
                time.perf_counter() - started,
                kernels,
            )
        except Exception as exc:  # readiness reports it; the log has the traceback
            self.error = type(exc).__name__
            if not self.stopping.is_set():
                logger.exception("warm-up analysis failed")
        finally:
            self.done.set()

    def _attempts(self, settings: Settings) -> str:
        """Run the warm-up, again after a worker's death (up to :data:`WARM_UP_ATTEMPTS`)."""
        for attempt in range(1, WARM_UP_ATTEMPTS + 1):
            try:
                return analyse_report_example(settings) if self.workers is None else self.workers()
            except self.retry_on as exc:
                if attempt == WARM_UP_ATTEMPTS or self.stopping.is_set():
                    raise
                logger.warning(
                    "warm-up attempt %d of %d: a worker died (%r); trying again in %g s",
                    attempt,
                    WARM_UP_ATTEMPTS,
                    exc,
                    WARM_UP_RETRY_S,
                )
                self.stopping.wait(WARM_UP_RETRY_S)  # the supervisor replaces it meanwhile
        raise AssertionError("unreachable")
