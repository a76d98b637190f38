"""Run batch jobs on this machine's cores: the HTTP service's worker pool, under its budget.

The jobs go to a :class:`~unsteady_frames.service.execution.pool.WorkerPool`
of ``workers`` warm processes (forked from the service's forkserver, kernels
loaded), one job per worker at a time.  A job running past the request budget
(``UNSTEADY_FRAMES_REQUEST_TIMEOUT_S``) has its worker terminated, as over
HTTP, and is reported ``timeout``; a worker that dies under its job is
replaced and the job reported ``failed``.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from concurrent.futures import Future, as_completed

from unsteady_frames.service.cli.batch_jobs import Job, Outcome, run_job, stopped
from unsteady_frames.service.errors.catalogue import COMPUTATION_TIMEOUT
from unsteady_frames.service.execution.pool import WorkerAnswer, WorkerPool
from unsteady_frames.service.ops.settings import Settings

WORKER_FAILED = "worker-failed"
"""Problem type of a job whose worker died or raised (a bug, or memory exhausted)."""


def timed_out(job: Job, budget_s: float) -> Outcome:
    """Return the outcome of a job stopped at the request budget of ``budget_s`` seconds.

    An answer file it may have begun, or finished as it was stopped, is removed:
    a job past its budget leaves no answer.
    """
    if job.output is not None:
        job.output.unlink(missing_ok=True)
    detail = (
        f"stopped after the request budget of {budget_s:g} s (UNSTEADY_FRAMES_REQUEST_TIMEOUT_S)"
    )
    slug = COMPUTATION_TIMEOUT.slug or COMPUTATION_TIMEOUT.title
    return stopped(job, "timeout", budget_s, slug, detail)


def run_on_pool(jobs: Sequence[Job], workers: int, settings: Settings) -> Iterator[Outcome]:
    """Run ``jobs`` on ``workers`` processes; yield each outcome as it is done."""
    budget = settings.request_timeout_s
    pool = WorkerPool(workers, settings)
    try:
        futures: dict[Future[WorkerAnswer], Job] = {
            pool.submit(run_job, (job, settings), budget): job for job in jobs
        }
        for future in as_completed(futures):
            job = futures[future]
            try:
                answer = future.result()
            except TimeoutError:
                yield timed_out(job, budget)
            except Exception as exc:  # its worker died (pebble's ProcessExpired), or a bug
                yield stopped(job, "failed", 0.0, WORKER_FAILED, f"{type(exc).__name__}: {exc}")
            else:
                outcome: Outcome = answer.value
                yield outcome
    finally:
        pool.close()
