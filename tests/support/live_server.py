"""A real server process for tests: the console script on a free loopback port.

:func:`serve` runs ``unsteady-frames`` for a ``with`` block once ``/healthz``
answers.  ``LiveServer`` starts it with extra environment (a small budget, few
slots), waits for ``/readyz``, and measures the CPU time and resident memory
of its whole process tree (uvicorn, the forkserver, the workers) with psutil.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import TracebackType
from typing import Any

import httpx
import psutil

SCRIPT = Path(sys.executable).parent / "unsteady-frames"
HOST = "127.0.0.1"
HEALTHY_WITHIN = 30.0
"""Seconds :func:`serve` waits for ``/healthz``."""
READY_WITHIN = 60.0
"""Seconds ``LiveServer`` waits for ``/readyz`` (the warm-up analysis included)."""


def free_port() -> int:
    """Return a free TCP port on the loopback interface."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind((HOST, 0))
        return int(probe.getsockname()[1])


def server_env(overrides: dict[str, str] | None = None) -> dict[str, str]:
    """Return this process's environment without ``UNSTEADY_FRAMES_*``, plus ``overrides``."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("UNSTEADY_FRAMES_")}
    return env | (overrides or {})


def start_script(
    port: int, env: dict[str, str], log: Path, *options: str, cwd: Path | None = None
) -> subprocess.Popen[bytes]:
    """Start the console script on ``HOST:port`` with ``options``, its output to ``log``."""
    assert SCRIPT.exists(), f"{SCRIPT} missing: pip install -e . creates it"
    with log.open("wb") as sink:
        return subprocess.Popen(
            [str(SCRIPT), "--host", HOST, "--port", str(port), *options],
            stdout=sink,
            stderr=subprocess.STDOUT,
            env=env,
            cwd=cwd,
        )


def wait_until_up(
    url: str, process: subprocess.Popen[bytes], log: Callable[[], str], within: float
) -> None:
    """Poll ``url`` until it answers 200 (``within`` seconds at most).

    Raises AssertionError, with the server's ``log()``, if the server exits or
    the time runs out first.
    """
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise AssertionError(f"server exited with {process.returncode}:\n{log()}")
        try:
            if httpx.get(url, timeout=2.0).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    raise AssertionError(f"{url} not 200 within {within} s:\n{log()}")


@contextmanager
def serve(
    env_overrides: dict[str, str] | None = None,
    log_path: Path | None = None,
) -> Iterator[tuple[str, subprocess.Popen[bytes]]]:
    """Run the console script on a free loopback port until the block ends: (base URL, process).

    The environment is :func:`server_env` of ``env_overrides``; the server is up
    (``/healthz``) when the block starts and terminated (killed if it
    lingers) when it ends.  Its output goes to ``log_path`` if given (kept for the
    caller), else to a file removed at the end.
    """
    port = free_port()
    base = f"http://{HOST}:{port}"
    with tempfile.TemporaryDirectory() as scratch:
        log = log_path or Path(scratch) / "server.log"
        process = start_script(port, server_env(env_overrides), log)
        try:
            wait_until_up(f"{base}/healthz", process, log.read_text, HEALTHY_WITHIN)
            yield base, process
        finally:
            stop_script(process)


def stop_script(process: subprocess.Popen[bytes]) -> None:
    """Terminate the server ``process``; kill it if it lingers past 10 s."""
    process.terminate()
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def _tree(pid: int) -> list[psutil.Process]:
    try:
        root = psutil.Process(pid)
        return [root, *root.children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


class LiveServer:
    """Run the console script on a free loopback port, for a ``with`` block.

    ``with LiveServer({"UNSTEADY_FRAMES_REQUEST_TIMEOUT_S": "2"}) as server: ...``
    """

    def __init__(self, env: dict[str, str] | None = None, workers: int = 1) -> None:
        self.port = free_port()
        self.base = f"http://{HOST}:{self.port}"
        self.env = server_env({"UNSTEADY_FRAMES_ACCESS_LOG": "false", **(env or {})})
        self.workers = workers
        self._scratch = tempfile.TemporaryDirectory()
        self.log = Path(self._scratch.name) / "server.log"
        self.process: subprocess.Popen[bytes] | None = None

    def __enter__(self) -> LiveServer:
        """Start the server and wait until it is ready."""
        self.process = start_script(
            self.port,
            self.env,
            self.log,
            *("--workers", str(self.workers)),
            cwd=self.log.parent,  # the installed service, whatever the directory
        )
        try:
            wait_until_up(f"{self.base}/readyz", self.process, self.text, READY_WITHIN)
        except AssertionError:
            self.stop()
            raise
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        """Stop the server and remove its scratch directory."""
        self.stop()
        self._scratch.cleanup()

    def text(self) -> str:
        """Return the server's log so far."""
        return self.log.read_text(errors="replace")

    @property
    def pid(self) -> int:
        """Return the server's process id."""
        assert self.process is not None
        return self.process.pid

    def stop(self) -> None:
        """Stop the server with SIGTERM (its process tree killed after 30 s)."""
        process = self.process
        if process is None or process.poll() is not None:
            return
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            for child in _tree(process.pid):
                child.kill()
            process.wait()

    def cpu_seconds(self) -> float:
        """User plus system CPU time of every live process of the server's tree."""
        total = 0.0
        for proc in _tree(self.pid):
            try:
                times = proc.cpu_times()
            except psutil.NoSuchProcess:
                continue
            total += times.user + times.system
        return total

    def rss_bytes(self) -> int:
        """Return the resident memory summed over the server's process tree, in bytes.

        Shared pages are counted in each process, so this is an upper bound.
        """
        total = 0
        for proc in _tree(self.pid):
            try:
                total += proc.memory_info().rss
            except psutil.NoSuchProcess:
                continue
        return total

    def pss_bytes(self) -> int:
        """Proportional set size summed over the tree: shared pages counted once."""
        total = 0
        for proc in _tree(self.pid):
            try:
                total += proc.memory_full_info().pss
            except (psutil.NoSuchProcess, psutil.AccessDenied, AttributeError):
                continue
        return total

    def cpu_growth(
        self, settle_s: float = 1.0, window_s: float = 2.0, quiet_within_s: float = 0.0
    ) -> float:
        """Return the CPU seconds the tree used in ``window_s`` after ``settle_s``.

        A replaced worker starts in the settle time; near 0 when the work has stopped.
        With ``quiet_within_s``, the window starts after the first two 0.25 s steps in
        a row (after ``settle_s``) in each of which the tree used under 0.03 s of CPU
        (replacement workers started: one quiet step can fall between a worker's
        death and its replacement's start), or ``quiet_within_s`` after ``settle_s``
        at the latest: work that was not stopped keeps the tree busy past that and
        still shows in the window.
        """
        time.sleep(settle_s)
        deadline = time.monotonic() + quiet_within_s
        before = self.cpu_seconds()
        quiet_steps = 0
        while time.monotonic() < deadline and quiet_steps < 2:
            time.sleep(0.25)
            now = self.cpu_seconds()
            quiet_steps = quiet_steps + 1 if now - before < 0.03 else 0
            before = now
        before = self.cpu_seconds()
        time.sleep(window_s)
        return self.cpu_seconds() - before


