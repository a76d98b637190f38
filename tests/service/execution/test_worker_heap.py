"""A worker trims its heap after a job that left much of it free, not after every job.

:func:`unsteady_frames.service.execution.pool.call` runs each job of a worker; ``malloc_trim`` after
every job cost the report example about 0.12 ms of system CPU (docs/benchmarks.md),
so it trims only when the job left more than ``TRIM_FREE_BYTES`` more heap free
than it found.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from unsteady_frames.service.execution import pool as workers


def _small_job() -> int:
    return sum(len(bytearray(1000)) for _ in range(100))


@pytest.fixture
def trims(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Count the calls of ``malloc_trim`` (and make none)."""
    calls: list[int] = []
    monkeypatch.setattr(workers, "_TRIM", calls.append)
    return calls


def _free_heap(monkeypatch: pytest.MonkeyPatch, *values: int | None) -> None:
    """Make :func:`workers.free_heap_bytes` answer ``values`` in turn (before, after a job)."""
    answers = iter(values)
    monkeypatch.setattr(workers, "free_heap_bytes", lambda: next(answers))


def test_a_job_that_leaves_at_most_the_threshold_free_does_not_trim(
    trims: list[int], monkeypatch: pytest.MonkeyPatch
) -> None:
    _free_heap(monkeypatch, 600_000, 600_000 + workers.TRIM_FREE_BYTES)
    assert workers.call(_small_job, ()).value == 100_000
    assert trims == []


def test_a_job_that_leaves_megabytes_free_trims(
    trims: list[int], monkeypatch: pytest.MonkeyPatch
) -> None:
    _free_heap(monkeypatch, 600_000, 600_001 + workers.TRIM_FREE_BYTES)
    workers.call(_small_job, ())
    assert trims == [0]


def test_without_mallinfo2_every_job_trims(
    trims: list[int], monkeypatch: pytest.MonkeyPatch
) -> None:
    _free_heap(monkeypatch, None, None)
    workers.call(_small_job, ())
    assert trims == [0]


def test_a_fresh_process_measures_the_heap_a_job_frees() -> None:
    """In a fresh interpreter (a small heap), 20 MB freed below a live block shows as free."""
    if workers.free_heap_bytes() is None:
        pytest.skip("no glibc mallinfo2 here: the worker trims after every job")
    script = textwrap.dedent(
        """
        from unsteady_frames.service.execution import pool as workers
        before = workers.free_heap_bytes()
        blocks = [bytearray(8192) for _ in range(2560)]
        fence = bytearray(8192)  # allocated after them: their space stays in the heap
        del blocks
        print(workers.free_heap_bytes() - before)
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True, timeout=60
    )
    assert int(done.stdout.split()[-1]) > workers.TRIM_FREE_BYTES
