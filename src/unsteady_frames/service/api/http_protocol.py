"""Uvicorn's httptools protocol with bounds on header size and on the time to send a request.

Uvicorn limits neither with httptools (its h11 option bounds the size only,
and is slower).  :class:`BoundedHttpToolsProtocol` answers 431 and closes
the connection once a request's line and headers pass
``UNSTEADY_FRAMES_MAX_HEADER_BYTES``, and 408 when they are not complete
``UNSTEADY_FRAMES_HEADER_TIMEOUT_S`` after the connection opened or the
request began (a slow-loris client).  The body then has
``UNSTEADY_FRAMES_BODY_TIMEOUT_S``, plus one second for every
``UNSTEADY_FRAMES_BODY_MIN_BYTES_PER_S`` bytes it has sent: a client that
trickles its body slower than that rate is answered 408 (or, if an answer has
begun, cut off) and its connection closed.  The body's size is bounded by the app
(:class:`unsteady_frames.service.api.middleware.BodySizeLimitMiddleware`), idle keep-alive
connections by uvicorn's ``timeout_keep_alive``.  Production still runs
behind a reverse proxy, which should set the same limits (README).
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from typing import Any

from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

from unsteady_frames.service.ops.settings import get_settings

_CLOSE = b"content-length: 0\r\nconnection: close\r\n\r\n"


class _Timer:
    """One of a connection's timers: :meth:`arm` (re)starts it, :meth:`disarm` stops it."""

    def __init__(self, loop: asyncio.AbstractEventLoop, due: Callable[[], None]) -> None:
        self._loop = loop
        self._due = due
        self._handle: asyncio.TimerHandle | None = None

    def arm(self, delay_s: float) -> None:
        """Call ``due`` in ``delay_s`` seconds, instead of when it was due before."""
        self.disarm()
        self._handle = self._loop.call_later(delay_s, self._fire)

    def disarm(self) -> None:
        """Do not call ``due``."""
        if self._handle is not None:
            self._handle.cancel()
            self._handle = None

    def _fire(self) -> None:
        self._handle = None
        self._due()


class BoundedHttpToolsProtocol(HttpToolsProtocol):
    """:class:`HttpToolsProtocol` plus the header-size, header-time and body-time limits."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        settings = get_settings()
        self._max_header_bytes = settings.max_header_bytes
        self._header_timeout_s = settings.header_timeout_s
        self._header_bytes = 0
        self._too_large = False
        self._header_timer = _Timer(self.loop, lambda: self._time_out(answer=True))
        self._body_timeout_s = settings.body_timeout_s
        self._body_min_rate = settings.body_min_bytes_per_s
        self._body_started = 0.0
        self._body_bytes = 0
        self._body_timer = _Timer(self.loop, self._check_body_rate)

    def _time_out(self, answer: bool) -> None:
        """Answer 408 if ``answer`` and close the connection."""
        if self.transport is None or self.transport.is_closing():
            return
        if answer:
            self.transport.write(b"HTTP/1.1 408 Request Timeout\r\n" + _CLOSE)
        self.transport.close()

    def _check_body_rate(self) -> None:
        """Time the body out, unless the bytes it has sent earned it more time."""
        allowed = self._body_timeout_s + self._body_bytes / self._body_min_rate
        left = allowed - (self.loop.time() - self._body_started)
        if left > 0:
            self._body_timer.arm(left)
        else:  # the request's own answer may have begun (a route that ignores its body)
            self._time_out(answer=not self.cycle.response_started)

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        """Start the header timer of the connection's first request."""
        super().connection_made(transport)
        self._header_timer.arm(self._header_timeout_s)

    def connection_lost(self, exc: Exception | None) -> None:
        """Stop the header and body timers."""
        self._header_timer.disarm()
        self._body_timer.disarm()
        super().connection_lost(exc)

    def on_message_begin(self) -> None:
        """Start counting header bytes and the header timer of a new request."""
        super().on_message_begin()
        self._header_bytes = 0
        self._header_timer.arm(self._header_timeout_s)

    def _count(self, size: int) -> None:
        self._header_bytes += size
        if self._header_bytes > self._max_header_bytes:
            self._too_large = True
            raise ValueError("request headers too large")  # the parser stops: a 400, sent as 431

    def on_url(self, url: bytes) -> None:
        """Count the URL's bytes against the header limit."""
        self._count(len(url))
        super().on_url(url)

    def on_header(self, name: bytes, value: bytes) -> None:
        """Count a header's bytes against the header limit."""
        self._count(len(name) + len(value) + 4)
        super().on_header(name, value)

    def on_headers_complete(self) -> None:
        """Stop the header timer (the headers came in time) and start the body's."""
        self._header_timer.disarm()
        super().on_headers_complete()
        self._body_started = self.loop.time()
        self._body_bytes = 0
        self._body_timer.arm(self._body_timeout_s)

    def on_body(self, body: bytes) -> None:
        """Count the body's bytes: each earns the client time at the minimum rate."""
        self._body_bytes += len(body)
        super().on_body(body)

    def on_message_complete(self) -> None:
        """Stop the body timer: the whole request came in time."""
        self._body_timer.disarm()
        super().on_message_complete()

    def send_400_response(self, msg: str) -> None:
        """Answer 431 when the headers were too large, else uvicorn's 400."""
        if not self._too_large:
            super().send_400_response(msg)
            return
        self._header_timer.disarm()
        self._body_timer.disarm()
        self.transport.write(b"HTTP/1.1 431 Request Header Fields Too Large\r\n" + _CLOSE)
        self.transport.close()
