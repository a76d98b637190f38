"""The container's health check follows the port the server binds, not only the settings."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from tests.service.cli.test_server import SCRIPT, free_port, wait_healthy
from unsteady_frames.service.cli.healthcheck import health_url, served_address
from unsteady_frames.service.ops.settings import Settings


def run_healthcheck(env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "unsteady_frames.service.cli.healthcheck"],
        env=env,
        capture_output=True,
        text=True,
        timeout=30,
        check=False,
    )


@pytest.mark.live
def test_healthcheck_uses_the_port_given_by_the_flag() -> None:
    port, other = free_port(), free_port()
    with tempfile.TemporaryDirectory() as scratch:
        port_file = Path(scratch) / "run" / "unsteady-frames.port"
        env = {k: v for k, v in os.environ.items() if not k.startswith("UNSTEADY_FRAMES_")}
        # The environment names another port, as in the image (UNSTEADY_FRAMES_PORT=8000).
        env |= {"UNSTEADY_FRAMES_PORT": str(other), "UNSTEADY_FRAMES_PORT_FILE": str(port_file)}
        log = Path(scratch) / "server.log"
        with log.open("wb") as sink:
            process = subprocess.Popen(
                [str(SCRIPT), "--host", "127.0.0.1", "--port", str(port)],
                stdout=sink,
                stderr=subprocess.STDOUT,
                env=env,
            )
        try:
            wait_healthy(f"http://127.0.0.1:{port}", process, log)
            assert json.loads(port_file.read_text()) == {"host": "127.0.0.1", "port": port}
            healthy = run_healthcheck(env)
            assert healthy.returncode == 0, healthy.stderr
        finally:
            process.terminate()
            process.wait(timeout=30)
        gone = run_healthcheck(env)
        assert gone.returncode == 1
        assert f"127.0.0.1:{port}/healthz" in gone.stderr


def test_without_a_port_file_the_settings_decide(tmp_path: Path) -> None:
    settings = Settings(host="0.0.0.0", port=8123, port_file=tmp_path / "absent")
    assert served_address(settings) == ("0.0.0.0", 8123)
    assert health_url(*served_address(settings)) == "http://127.0.0.1:8123/healthz"
    assert health_url("::", 9000) == "http://[::1]:9000/healthz"
    assert health_url("10.1.2.3", 80) == "http://10.1.2.3:80/healthz"
