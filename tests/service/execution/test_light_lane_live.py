"""Drive the light lane over a real socket: budgets, a client leaving, gzip.

Small requests keep their budget and stop when the client leaves; computed
answers are gzip-compressed in the worker.

The light lane runs requests of a short grid (the report's 100 samples) in a
:class:`unsteady_frames.service.execution.socket_pool.SocketWorkerPool`; these cases drive it from a
real client against the console script, as users do.
"""

from __future__ import annotations

import gzip
import socket
import time
from collections.abc import Iterator

import httpx
import orjson
import pytest

from live_server import LiveServer
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

pytestmark = pytest.mark.live

BUDGET_S = 1.5
"""Half the time :func:`expensive` takes to differentiate (2.9 s on a quiet machine; a
budget of 3 s made its timeout a coin toss once the cold path got faster), and 15
times what a report example takes in a fresh worker."""
IDLE_CPU_S = 0.35
"""Most CPU the tree may use in a 2 s window once the work has stopped."""


def expensive(offset: int) -> str:
    """Issue 8's expression: short, 100 samples (the light lane), seconds to differentiate."""
    return "+".join(f"sin({k}*t)*exp({k}*t)*tan(t+{k})" for k in range(1 + offset, 23 + offset))


EXPENSIVE = orjson.dumps(
    {
        "mothership": {"position": [expensive(0), expensive(1), expensive(2)]},
        "mav": {"position": [expensive(3), expensive(4), expensive(5)]},
    }
)


@pytest.fixture(scope="module")
def server() -> Iterator[LiveServer]:
    with LiveServer({"UNSTEADY_FRAMES_REQUEST_TIMEOUT_S": str(BUDGET_S)}) as live:
        yield live


def test_a_small_request_whose_client_leaves_stops_its_work(server: LiveServer) -> None:
    with socket.create_connection(("127.0.0.1", server.port)) as sock:
        head = (
            "POST /v1/analyses HTTP/1.1\r\nHost: 127.0.0.1\r\n"
            f"Content-Type: application/json\r\nContent-Length: {len(EXPENSIVE)}\r\n\r\n"
        )
        sock.sendall(head.encode() + EXPENSIVE)
        time.sleep(0.5)  # differentiating, in the light lane's worker
    # Gone long before the budget: the worker was killed when the client left.
    assert server.cpu_growth(settle_s=0.5) < IDLE_CPU_S, server.text()[-2000:]
    report = httpx.post(f"{server.base}/v1/analyses", json=REPORT_EXAMPLE, timeout=30)
    assert report.status_code == 200  # a fresh worker took the next request


def test_a_small_request_past_its_budget_is_a_timeout(server: LiveServer) -> None:
    started = time.monotonic()
    response = httpx.post(
        f"{server.base}/v1/analyses",
        content=EXPENSIVE,
        headers={"content-type": "application/json"},
        timeout=30,
    )
    assert time.monotonic() - started < BUDGET_S + 1.5
    assert response.status_code == 503, response.text[:300]
    assert response.json()["type"].endswith("/computation-timeout")
    assert int(response.headers["retry-after"]) >= 1
    assert server.cpu_growth() < IDLE_CPU_S


@pytest.mark.parametrize("accept", ["application/json", "text/csv"])
def test_the_worker_gzipped_answer_decodes_to_the_plain_one(
    server: LiveServer, accept: str
) -> None:
    plain = httpx.post(
        f"{server.base}/v1/analyses",
        json=REPORT_EXAMPLE,
        headers={"accept": accept, "accept-encoding": "identity"},
        timeout=30,
    )
    assert plain.status_code == 200
    assert "content-encoding" not in plain.headers
    with httpx.stream(
        "POST",
        f"{server.base}/v1/analyses",
        json=REPORT_EXAMPLE,
        headers={"accept": accept, "accept-encoding": "gzip"},
        timeout=30,
    ) as response:
        raw = b"".join(response.iter_raw())
    assert response.status_code == 200
    assert response.headers["content-encoding"] == "gzip"
    assert response.headers["content-length"] == str(len(raw))
    assert response.headers["vary"] == "Accept, Accept-Encoding"
    assert response.headers["x-content-type-options"] == "nosniff"
    assert gzip.decompress(raw) == plain.content
    assert len(raw) < len(plain.content) / 2
