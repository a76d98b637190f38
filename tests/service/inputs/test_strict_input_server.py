"""Issue 8's last two rows against the real server, over a socket, with its CPU time.

A ``request`` part of ``[`` x 100 000 (was a 500 from a RecursionError) and
``"time": {"values": [false, true]}`` (was a 200) are answered with their
problem at once, and the server does no work after the answer: its CPU time
(from /proc) stays put.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from live_server import serve
from unsteady_frames.service.errors.catalogue import PROBLEM_TYPE_BASE
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

MAV_DATA = Path(__file__).resolve().parents[3] / "examples" / "mav_data.txt"
IDLE_CPU_S = 0.15
"""Most CPU seconds an idle server may use in the second after its answers."""

pytestmark = [
    pytest.mark.live,
    pytest.mark.skipif(
        not sys.platform.startswith("linux"), reason="reads the CPU time from /proc"
    ),
]


def cpu_seconds(pid: int) -> float:
    """User plus system CPU time of process ``pid`` (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@pytest.fixture(scope="module")
def server() -> Iterator[tuple[httpx.Client, int]]:
    """Run the console script over a socket, ready (warm-up done): (client, server pid)."""
    with serve() as (base, process), httpx.Client(base_url=base, timeout=30.0) as client:
        deadline = time.monotonic() + 30
        while client.get("/readyz").status_code != 200 and time.monotonic() < deadline:
            time.sleep(0.1)
        yield client, process.pid


def assert_idle_after(pid: int) -> None:
    before = cpu_seconds(pid)
    time.sleep(1.0)
    assert cpu_seconds(pid) - before < IDLE_CPU_S


def test_request_part_of_100000_brackets_is_a_400_and_costs_nothing_after(
    server: tuple[httpx.Client, int],
) -> None:
    client, pid = server
    files = {
        "mav_file": ("mav.txt", MAV_DATA.read_bytes(), "text/plain"),
        "request": ("request.json", b"[" * 100_000, "application/json"),
    }
    response = client.post("/v1/analyses/upload", files=files)
    assert response.status_code == 400, response.text
    assert response.json()["type"] == PROBLEM_TYPE_BASE + "malformed-json"
    assert response.json()["errors"][0]["field"] == "request"
    assert_idle_after(pid)


def test_booleans_as_times_are_a_422_and_cost_nothing_after(
    server: tuple[httpx.Client, int],
) -> None:
    client, pid = server
    response = client.post(
        "/v1/analyses", json={**REPORT_EXAMPLE, "time": {"values": [False, True]}}
    )
    assert response.status_code == 422, response.text
    body = response.json()
    assert body["type"] == PROBLEM_TYPE_BASE + "validation-error"
    assert {error["field"] for error in body["errors"]} == {"time.values[0]", "time.values[1]"}
    assert_idle_after(pid)
