"""``unsteady-frames``: start the service with uvicorn, or run a subcommand.

``unsteady-frames [serve] [--host ...]`` serves; ``unsteady-frames analyze``,
``figure`` and ``batch`` run the service's work locally, without a server
(:mod:`unsteady_frames.service.cli`; this module only dispatches to them).

Host, port and workers come from the flags, else from the environment
(``UNSTEADY_FRAMES_HOST``, ``_PORT``, ``_WORKERS``, ``_LOG_LEVEL``), else the
defaults of :class:`~unsteady_frames.service.ops.settings.Settings`.  The limits are environment
only.
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
from collections.abc import Sequence
from typing import Any

import uvicorn

from unsteady_frames.service.api.http_protocol import BoundedHttpToolsProtocol
from unsteady_frames.service.cli.healthcheck import record_address
from unsteady_frames.service.ops import startup
from unsteady_frames.service.ops.log_format import log_config
from unsteady_frames.service.ops.settings import Settings, get_settings

APP_FACTORY = "unsteady_frames.service.api.app:create_app"
SUBCOMMANDS = {
    "analyze": "unsteady_frames.service.cli.analyze",
    "figure": "unsteady_frames.service.cli.figure",
    "batch": "unsteady_frames.service.cli.batch",
}
"""Subcommand -> its module (a ``main(argv) -> int``); anything else is the server's flags."""


def server_options(settings: Settings, host: str, port: int, workers: int) -> dict[str, Any]:
    """Keyword arguments of :func:`uvicorn.run` (shared with ``bench/bench_http.py``)."""
    return {
        "host": host,
        "port": port,
        "workers": workers,
        "log_level": settings.log_level,
        "log_config": log_config(settings.log_level, settings.log_format),
        "access_log": settings.access_log,
        "server_header": False,
        "http": BoundedHttpToolsProtocol,  # header size and header-read time bounded
        "timeout_graceful_shutdown": settings.shutdown_timeout_s,  # SIGTERM drains this long
    }


def parse_args(argv: Sequence[str] | None, settings: Settings) -> argparse.Namespace:
    """Parse the server's command line; defaults come from ``settings``."""
    parser = argparse.ArgumentParser(
        prog="unsteady-frames",
        description="Serve the Unsteady Frames API (open /docs once it runs).",
        epilog=(
            "Subcommands, run without a server: unsteady-frames analyze | figure | batch "
            "(each with --help)."
        ),
    )
    parser.add_argument(
        "--host", default=settings.host, help="interface to bind (UNSTEADY_FRAMES_HOST)"
    )
    parser.add_argument(
        "--port", type=int, default=settings.port, help="TCP port (UNSTEADY_FRAMES_PORT)"
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=settings.workers,
        help="worker processes (UNSTEADY_FRAMES_WORKERS)",
    )
    args = parser.parse_args(argv)
    if not 0 <= args.port <= 65535:
        parser.error(f"--port must be 0 to 65535; got {args.port}")
    if args.workers < 1:
        parser.error(f"--workers must be at least 1; got {args.workers}")
    return args


def _exit_cleanly(signum: int, frame: object) -> None:
    sys.exit(0)


def main(argv: Sequence[str] | None = None) -> None:
    """Console-script entry point: a subcommand, else serve (``serve`` may be said).

    On SIGTERM uvicorn stops accepting, drains in-flight requests for at most
    ``UNSTEADY_FRAMES_SHUTDOWN_TIMEOUT_S``, runs the app's shutdown (which stops
    the worker processes), then raises the signal again: this handler makes
    that an exit with status 0, a clean stop.

    First the numba cache is seeded (:func:`unsteady_frames.service.ops.startup.seed_numba_cache`),
    and, with a warm cache, before uvicorn imports the app the workers' forkserver is started
    (:func:`unsteady_frames.service.ops.startup.start_forkserver`): start to ready is then about
    the longer of the two imports, not their sum.  With a cold cache the app's lifespan starts
    it, without waiting for its preload: the port is bound at once, ``/readyz`` says when the
    kernels are compiled.
    """
    startup.seed_numba_cache()  # before anything imports numba
    args_list = list(sys.argv[1:] if argv is None else argv)
    if args_list and args_list[0] in SUBCOMMANDS:
        command = importlib.import_module(SUBCOMMANDS[args_list[0]])
        sys.exit(command.main(args_list[1:]))
    if args_list and args_list[0] == "serve":
        args_list = args_list[1:]
    argv = args_list
    settings = get_settings()
    args = parse_args(argv, settings)
    record_address(settings.port_file, args.host, args.port)
    startup.start_forkserver(args.workers)  # a warm cache: its preload overlaps our imports
    signal.signal(signal.SIGTERM, _exit_cleanly)
    uvicorn.run(
        APP_FACTORY, factory=True, **server_options(settings, args.host, args.port, args.workers)
    )


if __name__ == "__main__":
    main()
