"""Resource governance against a real server process over a real socket (issue 8's table).

Fast variants: a budget of a few seconds set through the environment.  Each
case asserts the status, the problem type and that the CPU time of the
server's whole process tree (uvicorn, forkserver, workers; read with psutil)
stops growing once the answer is in.
"""

from __future__ import annotations

import json
import signal
import socket
import threading
import time
from collections.abc import Iterator

import httpx
import orjson
import psutil
import pytest

from live_server import LiveServer, PeakMemory, post_in_background
from unsteady_frames.service.errors.catalogue import PROBLEM_TYPE_BASE
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

pytestmark = pytest.mark.live

BUDGET_S = 2.0
IDLE_CPU_S = 0.35
"""Most CPU the tree may use in a 2 s window once the work has stopped (a busy core: 2 s)."""
GB = 1_000_000_000


def expensive(offset: int) -> str:
    """Build the issue's expression: 22 terms sin(k t) exp(k t) tan(t + k), ~630 chars."""
    return "+".join(f"sin({k}*t)*exp({k}*t)*tan(t+{k})" for k in range(1 + offset, 23 + offset))


def hard_rows(count: int) -> bytes:
    """Build the issue's hard spline data: rows ``i, i%7, i%5, 1``."""
    return "".join(f"{i}, {i % 7}, {i % 5}, 1\n" for i in range(count)).encode()


def max_size_body(samples: int = 100_000) -> bytes:
    return orjson.dumps(
        {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 6.283185307179586, "samples": samples}}
    )


def assert_problem(response: httpx.Response, status: int, slug: str) -> dict[str, object]:
    assert response.status_code == status, response.text[:500]
    assert response.headers["content-type"] == "application/problem+json"
    body = response.json()
    assert body["type"] == PROBLEM_TYPE_BASE + slug
    return dict(body)


def assert_timeout_or_ok(response: httpx.Response) -> None:
    """Assert a 503 computation-timeout with Retry-After, or (a fit made fast) a 200, not a 500."""
    if response.status_code == 200:
        return
    assert_problem(response, 503, "computation-timeout")
    assert int(response.headers["retry-after"]) >= 1


@pytest.fixture(scope="module")
def small_budget() -> Iterator[LiveServer]:
    env = {
        "UNSTEADY_FRAMES_REQUEST_TIMEOUT_S": str(BUDGET_S),
        "UNSTEADY_FRAMES_MAX_CONCURRENT": "1",
        "UNSTEADY_FRAMES_QUEUE_SIZE": "0",
    }
    with LiveServer(env) as server:
        yield server


def test_expensive_expressions_stop_at_the_budget(small_budget: LiveServer) -> None:
    body = {
        "mothership": {"position": [expensive(0), expensive(1), expensive(2)]},
        "mav": {"position": [expensive(3), expensive(4), expensive(5)]},
    }
    started = time.monotonic()
    response = httpx.post(f"{small_budget.base}/v1/analyses", json=body, timeout=30)
    elapsed = time.monotonic() - started
    problem = assert_problem(response, 503, "computation-timeout")
    assert int(response.headers["retry-after"]) >= 1
    assert "UNSTEADY_FRAMES_REQUEST_TIMEOUT_S" in str(problem["detail"])
    assert response.headers["x-content-type-options"] == "nosniff"
    assert elapsed < BUDGET_S + 1.5
    assert small_budget.cpu_growth() < IDLE_CPU_S
    assert httpx.get(f"{small_budget.base}/readyz").status_code == 200


