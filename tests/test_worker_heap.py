"""A worker trims its heap after a job that left much of it free, not after every job.

:func:`service.workers.call` runs each job of a worker; ``malloc_trim`` after
every job cost the report example about 0.12 ms of system CPU (docs/benchmarks.md),
so it trims only when the job left more than ``TRIM_FREE_BYTES`` free.
"""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from service import workers

_FENCE: list[bytearray] = []
"""Blocks a job keeps past its end, so the heap below them cannot shrink by itself."""


def _small_job() -> int:
    return sum(len(bytearray(1000)) for _ in range(100))


def _job_leaving_holes(megabytes: int) -> None:
    blocks = [bytearray(8192) for _ in range(megabytes * 128)]
    _FENCE.append(bytearray(8192))  # allocated after them: their space stays in the heap
    del blocks


@pytest.fixture
def trims(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[int]]:
    """Count the calls of ``malloc_trim`` (and make none)."""
    if workers.free_heap_bytes() is None:
        pytest.skip("no glibc mallinfo2 here: the worker trims after every job")
    calls: list[int] = []
    monkeypatch.setattr(workers, "_TRIM", calls.append)
    yield calls
    _FENCE.clear()


def test_a_small_job_does_not_trim(trims: list[int]) -> None:
    for _ in range(5):
        assert workers.call(_small_job, ()).value == 100_000
    assert trims == []


def test_a_job_that_frees_megabytes_trims(trims: list[int]) -> None:
    megabytes = 2 * (workers.TRIM_FREE_BYTES >> 20) + 4
    before = workers.free_heap_bytes()
    workers.call(_job_leaving_holes, (megabytes,))
    after = workers.free_heap_bytes()
    assert before is not None
    assert after is not None
    assert after - before > workers.TRIM_FREE_BYTES  # what the job left free: the trigger
    assert trims == [0]
