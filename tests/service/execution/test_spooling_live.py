"""Bounded spooling against a real server (issue 23): never-reading clients, the cap, a full disk.

Clients over raw sockets ask for 100 000-sample answers (about 196 MB of JSON,
spooled) and read only the status line.  The spool files held open by the
server's process tree are read from ``/proc/<pid>/fd`` (links ending in
"(deleted)" under the spool directory).
"""

from __future__ import annotations

import os
import socket
import subprocess
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import orjson
import psutil
import pytest

from live_server import HOST, LiveServer
from unsteady_frames.service.errors.catalogue import PROBLEM_TYPE_BASE
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

pytestmark = pytest.mark.live

SPOOL_PREFIX = "unsteady-frames-spool-"
FREED_WITHIN_S = 5.0
"""Seconds the server has to close the spool files of clients that went away."""


def analysis_body(samples: int) -> bytes:
    return orjson.dumps(
        {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 6.283185307179586, "samples": samples}}
    )


def post_analysis(base: str, samples: int) -> httpx.Response:
    """Return the answer to an analysis of ``samples`` samples, read whole."""
    return httpx.post(
        f"{base}/v1/analyses",
        content=analysis_body(samples),
        timeout=30,
        headers={"content-type": "application/json"},
    )


def open_spool_files(pid: int) -> list[str]:
    """Return the deleted spool files held open by the process ``pid`` and its descendants."""
    held = []
    root = psutil.Process(pid)
    for proc in [root, *root.children(recursive=True)]:
        fd_dir = Path(f"/proc/{proc.pid}/fd")
        try:
            links = list(fd_dir.iterdir())
        except (FileNotFoundError, PermissionError):
            continue
        for link in links:
            try:
                target = os.readlink(link)
            except OSError:
                continue
            if SPOOL_PREFIX in target and target.endswith("(deleted)"):
                held.append(target)
    return held


def wait_for(pid: int, count: int, within: float) -> list[str]:
    """Poll until ``count`` or fewer spool files are open (at most ``within`` s); the last list."""
    deadline = time.monotonic() + within
    held = open_spool_files(pid)
    while len(held) > count and time.monotonic() < deadline:
        time.sleep(0.1)
        held = open_spool_files(pid)
    return held


def start_unread(base_port: int, samples: int = 100_000) -> socket.socket:
    """Send an analysis request, read its status line and headers only; return the socket."""
    body = analysis_body(samples)
    client = socket.create_connection((HOST, base_port), timeout=30)
    client.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    head = (
        f"POST /v1/analyses HTTP/1.1\r\nHost: {HOST}\r\nContent-Type: application/json\r\n"
        f"Accept: application/json\r\nContent-Length: {len(body)}\r\n\r\n"
    ).encode()
    client.sendall(head + body)
    received = b""
    while b"\r\n\r\n" not in received:
        piece = client.recv(1024)
        assert piece, "server closed before answering"
        received += piece
    assert received.startswith(b"HTTP/1.1 200"), received[:300]
    return client


def assert_busy(response: httpx.Response) -> None:
    assert response.status_code == 503, response.text[:300]
    assert response.headers["content-type"] == "application/problem+json"
    assert response.json()["type"] == PROBLEM_TYPE_BASE + "server-busy"
    assert int(response.headers["retry-after"]) >= 1


def test_clients_that_never_read_and_leave_free_their_spool_files() -> None:
    with LiveServer({"UNSTEADY_FRAMES_MAX_SPOOL_MB": "2000"}) as server:
        clients = [start_unread(server.port) for _ in range(4)]
        assert len(open_spool_files(server.pid)) == 4  # each answer held while connected
        for client in clients:
            client.close()
        assert wait_for(server.pid, 0, FREED_WITHIN_S) == []
        assert httpx.post(f"{server.base}/v1/analyses", json=REPORT_EXAMPLE).status_code == 200


def test_a_client_slower_than_the_minimum_rate_is_cut_off() -> None:
    env = {"UNSTEADY_FRAMES_MIN_SEND_BYTES_PER_S": "1000000", "UNSTEADY_FRAMES_SEND_GRACE_S": "1"}
    with LiveServer(env) as server:
        client = start_unread(server.port)
        try:
            assert len(open_spool_files(server.pid)) == 1
            # 1 s of grace plus the few MB the socket buffers absorb, at 1 MB/s
            assert wait_for(server.pid, 0, 15.0) == []
            assert "slower than" in server.text()
        finally:
            client.close()


def test_the_spool_cap_refuses_before_work_then_frees() -> None:
    with LiveServer({"UNSTEADY_FRAMES_MAX_SPOOL_MB": "300"}) as server:
        client = start_unread(server.port)  # about 196 MB held
        try:
            started = time.monotonic()
            refused = post_analysis(server.base, 100_000)
            assert_busy(refused)
            assert time.monotonic() - started < 1.0  # refused before computing
        finally:
            client.close()
        assert wait_for(server.pid, 0, FREED_WITHIN_S) == []
        answer = post_analysis(server.base, 20_000)
        assert answer.status_code == 200
        assert len(answer.content) > 30_000_000


@pytest.fixture
def tiny_tmp() -> Iterator[Path]:
    """Mount a 1 MB tmpfs for the server's temporary files (skipped where it cannot be mounted)."""
    with tempfile.TemporaryDirectory() as folder:
        mounted = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", folder],
            capture_output=True,
            check=False,
        )
        if mounted.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs: {mounted.stderr.decode(errors='replace')}")
        try:
            yield Path(folder)
        finally:
            subprocess.run(["umount", "-l", folder], check=False)


def test_a_full_disk_is_503_for_spooled_answers_and_uploads(tiny_tmp: Path) -> None:
    with LiveServer({"TMPDIR": str(tiny_tmp)}) as server:
        spooled = post_analysis(server.base, 20_000)
        assert_busy(spooled)
        leftovers = [p for p in tiny_tmp.rglob("*") if p.is_file()]
        assert leftovers == []
        rows = "".join(f"{i * 1e-3:.6f} 0.1234567 0.2345678 0.3456789\n" for i in range(50_000))
        upload = httpx.post(
            f"{server.base}/v1/analyses/upload",
            files={"mav_file": ("mav.txt", rows[:1_900_000].rsplit("\n", 1)[0] + "\n")},
            timeout=30,
        )
        assert_busy(upload)
        assert [p for p in tiny_tmp.rglob("*") if p.is_file()] == []
        assert httpx.post(f"{server.base}/v1/analyses", json=REPORT_EXAMPLE).status_code == 200
