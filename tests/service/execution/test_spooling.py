"""The spool's byte budget and the full-disk refusal, in process (issue 23)."""

from __future__ import annotations

import errno
from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient

from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.errors.catalogue import PROBLEM_TYPE_BASE, SERVER_BUSY
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.execution.spooling import SpoolLedger, disk_full_is_busy
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE


def test_the_ledger_counts_reservations_and_refuses_past_the_cap() -> None:
    ledger = SpoolLedger(cap_mb=10)
    first = ledger.reserve(6_000_000)
    with pytest.raises(ApiProblem) as refused:
        ledger.reserve(5_000_000)
    assert refused.value.kind == SERVER_BUSY
    assert int(refused.value.headers["Retry-After"]) >= 1
    assert "UNSTEADY_FRAMES_MAX_SPOOL_MB" in refused.value.detail
    first.resize(3_000_000)  # the written file is smaller than its estimate
    second = ledger.reserve(5_000_000)
    assert ledger.used_bytes == 8_000_000
    first.release()
    first.release()  # twice: nothing more
    second.release()
    assert ledger.used_bytes == 0


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EDQUOT])
def test_a_full_disk_is_server_busy(code: int) -> None:
    with pytest.raises(ApiProblem) as refused, disk_full_is_busy("the test's file"):
        raise OSError(code, "No space left on device")
    assert refused.value.kind == SERVER_BUSY
    assert "the test's file" in refused.value.detail
    assert int(refused.value.headers["Retry-After"]) >= 1


def test_other_write_errors_are_not_turned_into_503() -> None:
    with pytest.raises(PermissionError), disk_full_is_busy("the test's file"):
        raise PermissionError(errno.EACCES, "Permission denied")


@pytest.fixture(scope="module")
def small_spool() -> Iterator[TestClient]:
    with TestClient(create_app(Settings(max_spool_mb=5)), raise_server_exceptions=False) as client:
        yield client


def test_a_request_past_the_spool_cap_is_503_before_work(small_spool: TestClient) -> None:
    body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 5_000}}  # ~10 MB
    response = small_spool.post("/v1/analyses", json=body)
    assert response.status_code == 503
    assert response.json()["type"] == PROBLEM_TYPE_BASE + "server-busy"
    assert int(response.headers["retry-after"]) >= 1
    assert small_spool.post("/v1/analyses", json=REPORT_EXAMPLE).status_code == 200
    small = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 2_000}}
    assert small_spool.post("/v1/analyses", json=small).status_code == 200  # not spooled
    assert small_spool.app.state.executor.spool.used_bytes == 0  # type: ignore[attr-defined]