@pytest.mark.parametrize("rows", [4_000, 100_000])
def test_spline_of_hard_data_is_stopped_or_fast(small_budget: LiveServer, rows: int) -> None:
    # Only the report comes back: the bound is on the fit and the analysis, not on
    # sending a 100 000-sample answer (196 MB of JSON) over the socket.
    request: dict[str, object] = {
        "mothership": {"position": ["t*cos(t)", "t*sin(2*t)", "t"]},
        "mav": {"fit": {"method": "spline"}},
        "include": ["consistency"],
    }
    started = time.monotonic()
    response = httpx.post(
        f"{small_budget.base}/v1/analyses/upload",
        files={"mav_file": ("hard.txt", hard_rows(rows))},
        data={"request": json.dumps(request)},
        timeout=60,
    )
    elapsed = time.monotonic() - started
    assert_timeout_or_ok(response)
    assert elapsed < BUDGET_S + 1.5
    assert small_budget.cpu_growth() < IDLE_CPU_S


def test_a_full_heavy_lane_is_busy_with_retry_after(small_budget: LiveServer) -> None:
    # One heavy slot, no queue: a second heavy request while one runs is refused at once.
    slow = {
        "mothership": {"position": [expensive(0), "t", "t**2"]},
        "mav": {"position": ["1", "0", "0"]},
        "time": {"start": 0, "stop": 1, "samples": 50_000},
    }
    first = post_in_background(f"{small_budget.base}/v1/analyses", timeout=30, json=slow)
    time.sleep(0.5)
    second = httpx.post(f"{small_budget.base}/v1/analyses", json=slow, timeout=30)
    answer = first()
    assert_problem(second, 503, "server-busy")
    assert int(second.headers["retry-after"]) >= 1
    assert answer.status_code in (200, 503)
    assert small_budget.cpu_growth() < IDLE_CPU_S


def _hang_up(base_port: int, body: bytes, after_s: float) -> None:
    with socket.create_connection(("127.0.0.1", base_port)) as sock:
        head = (
            "POST /v1/analyses HTTP/1.1\r\nHost: 127.0.0.1\r\n"
            f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n\r\n"
        )
        sock.sendall(head.encode() + body)
        time.sleep(after_s)


@pytest.fixture(scope="module")
def default_budget() -> Iterator[LiveServer]:
    # A budget for a shared, loaded CI machine: 4 requests of 10^5 samples on 2 slots,
    # and a spool cap that holds their four ~200 MB answers (the default, 512 MB, holds two).
    env = {
        "UNSTEADY_FRAMES_MAX_CONCURRENT": "2",
        "UNSTEADY_FRAMES_REQUEST_TIMEOUT_S": "60",
        "UNSTEADY_FRAMES_MAX_SPOOL_MB": "1000",
    }
    with LiveServer(env) as server:
        yield server


def test_clients_hanging_up_stop_their_work(default_budget: LiveServer) -> None:
    body = max_size_body()
    with PeakMemory(default_budget) as memory:
        threads = [
            threading.Thread(target=_hang_up, args=(default_budget.port, body, 0.05))
            for _ in range(20)
        ]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        # Killed workers are replaced within about 2.5 s (measured on a quiet machine);
        # the window starts once the tree is quiet, at most 6 s after the settle.
        growth = default_budget.cpu_growth(settle_s=1.0, quiet_within_s=6.0)
    assert growth < IDLE_CPU_S, default_budget.text()[-2000:]
    assert memory.peak_pss < GB
    assert httpx.get(f"{default_budget.base}/readyz").status_code == 200


