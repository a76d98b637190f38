"""The server of the HTTP benchmarks: a free loopback port, readiness, its process tree.

Shared by ``bench_http.py``, ``bench_load.py`` and ``bench_compression.py``,
which run as scripts from this folder (``from loopback import ...``).
"""

from __future__ import annotations

import socket
import subprocess
import time
from collections.abc import Iterator

import httpx
import psutil

HOST = "127.0.0.1"


def free_port() -> int:
    """Return a free TCP port on the loopback interface."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind((HOST, 0))
        return int(probe.getsockname()[1])


def wait_ready(
    base: str, process: subprocess.Popen[bytes], within: float, *, probes: int = 1
) -> None:
    """Wait until ``probes`` GETs of ``base``/readyz in a row answer 200.

    Exits (SystemExit) if the server dies or is not ready ``within`` seconds;
    several probes reach each of several uvicorn workers.
    """
    url = f"{base}/readyz"
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise SystemExit(f"server exited with {process.returncode}")
        try:
            if all(httpx.get(url, timeout=2).status_code == 200 for _ in range(probes)):
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    process.kill()
    raise SystemExit(f"server not ready within {within} s")


def process_tree(pid: int) -> Iterator[psutil.Process]:
    """Yield the process ``pid``, then its descendants (nothing if it is gone)."""
    try:
        root = psutil.Process(pid)
        descendants = root.children(recursive=True)
    except psutil.NoSuchProcess:
        return
    yield root
    yield from descendants


def stop(process: subprocess.Popen[bytes], within: float) -> int:
    """Terminate the server, killing its whole tree after ``within`` s; return its exit status."""
    process.terminate()
    try:
        return process.wait(timeout=within)
    except subprocess.TimeoutExpired:
        for child in process_tree(process.pid):
            child.kill()
        return process.wait()
