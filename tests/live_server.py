"""The console script as a subprocess on a free loopback port, for tests over a real socket."""

from __future__ import annotations

import os
import subprocess
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from test_server import SCRIPT, free_port, wait_healthy


@dataclass
class LiveServer:
    """A running ``unsteady-frames``: its base URL and what it logged (kept once it stopped)."""

    base_url: str
    log: Path
    final_log: str | None = None

    def log_lines(self) -> list[str]:
        text = self.final_log if self.final_log is not None else self.log.read_text()
        return text.splitlines()


@contextmanager
def live_server(env_extra: dict[str, str] | None = None) -> Iterator[LiveServer]:
    """Serve on 127.0.0.1 (no inherited ``UNSTEADY_FRAMES_*`` but ``env_extra``) until exit.

    Healthy before it yields; stopped with SIGTERM (then SIGKILL after 10 s) on exit,
    its log kept in :attr:`LiveServer.final_log`.
    """
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    env = {k: v for k, v in os.environ.items() if not k.startswith("UNSTEADY_FRAMES_")}
    env.update(env_extra or {})
    with tempfile.TemporaryDirectory() as scratch:
        log = Path(scratch) / "server.log"
        with log.open("wb") as sink:
            process = subprocess.Popen(
                [str(SCRIPT), "--host", "127.0.0.1", "--port", str(port)],
                stdout=sink,
                stderr=subprocess.STDOUT,
                env=env,
            )
        server = LiveServer(base, log)
        try:
            wait_healthy(base, process, log)
            yield server
        finally:
            process.terminate()
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
            server.final_log = log.read_text()
