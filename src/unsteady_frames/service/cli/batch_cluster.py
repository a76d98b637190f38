"""Run batch jobs on a Dask distributed cluster (``--scheduler ADDRESS``), under the budget.

Needs the ``[cluster]`` extra (``dask[distributed]``), imported only here, and
on every worker the same ``unsteady-frames`` installed and the input and
output folders at the same paths (a shared file system): each task is
:func:`~unsteady_frames.service.cli.batch_jobs.run_job`, which reads its file
and writes its answer where it runs.

First each worker loads the kernels and analyses the report's example, as the
service's workers do before their first request.  Then at most as many jobs
are handed to the cluster as it has worker threads, so a job starts when it is
handed over; its budget (the request budget,
``UNSTEADY_FRAMES_REQUEST_TIMEOUT_S``) counts from then.  A Dask task cannot
be interrupted, so a job past its budget is cancelled and the process of the
worker running it is killed through its nanny, which starts a fresh one (as
after a crash: workers must run with a nanny, as ``dask worker`` and
``LocalCluster(processes=True)`` do); other jobs that were running there are
run again elsewhere, with a fresh budget.
"""

from __future__ import annotations

import os
import signal
import time
from collections import deque
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

from unsteady_frames.service.cli.batch_jobs import Job, Outcome, run_job, stopped
from unsteady_frames.service.cli.batch_pool import WORKER_FAILED, timed_out
from unsteady_frames.service.execution.warmup import analyse_report_example
from unsteady_frames.service.ops.settings import Settings

if TYPE_CHECKING:
    from distributed import Client, Future

INSTALL_HINT = "--scheduler needs the cluster extra: pip install 'unsteady-frames[cluster]'"


class ClusterUnavailable(Exception):
    """Dask is not installed, or the scheduler cannot be reached (a usage error)."""


def connect(address: str) -> Client:
    """Return a client of the scheduler at ``address`` (``tcp://host:8786``)."""
    try:
        from distributed import Client
    except ImportError as exc:
        raise ClusterUnavailable(INSTALL_HINT) from exc
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise ClusterUnavailable(f"cannot reach the Dask scheduler at {address}: {exc}") from exc


def _warm_worker(settings: Settings) -> None:
    """Load the kernels and compile the report example's loops here (run on each worker)."""
    analyse_report_example(settings)


def _kill_worker_process(dask_worker: Any) -> None:
    """Kill the worker process of this nanny (run on the nanny); the nanny starts a new one."""
    os.kill(dask_worker.pid, signal.SIGKILL)


def _finished(future: Future[Outcome], job: Job) -> Outcome:
    if future.status == "finished":
        outcome: Outcome = future.result()
        return outcome
    error = future.exception()
    return stopped(job, "failed", 0.0, WORKER_FAILED, f"{type(error).__name__}: {error}")


class _Running:
    """The jobs handed to the cluster: job and deadline (monotonic seconds) by future."""

    def __init__(self, client: Client, settings: Settings) -> None:
        self.client = client
        self.settings = settings
        self.budget = settings.request_timeout_s
        self.jobs: dict[Future[Outcome], tuple[Job, float]] = {}

    def hand_over(self, job: Job) -> None:
        """Submit ``job``; its deadline is one budget from now."""
        future = self.client.submit(run_job, job, self.settings, pure=False)
        self.jobs[future] = (job, time.monotonic() + self.budget)

    def wait_for_one(self) -> list[Outcome]:
        """Wait until a job finishes or the soonest deadline; the finished jobs' outcomes."""
        from distributed import wait

        soonest = min(deadline for _, deadline in self.jobs.values())
        try:
            done = wait(
                list(self.jobs),
                timeout=max(soonest - time.monotonic(), 0.0),
                return_when="FIRST_COMPLETED",
            ).done
        except TimeoutError:
            return []
        return [_finished(future, self.jobs.pop(future)[0]) for future in done]

    def stop_overdue(self) -> list[Outcome]:
        """Cancel the jobs past their deadline and kill the worker processes that run them."""
        now = time.monotonic()
        overdue = [future for future, (_, deadline) in self.jobs.items() if deadline <= now]
        if not overdue:
            return []
        keys = {future.key for future in overdue}
        processing = self.client.processing()
        workers = [worker for worker, running in processing.items() if keys & set(running)]
        self.client.cancel(overdue, force=True)
        if workers:
            self.client.run(_kill_worker_process, workers=workers, nanny=True)
            again = {key for worker in workers for key in processing[worker]} - keys
            for future, (job, _) in self.jobs.items():
                if future.key in again:  # run anew on another worker: a fresh budget
                    self.jobs[future] = (job, time.monotonic() + self.budget)
        # Once their workers are dead: an answer file they began is removed for good.
        return [timed_out(self.jobs.pop(future)[0], self.budget) for future in overdue]


def run_on_cluster(jobs: Sequence[Job], client: Client, settings: Settings) -> Iterator[Outcome]:
    """Run ``jobs`` on the cluster of ``client``; yield each outcome as it is done."""
    client.run(_warm_worker, settings, on_error="ignore")  # a job will say what is wrong
    slots = max(1, sum(client.nthreads().values()))
    waiting = deque(jobs)
    running = _Running(client, settings)
    while waiting or running.jobs:
        while waiting and len(running.jobs) < slots:
            running.hand_over(waiting.popleft())
        yield from running.wait_for_one()
        yield from running.stop_overdue()
