"""The server's own process stays light: figures are drawn in a worker, not imported here.

The routes read only :mod:`unsteady_frames.service.outputs.figures.options`; matplotlib (about 0.6 s
of import on this machine, on the way to ``/healthz``) loads in the worker that
draws the first figure.  Checked on the console script over a real socket, in
the memory map of the running process, as the container runs it.
"""

from __future__ import annotations

from pathlib import Path

import httpx
import pytest

from live_server import LiveServer
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

pytestmark = pytest.mark.live

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _maps_matplotlib(pid: int) -> bool:
    """Whether a file of the matplotlib package is mapped into process ``pid``."""
    return "/matplotlib/" in Path(f"/proc/{pid}/maps").read_text()


def test_the_server_process_draws_no_figure_and_loads_no_matplotlib() -> None:
    with LiveServer() as server:
        assert not _maps_matplotlib(server.pid)
        response = httpx.post(
            f"{server.base}/v1/figures/frames?format=png&width=400&height=300",
            json=REPORT_EXAMPLE,
            timeout=60.0,
        )
        assert response.status_code == 200, response.text
        assert response.content.startswith(PNG_SIGNATURE)
        assert not _maps_matplotlib(server.pid)