def post_in_background(
    url: str, timeout: float = 60, **request: Any
) -> Callable[[], httpx.Response]:
    """Send ``httpx.post(url, **request)`` from a thread; return what waits for its answer.

    For a test that acts on the server (kills a worker, sends a signal, sends a
    second request) while the first request is being served.
    """
    answers: list[httpx.Response] = []
    thread = threading.Thread(
        target=lambda: answers.append(httpx.post(url, timeout=timeout, **request))
    )
    thread.start()

    def answer() -> httpx.Response:
        thread.join(timeout=timeout)
        (response,) = answers
        return response

    return answer


class PeakMemory:
    """Sample a server's tree memory every ``interval_s`` in a thread.

    ``peak`` (summed RSS, an upper bound) and ``peak_pss`` (shared pages counted once),
    in bytes.
    """

    def __init__(self, server: LiveServer, interval_s: float = 0.05) -> None:
        self.server = server
        self.interval_s = interval_s
        self.peak = 0
        self.peak_pss = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        while not self._stop.is_set():
            self.peak = max(self.peak, self.server.rss_bytes())
            self.peak_pss = max(self.peak_pss, self.server.pss_bytes())
            self._stop.wait(self.interval_s)

    def __enter__(self) -> PeakMemory:
        """Start sampling."""
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        """Stop sampling and wait for the thread."""
        self._stop.set()
        self._thread.join()
