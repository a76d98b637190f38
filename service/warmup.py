"""The start-up analysis that /readyz waits for.

It analyses the report's example once in a background thread, so expression
compilation (cached by the core) and the numerics are exercised before the
service says it is ready, without delaying liveness.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field

from core.examples import REPORT_SAMPLES
from service.logger import logger
from service.runner import run_analysis
from service.schemas import REPORT_EXAMPLE, AnalysisRequest
from service.settings import Settings


@dataclass
class WarmUp:
    """``done`` is set when the warm-up finished; ``error`` says why it failed.

    ``workers``, when given, is called after the analysis: it checks that the
    worker processes answer (:meth:`service.execution.Executor.check`).
    """

    done: threading.Event = field(default_factory=threading.Event)
    error: str | None = None
    workers: Callable[[], None] | None = None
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
        # The report's grid even when the app's limits are smaller: this is not
        # a user's request.  The same expression limits, so the core's cache is warm.
        own = settings.model_copy(update={"max_samples": max(settings.max_samples, REPORT_SAMPLES)})
        try:
            run_analysis(AnalysisRequest.model_validate(REPORT_EXAMPLE), own)
            if self.workers is not None:
                self.workers()
        except Exception as exc:  # readiness reports it; the log has the traceback
            self.error = type(exc).__name__
            if not self.stopping.is_set():
                logger.exception("warm-up analysis failed")
        finally:
            self.done.set()
