"""Kill the service's processes as an unlucky operator would, then ask it for work.

Each case starts the console script, finds one of its processes by its role
(the light lane's worker, a heavy lane's worker, the forkserver that starts
them), kills it with SIGKILL while it is idle or while it computes, and then
requires answers of both lanes within a few seconds: the dead process is
replaced, a broken worker pool rebuilt.  A request whose worker was killed
under it is answered 503 ``server-busy`` with Retry-After, never 500.  When
the server stops, none of the processes it ever had is left running.
"""

from __future__ import annotations

import time
from collections.abc import Iterator

import httpx
import psutil
import pytest

from live_server import LiveServer, post_in_background
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

pytestmark = pytest.mark.live

RECOVERY_S = 15.0
"""Longest wait for both lanes to answer 200 again (a new forkserver imports the
numeric stack: about 2 s on an idle machine, several times that on a loaded one)."""
HEAVY = {
    **REPORT_EXAMPLE,
    "time": {"start": 0, "stop": 6.28, "samples": 20000},
    "include": ["consistency"],
}
"""A request of the heavy lane (10 000 samples or more)."""
EXPENSIVE = "+".join(f"sin({k}*t)*exp({k}*t)*tan(t+{k})" for k in range(1, 23))
"""Issue 8's expression: its derivatives take seconds to build."""
SLOW_LIGHT = {
    "mothership": {"position": [EXPENSIVE, "cos(t)", "t"]},
    "mav": {"position": ["cos(t)", "sin(t)", "t"]},
}
"""A request of the light lane (100 samples) that computes for seconds."""
SLOW_HEAVY = {**SLOW_LIGHT, "time": HEAVY["time"], "include": ["consistency"]}
"""The same on a grid of the heavy lane."""


def _forkserver(server: LiveServer) -> psutil.Process:
    for child in psutil.Process(server.pid).children():
        if "forkserver" in " ".join(child.cmdline()):
            return child
    raise AssertionError("no forkserver under the server")


def _workers(server: LiveServer, nice: int) -> list[psutil.Process]:
    """Return the forkserver's children of that niceness (0: light lane, 10: heavy lane)."""
    return [child for child in _forkserver(server).children() if child.nice() == nice]


def _victim(server: LiveServer, role: str) -> psutil.Process:
    if role == "forkserver":
        return _forkserver(server)
    workers = _workers(server, 0 if role == "light" else 10)
    assert workers, f"no {role} worker"
    return max(workers, key=lambda worker: worker.cpu_times().user)  # the busy one, if any


def _status(server: LiveServer, body: dict[str, object]) -> int:
    return httpx.post(f"{server.base}/v1/analyses", json=body, timeout=60).status_code


def _both_lanes_answer(server: LiveServer) -> float:
    """Seconds until the light and the heavy lane answer 200 (asserts within RECOVERY_S)."""
    started = time.monotonic()
    while time.monotonic() - started < RECOVERY_S:
        if _status(server, REPORT_EXAMPLE) == 200 and _status(server, HEAVY) == 200:
            return time.monotonic() - started
        time.sleep(0.2)
    raise AssertionError(f"no 200 from both lanes within {RECOVERY_S} s:\n{server.text()[-3000:]}")


@pytest.fixture
def server() -> Iterator[LiveServer]:
    with LiveServer() as live:
        seen = {process.pid for process in psutil.Process(live.pid).children(recursive=True)}
        yield live
        seen |= {process.pid for process in psutil.Process(live.pid).children(recursive=True)}
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(psutil.pid_exists(pid) for pid in seen):
        time.sleep(0.1)
    left = [
        pid for pid in seen if psutil.pid_exists(pid) and psutil.Process(pid).status() != "zombie"
    ]
    assert not left, f"processes left running after the server stopped: {left}"


@pytest.mark.parametrize("role", ["light", "heavy", "forkserver"])
def test_a_process_killed_idle_is_replaced(server: LiveServer, role: str) -> None:
    assert _both_lanes_answer(server) < 1.0  # warm, before
    _victim(server, role).kill()
    _both_lanes_answer(server)
    statuses = [_status(server, body) for body in (REPORT_EXAMPLE, HEAVY) * 5]
    assert statuses == [200] * 10, server.text()[-3000:]
    assert httpx.get(f"{server.base}/readyz", timeout=5).status_code == 200


@pytest.mark.parametrize(("role", "body"), [("light", SLOW_LIGHT), ("heavy", SLOW_HEAVY)])
def test_a_worker_killed_mid_request_is_a_503_and_is_replaced(
    server: LiveServer, role: str, body: dict[str, object]
) -> None:
    answer_of = post_in_background(f"{server.base}/v1/analyses", json=body)
    time.sleep(0.6)  # computing in its worker
    _victim(server, role).kill()
    answer = answer_of()
    assert answer.status_code == 503, answer.text[:500]
    assert answer.json()["type"].endswith("/server-busy")
    assert int(answer.headers["retry-after"]) >= 1
    _both_lanes_answer(server)


def test_the_forkserver_killed_mid_request_fails_no_request(server: LiveServer) -> None:
    answer_of = post_in_background(f"{server.base}/v1/analyses", json=SLOW_HEAVY)
    time.sleep(0.6)
    _forkserver(server).kill()
    answer = answer_of()
    assert answer.status_code in (200, 503), answer.text[:500]  # its worker may finish it
    _both_lanes_answer(server)
