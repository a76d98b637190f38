"""The real thing: the console script as a subprocess, a real socket, the core's numbers."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
import numpy as np
import pytest

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.examples import (
    REPORT_MAV,
    REPORT_MOTHERSHIP,
    REPORT_SAMPLES,
    REPORT_TIME_STOP,
)
from unsteady_frames.core.expressions.trajectory import compile_trajectory

pytestmark = pytest.mark.live

SCRIPT = Path(sys.executable).parent / "unsteady-frames"
STARTUP_TIMEOUT = 30.0


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def wait_healthy(base: str, process: subprocess.Popen[bytes], log: Path) -> None:
    deadline = time.monotonic() + STARTUP_TIMEOUT
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise AssertionError(f"server exited with {process.returncode}:\n{log.read_text()}")
        try:
            if httpx.get(f"{base}/healthz", timeout=1.0).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    raise AssertionError(f"/healthz not up within {STARTUP_TIMEOUT} s:\n{log.read_text()}")


@contextmanager
def serve(
    env_overrides: dict[str, str] | None = None,
    log_path: Path | None = None,
) -> Iterator[tuple[str, subprocess.Popen[bytes]]]:
    """Run the console script on a free loopback port until the block ends: (base URL, process).

    The environment is the caller's without ``UNSTEADY_FRAMES_*`` (plus
    ``env_overrides``); the server is up (``/healthz``) when the block starts
    and terminated (killed if it lingers) when it ends.  Its output goes to
    ``log_path`` if given (kept for the caller), else to a file removed at the end.
    """
    assert SCRIPT.exists(), f"{SCRIPT} missing: pip install -e . creates it"
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    env = {k: v for k, v in os.environ.items() if not k.startswith("UNSTEADY_FRAMES_")}
    env |= env_overrides or {}
    with tempfile.TemporaryDirectory() as scratch:
        log = log_path or Path(scratch) / "server.log"
        with log.open("wb") as sink:
            process = subprocess.Popen(
                [str(SCRIPT), "--host", "127.0.0.1", "--port", str(port)],
                stdout=sink,
                stderr=subprocess.STDOUT,
                env=env,
            )
        try:
            wait_healthy(base, process, log)
            yield base, process
        finally:
            process.terminate()
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def test_console_script_serves_the_report_example_over_a_socket() -> None:
    with serve() as (base, process):
        with httpx.Client(base_url=base, timeout=30.0) as client:
            example = client.get("/v1/examples/report").json()
            response = client.post("/v1/analyses", json=example)
            csv = client.post("/v1/analyses", json=example, headers={"accept": "text/csv"})
    assert response.status_code == 200, response.text
    assert response.headers["x-request-id"]
    assert "server" not in response.headers
    data = response.json()
    assert csv.status_code == 200
    assert len(csv.text.splitlines()) == 1 + REPORT_SAMPLES

    times = np.linspace(0.0, REPORT_TIME_STOP, REPORT_SAMPLES)
    core = analyze(compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV), times)
    np.testing.assert_array_equal(data["time"], times)
    np.testing.assert_array_equal(data["mav"]["position"], core.mav.position)
    np.testing.assert_array_equal(data["mav"]["velocity"]["direct"], core.mav.velocity.direct)
    np.testing.assert_array_equal(
        data["mav"]["acceleration"]["transport"], core.mav.acceleration.transport
    )
    np.testing.assert_array_equal(data["mothership"]["curvature"], core.mothership.curvature)
    np.testing.assert_array_equal(data["frame_motion"]["rotation"], core.frame_motion.rotation)
    assert data["consistency"]["consistent"] is True
    assert data["consistency"]["velocity"]["max_rel"] == core.consistency.velocity.max_rel
    assert process.returncode is not None
