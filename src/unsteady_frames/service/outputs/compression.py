"""gzip of answers: ISA-L's deflate (``isal``), in the worker for computed answers.

A computed answer (an analysis's JSON, CSV or Arrow bytes) is compressed in
the worker process that made it, when the client accepts gzip
(:func:`gzip_job`), so the event loop only sends it; every other answer of
at least :data:`GZIP_MINIMUM_BYTES` is compressed by :class:`GZipMiddleware`.
Both use ISA-L at :data:`GZIP_LEVEL`: on the report example's 201 kB of JSON
it takes 0.56 ms against zlib's 1.85 ms at level 1, and the result is 4 %
smaller (docs/benchmarks.md).  Without ``isal`` (a platform with no wheel)
zlib is used.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from starlette.datastructures import Headers
from starlette.middleware import gzip as starlette_gzip
from starlette.types import ASGIApp, Receive, Scope, Send

try:
    from isal import isal_zlib as deflate
except ImportError:  # pragma: no cover - isal has wheels for every platform we run on
    import zlib as deflate  # type: ignore[no-redef]

GZIP_MINIMUM_BYTES = 1400
"""Smallest body worth compressing: about one TCP segment (problems, /healthz go as they are)."""
GZIP_LEVEL = 1
"""Deflate level (ISA-L has 0 to 3): 6 % larger than zlib's level 6 on a 100 000-sample
answer at a fraction of the time; level 9, Starlette's default, would take a minute
(docs/benchmarks.md)."""
GZIP_WBITS = 16 + 15
"""A gzip header and trailer around a deflate stream with a 32 kB window."""


def accepts_gzip(headers: Mapping[str, str]) -> bool:
    """Whether the request's ``Accept-Encoding`` names gzip (the middleware's own test)."""
    return "gzip" in headers.get("accept-encoding", "")


def gzip_bytes(body: bytes) -> bytes:
    """``body`` as one gzip member at :data:`GZIP_LEVEL`."""
    compressor = deflate.compressobj(GZIP_LEVEL, deflate.DEFLATED, GZIP_WBITS)
    return compressor.compress(body) + compressor.flush()


@dataclass(frozen=True)
class EncodedBody:
    """An answer's bytes and the headers that say how they are encoded.

    Attributes
    ----------
    content : bytes
        The body as sent.
    headers : mapping of str to str
        ``Content-Encoding: gzip`` and ``Vary: Accept-Encoding`` when
        ``content`` is compressed; empty otherwise (the middleware then adds
        ``Vary`` itself to a large body).
    """

    content: bytes
    headers: Mapping[str, str] = field(default_factory=dict)

    def merged_headers(self, headers: Mapping[str, str]) -> dict[str, str]:
        """``headers`` with this body's, ``Vary`` values joined."""
        merged = {**headers, **self.headers}
        if "Vary" in headers and "Vary" in self.headers:
            merged["Vary"] = f"{headers['Vary']}, {self.headers['Vary']}"
        return merged


def gzip_job(function: Callable[..., bytes], *args: Any) -> EncodedBody:
    """``function(*args)``, gzip-compressed if it is at least :data:`GZIP_MINIMUM_BYTES`.

    A job for a worker process
    (:func:`unsteady_frames.service.execution.governed.run_governed_body`):
    the compression is part of the request's budget and off the event loop.
    """
    body = function(*args)
    if len(body) < GZIP_MINIMUM_BYTES:
        return EncodedBody(body)
    return EncodedBody(gzip_bytes(body), {"Content-Encoding": "gzip", "Vary": "Accept-Encoding"})


class _IsalGZipResponder(starlette_gzip.GZipResponder):
    """Starlette's responder with ISA-L's compressor."""

    @property
    def compressor(self) -> Any:
        if self._compressor is None:
            self._compressor = deflate.compressobj(  # type: ignore[assignment]
                self.compresslevel, deflate.DEFLATED, GZIP_WBITS
            )
        return self._compressor


class GZipMiddleware(starlette_gzip.GZipMiddleware):
    """Compress answers as Starlette's gzip middleware does, with ISA-L's deflate.

    The same rules: the size, the excluded types, and an answer that has a
    ``Content-Encoding`` already passes untouched.
    """

    def __init__(self, app: ASGIApp, minimum_size: int = GZIP_MINIMUM_BYTES) -> None:
        super().__init__(app, minimum_size=minimum_size, compresslevel=GZIP_LEVEL)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Answer ``scope`` through ISA-L's responder when the client accepts gzip."""
        if scope["type"] != "http" or not accepts_gzip(Headers(scope=scope)):
            await super().__call__(scope, receive, send)
            return
        responder = _IsalGZipResponder(
            self.app,
            self.minimum_size,
            compresslevel=self.compresslevel,
            thread_minimum_size=self.thread_minimum_size,
            exclude_content_types=self.exclude_content_types,
        )
        await responder(scope, receive, send)
