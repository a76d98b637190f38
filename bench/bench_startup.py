"""Start to ready of the plain ``unsteady-frames`` command: fresh numba cache, then warm.

    python bench/bench_startup.py [--runs 3]

Each run starts ``unsteady-frames --host 127.0.0.1 --port P`` with
``NUMBA_CACHE_DIR`` in a temporary folder and polls ``/healthz`` and
``/readyz`` every 50 ms: the first run of each round finds the folder empty
(every kernel and the report example's loops compile), the next ones load
them from it.  Prints seconds from the process's start to ``/healthz`` 200
and to ``/readyz`` 200.  The container's numbers come from
``scripts/container_check.sh``.  Results: docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import urllib.error
import urllib.request

POLL_S = 0.05
TIMEOUT_S = 120.0


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


def _status(url: str) -> int | None:
    try:
        with urllib.request.urlopen(url, timeout=1.0) as answer:
            status: int = answer.status
            return status
    except urllib.error.HTTPError as error:
        return error.code
    except OSError:
        return None


def start_to_ready(cache: str) -> tuple[float, float]:
    """Start the command with ``NUMBA_CACHE_DIR=cache``; seconds to /healthz and /readyz 200."""
    port = _free_port()
    base = f"http://127.0.0.1:{port}"
    env = {**os.environ, "NUMBA_CACHE_DIR": cache, "UNSTEADY_FRAMES_ACCESS_LOG": "false"}
    env.pop("UNSTEADY_FRAMES_NUMBA_SEED", None)
    started = time.monotonic()
    server = subprocess.Popen(
        ["unsteady-frames", "--host", "127.0.0.1", "--port", str(port)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        healthy = None
        while time.monotonic() - started < TIMEOUT_S:
            if healthy is None and _status(f"{base}/healthz") == 200:
                healthy = time.monotonic() - started
            if healthy is not None and _status(f"{base}/readyz") == 200:
                return healthy, time.monotonic() - started
            time.sleep(POLL_S)
        raise RuntimeError(f"not ready within {TIMEOUT_S:.0f} s")
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(30)


def main() -> None:
    """Print start to ready, fresh cache then warm, for ``--runs`` rounds."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="rounds (fresh, warm, warm)")
    args = parser.parse_args()
    for _ in range(args.runs):
        cache = tempfile.mkdtemp(prefix="bench-startup-numba-")
        try:
            for label in ("fresh cache", "warm cache", "warm cache"):
                healthy, ready = start_to_ready(cache)
                print(f"{label}: /healthz {healthy:.2f} s, /readyz {ready:.2f} s")
        finally:
            shutil.rmtree(cache, ignore_errors=True)


if __name__ == "__main__":
    main()
