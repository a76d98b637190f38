"""``python -m service.cli.healthcheck``: exit 0 when the local server answers ``/healthz``.

This is the container's ``HEALTHCHECK``.  The console script records the
address it serves in the file ``UNSTEADY_FRAMES_PORT_FILE`` (the Dockerfile
sets it), so a server started with ``--port 9000`` is checked on 9000 whatever
``UNSTEADY_FRAMES_PORT`` says.  Without the file the address comes from the
settings (``UNSTEADY_FRAMES_HOST``, ``UNSTEADY_FRAMES_PORT``).  A wildcard
host (``0.0.0.0``, ``::``) is checked on loopback.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import urllib.error
import urllib.request
from collections.abc import Sequence
from pathlib import Path

from unsteady_frames.service.ops.settings import Settings, get_settings

TIMEOUT_S = 4.0
"""Seconds one check may take (the Dockerfile's HEALTHCHECK allows 5)."""

_LOOPBACK = {"": "127.0.0.1", "0.0.0.0": "127.0.0.1", "::": "::1"}


def record_address(path: Path | None, host: str, port: int) -> None:
    """Write ``{"host": host, "port": port}`` to ``path`` atomically (nothing if it is None)."""
    if path is None:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile("w", dir=path.parent, delete=False, suffix=".tmp") as out:
        json.dump({"host": host, "port": port}, out)
    os.replace(out.name, path)


def served_address(settings: Settings) -> tuple[str, int]:
    """Return the (host, port) the server recorded, else the settings' ones."""
    path = settings.port_file
    if path is not None and path.is_file():
        recorded = json.loads(path.read_text(encoding="utf-8"))
        return str(recorded["host"]), int(recorded["port"])
    return settings.host, settings.port


def health_url(host: str, port: int) -> str:
    """``http://HOST:PORT/healthz``, a wildcard host replaced by loopback."""
    host = _LOOPBACK.get(host, host)
    return f"http://[{host}]:{port}/healthz" if ":" in host else f"http://{host}:{port}/healthz"


def check(url: str, timeout: float = TIMEOUT_S) -> str | None:
    """None if ``url`` answers 200 within ``timeout`` seconds, else why not."""
    try:
        with urllib.request.urlopen(url, timeout=timeout) as answer:  # http only
            return None if answer.status == 200 else f"{url} answered {answer.status}"
    except (urllib.error.URLError, OSError) as error:
        return f"{url}: {error}"


def main(argv: Sequence[str] | None = None) -> int:
    """Exit status 0 (healthy) or 1 (unhealthy, with the reason on stderr)."""
    del argv
    host, port = served_address(get_settings())
    if port == 0:
        print("unhealthy: the server was started on port 0 (any port)", file=sys.stderr)
        return 1
    problem = check(health_url(host, port))
    if problem is not None:
        print(f"unhealthy: {problem}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
