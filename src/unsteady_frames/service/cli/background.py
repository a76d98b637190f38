"""The service on a free loopback port in a background thread (tests, notebooks).

::

    with background_server() as base_url:      # "http://127.0.0.1:54321"
        httpx.get(f"{base_url}/healthz")

A real uvicorn server on a real socket (bound to port 0, so it never
collides), the app built by :func:`unsteady_frames.service.api.app.create_app`; leaving the block
stops it.
"""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import uvicorn

from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.settings import Settings

STARTUP_TIMEOUT_S = 30.0


@contextmanager
def background_server(
    settings: Settings | None = None,
    *,
    app: Callable[..., Any] | None = None,
    host: str = "127.0.0.1",
) -> Iterator[str]:
    """Serve ``app`` (default: ``create_app(settings)``) until the block ends; yields the base URL.

    Raises RuntimeError if the server has not started within
    :data:`STARTUP_TIMEOUT_S` seconds.
    """
    listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    listener.bind((host, 0))
    port = int(listener.getsockname()[1])
    config = uvicorn.Config(
        app if app is not None else create_app(settings),
        log_level="warning",
        access_log=False,
        server_header=False,
    )
    server = uvicorn.Server(config)
    thread = threading.Thread(
        target=server.run,
        kwargs={"sockets": [listener]},
        name="unsteady-frames-server",
        daemon=True,
    )
    thread.start()
    try:
        deadline = time.monotonic() + STARTUP_TIMEOUT_S
        while not server.started:
            if not thread.is_alive() or time.monotonic() > deadline:
                raise RuntimeError("the background server did not start")
            time.sleep(0.01)
        yield f"http://{host}:{port}"
    finally:
        server.should_exit = True
        thread.join(timeout=10.0)
        listener.close()
