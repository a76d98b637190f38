"""The container's health check follows the port the server binds, not only the settings."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from urllib.parse import urlsplit

import pytest

from live_server import free_port, serve, server_env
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
def test_healthcheck_uses_the_port_given_by_the_flag(tmp_path: Path) -> None:
    port_file = tmp_path / "run" / "unsteady-frames.port"
    # The environment names another port, as in the image (UNSTEADY_FRAMES_PORT=8000).
    overrides = {
        "UNSTEADY_FRAMES_PORT": str(free_port()),
        "UNSTEADY_FRAMES_PORT_FILE": str(port_file),
    }
    env = server_env(overrides)
    with serve(overrides) as (base, _):
        port = urlsplit(base).port
        assert json.loads(port_file.read_text()) == {"host": "127.0.0.1", "port": port}
        healthy = run_healthcheck(env)
        assert healthy.returncode == 0, healthy.stderr
    gone = run_healthcheck(env)
    assert gone.returncode == 1
    assert f"127.0.0.1:{port}/healthz" in gone.stderr


def test_without_a_port_file_the_settings_decide(tmp_path: Path) -> None:
    settings = Settings(host="0.0.0.0", port=8123, port_file=tmp_path / "absent")
    assert served_address(settings) == ("0.0.0.0", 8123)
    assert health_url(*served_address(settings)) == "http://127.0.0.1:8123/healthz"
    assert health_url("::", 9000) == "http://[::1]:9000/healthz"
    assert health_url("10.1.2.3", 80) == "http://10.1.2.3:80/healthz"
