"""Spooled answers: their disk budget, their streaming, and a full disk.

A long answer is written by a worker to a file of the executor's spool
directory, then streamed from there (:func:`spooled_response`).  Three bounds
keep those files from filling the disk:

- :class:`SpoolLedger` counts the bytes of every spool file being written or
  streamed (the estimate while it is written, its size once it is).  A
  request that would take it past ``UNSTEADY_FRAMES_MAX_SPOOL_MB`` is 503
  ``server-busy`` with ``Retry-After``, before any work.
- The stream watches the client: when it disconnects, the file (already
  unlinked) is closed at once and its bytes freed.
- A client that reads slower than ``UNSTEADY_FRAMES_MIN_SEND_BYTES_PER_S`` on
  average, once ``UNSTEADY_FRAMES_SEND_GRACE_S`` has passed, is disconnected
  and its file closed.

A full disk (``ENOSPC``, ``EDQUOT``) while a spool file or an upload is
written is 503 ``server-busy`` with ``Retry-After`` (:func:`disk_full_is_busy`).
"""

from __future__ import annotations

import asyncio
import contextlib
import errno
import os
import time
from collections.abc import Iterator, Mapping
from typing import BinaryIO, NoReturn

from starlette.responses import Response
from starlette.types import Receive, Scope, Send

from unsteady_frames.service.errors.catalogue import SERVER_BUSY
from unsteady_frames.service.ops.logger import logger
from unsteady_frames.service.ops.refusals import refuse

MB = 1_000_000
CHUNK_BYTES = 1 << 19
"""Bytes read from a spool file and sent at a time (512 KiB)."""
DISK_FULL = frozenset({errno.ENOSPC, errno.EDQUOT})
"""The errors of a write to a full disk or past a quota."""
DISK_FULL_RETRY_S = 30.0
"""``Retry-After`` of a refusal for a full disk or a full spool budget."""


class SpoolLedger:
    """Bytes of spool files on disk (written or streamed) against a cap, in one process."""

    def __init__(self, cap_mb: float) -> None:
        self.cap_bytes = int(cap_mb * MB)
        self.used_bytes = 0

    def reserve(self, nbytes: int) -> Reservation:
        """Count ``nbytes`` more; 503 ``server-busy`` if that passes the cap."""
        if self.used_bytes + nbytes > self.cap_bytes:
            refuse(
                SERVER_BUSY,
                f"Long answers being written or sent hold {self.used_bytes / MB:.0f} MB of "
                f"the spool's {self.cap_bytes / MB:.0f} MB (UNSTEADY_FRAMES_MAX_SPOOL_MB); "
                f"this one needs about {nbytes / MB:.0f} MB more. Retry later or ask for "
                "fewer samples.",
                retry_after_s=DISK_FULL_RETRY_S,
            )
        self.used_bytes += nbytes
        return Reservation(self, nbytes)


class Reservation:
    """One spool file's share of a :class:`SpoolLedger`; :meth:`release` gives it back."""

    def __init__(self, ledger: SpoolLedger, nbytes: int) -> None:
        self._ledger = ledger
        self.nbytes = nbytes

    def resize(self, nbytes: int) -> None:
        """Count ``nbytes`` (the written file's size) instead of the estimate."""
        self._ledger.used_bytes += nbytes - self.nbytes
        self.nbytes = nbytes

    def release(self) -> None:
        """Give the bytes back (again: nothing)."""
        self.resize(0)


def is_disk_full(exc: BaseException) -> bool:
    """Whether ``exc`` is a write refused for lack of space or quota."""
    return isinstance(exc, OSError) and exc.errno in DISK_FULL


@contextlib.contextmanager
def disk_full_is_busy(what: str) -> Iterator[None]:
    """Turn ``ENOSPC``/``EDQUOT`` raised in the block into 503 ``server-busy``.

    ``what`` names what was being written (e.g. "the answer's spool file").
    """
    try:
        yield
    except OSError as exc:
        if not is_disk_full(exc):
            raise
        refuse_disk_full(what, exc)


def refuse_disk_full(what: str, exc: BaseException) -> NoReturn:
    """Log ``exc`` (a full disk while writing ``what``) and raise 503 ``server-busy``."""
    logger.error("disk full while writing %s: %s", what, exc)
    refuse(
        SERVER_BUSY,
        f"The server's temporary disk is full; {what} could not be written. Retry later.",
        retry_after_s=DISK_FULL_RETRY_S,
    )


def discard(path: str) -> None:
    """Remove a spool file a failed or cancelled job may have left."""
    with contextlib.suppress(FileNotFoundError):
        os.unlink(path)


async def _disconnected(receive: Receive) -> None:
    """Return when the client has gone (the body was read before: nothing else comes)."""
    while (await receive())["type"] != "http.disconnect":
        pass


class SpooledFileResponse(Response):
    """Stream an open (unlinked) spool file; close it when done, gone or too slow.

    ``min_rate`` is in bytes per second (0: no minimum), ``grace_s`` in seconds
    from the first byte; the reservation is released when the file is closed.
    """

    def __init__(
        self,
        handle: BinaryIO,
        reservation: Reservation,
        media_type: str,
        headers: Mapping[str, str],
        min_rate: float,
        grace_s: float,
    ) -> None:
        size = os.fstat(handle.fileno()).st_size
        super().__init__(None, 200, {**headers, "Content-Length": str(size)}, media_type)
        self.handle, self.reservation = handle, reservation
        self.min_rate, self.grace_s = min_rate, grace_s

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Send the file in chunks, watching for the client's disconnect and pace."""
        gone = asyncio.ensure_future(_disconnected(receive))
        try:
            await send({"type": "http.response.start", "status": 200, "headers": self.raw_headers})
            await self._stream(send, gone)
        finally:
            gone.cancel()
            self.handle.close()
            self.reservation.release()

    async def _stream(self, send: Send, gone: asyncio.Future[None]) -> None:
        started, sent = time.monotonic(), 0
        while True:
            chunk = await asyncio.to_thread(self.handle.read, CHUNK_BYTES)
            sent += len(chunk)
            sending = asyncio.ensure_future(
                send({"type": "http.response.body", "body": chunk, "more_body": bool(chunk)})
            )
            timeout = None
            if self.min_rate > 0:
                timeout = max(0.0, started + self.grace_s + sent / self.min_rate - time.monotonic())
            done, _ = await asyncio.wait(
                {sending, gone}, timeout=timeout, return_when="FIRST_COMPLETED"
            )
            if sending not in done:
                sending.cancel()
                if gone not in done:
                    logger.warning(
                        "client read a spooled answer slower than %g bytes/s "
                        "(UNSTEADY_FRAMES_MIN_SEND_BYTES_PER_S): disconnected after %d bytes",
                        self.min_rate,
                        sent,
                    )
                return  # the server closes the connection of an unfinished answer
            sending.result()
            if not chunk:
                return


def spooled_response(
    path: str,
    reservation: Reservation,
    media_type: str,
    headers: Mapping[str, str],
    min_rate: float,
    grace_s: float,
) -> Response:
    """Stream the file ``path`` (then gone: it is unlinked once opened) as the body.

    The reservation is resized to the file's size now and released when the
    file is closed.
    """
    handle = open(path, "rb")  # closed by the response
    os.unlink(path)
    try:
        reservation.resize(os.fstat(handle.fileno()).st_size)
        return SpooledFileResponse(handle, reservation, media_type, headers, min_rate, grace_s)
    except BaseException:
        handle.close()
        raise
