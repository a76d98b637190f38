"""The first start after an install (numba's disk cache empty): the port is bound at once.

``/healthz`` answers within :data:`HEALTHY_WITHIN_S` of the process start while
the forkserver's preload still compiles the kernels (``/readyz`` is 503 then),
and ``/readyz`` turns 200 once they are compiled and the warm-up has run.  A
forkserver killed during its preload is started again: the server never exits.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
import psutil
import pytest

from live_server import (
    HOST,
    READY_WITHIN,
    free_port,
    server_env,
    start_script,
    stop_script,
    wait_until_up,
)

pytestmark = pytest.mark.live

HEALTHY_WITHIN_S = 2.0
"""Process start to the first ``/healthz`` 200, however cold the cache (on a machine at rest)."""
BIND_MARGIN_S = 0.75
"""Beyond the app's import: a loaded machine slows that import, which the bound then follows."""


def healthy_within() -> float:
    """:data:`HEALTHY_WITHIN_S`, or the app's import here and now plus :data:`BIND_MARGIN_S`.

    Importing the app (the core: numba, scipy, sympy) is all the server does
    before it binds; it takes 1.0 to 1.2 s at rest and twice that under a load
    of 5 on 2 cores, while the old start (the kernels compiled first) took 7 to 12 s.
    """
    started = time.monotonic()
    subprocess.run([sys.executable, "-c", "import unsteady_frames.service.api.app"], check=True)
    return max(HEALTHY_WITHIN_S, time.monotonic() - started + BIND_MARGIN_S)


@contextmanager
def cold_server() -> Iterator[tuple[str, subprocess.Popen[bytes], float, Path]]:
    """Start the console script on an empty ``NUMBA_CACHE_DIR``: (base URL, process, start, log)."""
    with tempfile.TemporaryDirectory() as scratch:
        cache, log = Path(scratch) / "numba", Path(scratch) / "server.log"
        cache.mkdir()
        port = free_port()
        started = time.monotonic()
        process = start_script(port, server_env({"NUMBA_CACHE_DIR": str(cache)}), log)
        try:
            yield f"http://{HOST}:{port}", process, started, log
        finally:
            stop_script(process)


def first_health(base: str, started: float, log: Path) -> float:
    """Poll ``/healthz`` every 20 ms; the seconds from ``started`` to its first 200."""
    deadline = started + 30.0
    while time.monotonic() < deadline:
        try:
            if httpx.get(f"{base}/healthz", timeout=1.0).status_code == 200:
                return time.monotonic() - started
        except httpx.TransportError:
            pass
        time.sleep(0.02)
    raise AssertionError(f"/healthz never answered:\n{log.read_text()}")


def forkservers(process: subprocess.Popen[bytes]) -> list[psutil.Process]:
    """Return the server's forkserver processes (``python -c 'from multiprocessing...'``)."""
    found = []
    for child in psutil.Process(process.pid).children(recursive=True):
        try:
            if any("forkserver" in part for part in child.cmdline()):
                found.append(child)
        except psutil.NoSuchProcess:
            pass
    return found


def test_healthz_answers_at_once_and_readyz_once_the_kernels_compiled() -> None:
    bound = healthy_within()
    with cold_server() as (base, process, started, log):
        healthy = first_health(base, started, log)
        not_ready = httpx.get(f"{base}/readyz", timeout=2.0)
        compiling = forkservers(process)
        wait_until_up(f"{base}/readyz", process, log.read_text, READY_WITHIN)
        ready = time.monotonic() - started
        assert healthy < bound, f"/healthz after {healthy:.2f} s > {bound:.2f}:\n{log.read_text()}"
    assert not_ready.status_code == 503, not_ready.text
    assert not_ready.json()["type"].endswith("not-ready")
    assert compiling, "no forkserver while /readyz was 503"
    assert healthy < ready < READY_WITHIN


def test_a_forkserver_killed_while_compiling_is_started_again() -> None:
    with cold_server() as (base, process, started, log):
        first_health(base, started, log)
        deadline = time.monotonic() + 10.0
        while not (victims := forkservers(process)) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert victims, log.read_text()
        assert httpx.get(f"{base}/readyz", timeout=2.0).status_code == 503
        for victim in victims:
            victim.kill()
        wait_until_up(f"{base}/readyz", process, log.read_text, READY_WITHIN)
        assert process.poll() is None
        assert httpx.get(f"{base}/healthz", timeout=2.0).status_code == 200
        replacements = forkservers(process)
    assert replacements
    assert not {p.pid for p in victims} & {p.pid for p in replacements}