def test_four_concurrent_max_size_requests_stay_under_a_gigabyte(
    default_budget: LiveServer,
) -> None:
    body = max_size_body()
    answers: list[tuple[int, int, bytes, bytes]] = []

    def one() -> None:
        with httpx.Client(timeout=60) as client:
            headers = {"content-type": "application/json"}
            with client.stream(
                "POST", f"{default_budget.base}/v1/analyses", content=body, headers=headers
            ) as response:
                size, head, tail = 0, b"", b""
                for chunk in response.iter_bytes():
                    head = head or chunk[:10]
                    tail = (tail + chunk)[-200:]
                    size += len(chunk)
                answers.append((response.status_code, size, head, tail[-200:]))

    with PeakMemory(default_budget) as memory:
        threads = [threading.Thread(target=one) for _ in range(4)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    assert [status for status, *_ in answers] == [200] * 4, answers
    for _, size, head, tail in answers:
        assert size > 150_000_000
        assert head.startswith(b'{"time":[')
        assert tail.endswith(b"}")
    # Summed RSS counts the pages the forkserver shares with every worker once per
    # process (about 100 MB each); PSS counts them once.  bench/bench_load.py
    # records both (docs/benchmarks.md).
    peaks = f"RSS {memory.peak / 1e6:.0f} MB, PSS {memory.peak_pss / 1e6:.0f} MB"
    print(f"peak memory of the process tree, 4 x 10^5 samples: {peaks}")
    assert memory.peak_pss < GB, peaks
    assert default_budget.cpu_growth() < IDLE_CPU_S


def test_sigterm_drains_in_flight_requests_and_exits_0() -> None:
    with LiveServer({"UNSTEADY_FRAMES_SHUTDOWN_TIMEOUT_S": "20"}) as server:
        answer_of = post_in_background(
            f"{server.base}/v1/analyses",
            content=max_size_body(30_000),
            headers={"content-type": "application/json"},
        )
        time.sleep(0.3)
        assert server.process is not None
        server.process.send_signal(signal.SIGTERM)
        answer = answer_of()
        assert server.process.wait(timeout=30) == 0
    assert answer.status_code == 200
    assert answer.json()["consistency"]["consistent"] is True


def test_sigterm_stops_work_past_the_shutdown_timeout_and_exits_0() -> None:
    env = {"UNSTEADY_FRAMES_SHUTDOWN_TIMEOUT_S": "1", "UNSTEADY_FRAMES_REQUEST_TIMEOUT_S": "60"}
    with LiveServer(env) as server:
        body = {
            "mothership": {"position": [expensive(0), expensive(1), expensive(2)]},
            "mav": {"position": [expensive(3), expensive(4), expensive(5)]},
        }

        def post() -> None:
            try:
                httpx.post(f"{server.base}/v1/analyses", json=body, timeout=60)
            except httpx.HTTPError:
                pass  # the server closed the connection: expected

        client = threading.Thread(target=post)
        client.start()
        time.sleep(0.5)
        tree = [server.pid, *(p.pid for p in psutil.Process(server.pid).children(recursive=True))]
        assert len(tree) >= 3  # uvicorn, the forkserver, workers
        assert server.process is not None
        started = time.monotonic()
        server.process.send_signal(signal.SIGTERM)
        assert server.process.wait(timeout=20) == 0
        assert time.monotonic() - started < 8
        client.join()
        deadline = time.monotonic() + 5  # the forkserver and resource tracker follow
        while time.monotonic() < deadline and _alive(tree):
            time.sleep(0.1)
        assert _alive(tree) == []


def _alive(pids: list[int]) -> list[str]:
    """List the processes of ``pids`` still running (zombies, already stopped, do not count)."""
    alive = []
    for pid in pids:
        try:
            process = psutil.Process(pid)
            if process.status() != psutil.STATUS_ZOMBIE:
                alive.append(f"{pid} {' '.join(process.cmdline())[:80]}")
        except psutil.NoSuchProcess:
            pass
    return alive


def test_headers_are_bounded_in_size_and_time(small_budget: LiveServer) -> None:
    with socket.create_connection(("127.0.0.1", small_budget.port)) as sock:
        sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 100_000 + b"\r\n\r\n")
        assert sock.recv(100).startswith(b"HTTP/1.1 431")
    env = {"UNSTEADY_FRAMES_HEADER_TIMEOUT_S": "1"}
    with LiveServer(env) as server, socket.create_connection(("127.0.0.1", server.port)) as sock:
        sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")  # never finishes its headers
        sock.settimeout(5)
        started = time.monotonic()
        assert sock.recv(100).startswith(b"HTTP/1.1 408")
        assert time.monotonic() - started < 3
