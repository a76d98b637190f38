"""A body trickled slower than the minimum rate is 408 and its connection closed (real sockets)."""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator

import httpx
import orjson
import psutil
import pytest

from live_server import HOST, LiveServer
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

pytestmark = pytest.mark.live

BODY_TIMEOUT_S = 2.0
TRICKLERS = 40
BODY = orjson.dumps({**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 21}})


@pytest.fixture(scope="module")
def server() -> Iterator[LiveServer]:
    """Yield a server whose bodies have 2 s, then must keep arriving at 64 kB/s."""
    with LiveServer({"UNSTEADY_FRAMES_BODY_TIMEOUT_S": str(BODY_TIMEOUT_S)}) as live:
        yield live


def request_head(length: int) -> bytes:
    return (
        b"POST /v1/analyses HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
        b"Content-Length: " + str(length).encode() + b"\r\n\r\n"
    )


def trickle(port: int, answers: list[tuple[bytes, float]]) -> None:
    """Send a body a byte a second; record what the server said and when it closed."""
    started = time.monotonic()
    with socket.create_connection((HOST, port)) as sock:
        sock.sendall(request_head(len(BODY)))
        sock.settimeout(0.05)
        received = b""
        for byte in BODY:
            try:
                sock.sendall(bytes([byte]))
            except OSError:  # closed by the server
                break
            try:
                chunk = sock.recv(1000)
            except TimeoutError:
                time.sleep(0.95)
                continue
            except OSError:
                break
            if not chunk:
                break
            received += chunk
        answers.append((received, time.monotonic() - started))


def established(server: LiveServer) -> int:
    """Count the server's established connections to its own port."""
    connections = psutil.Process(server.pid).net_connections(kind="tcp")
    return sum(
        1
        for connection in connections
        if connection.status == psutil.CONN_ESTABLISHED and connection.laddr.port == server.port
    )


def test_bodies_trickled_a_byte_a_second_are_408_and_closed(server: LiveServer) -> None:
    answers: list[tuple[bytes, float]] = []
    clients = [
        threading.Thread(target=trickle, args=(server.port, answers)) for _ in range(TRICKLERS)
    ]
    for client in clients:
        client.start()
    time.sleep(BODY_TIMEOUT_S / 2)
    healthz = httpx.get(f"{server.base}/healthz", timeout=5)  # served beside the tricklers
    assert healthz.status_code == 200
    for client in clients:
        client.join(timeout=30)
    assert len(answers) == TRICKLERS
    for received, seconds in answers:
        assert received.startswith(b"HTTP/1.1 408"), received[:100]
        assert BODY_TIMEOUT_S <= seconds < BODY_TIMEOUT_S + 5
    assert established(server) == 0
    answer = httpx.post(
        f"{server.base}/v1/analyses",
        content=BODY,
        headers={"content-type": "application/json"},
        timeout=30,
    )
    assert answer.status_code == 200


def test_a_body_sent_steadily_past_the_timeout_is_read(server: LiveServer) -> None:
    body = BODY + b" " * 300_000  # 3 s at 100 kB/s: past the 2 s, above the minimum rate
    with socket.create_connection((HOST, server.port)) as sock:
        sock.sendall(request_head(len(body)))
        for start in range(0, len(body), 10_000):
            sock.sendall(body[start : start + 10_000])
            time.sleep(0.1)
        sock.settimeout(30)
        assert sock.recv(100).startswith(b"HTTP/1.1 200")
