"""Admission control: a bounded number of requests computing, a bounded queue, then 503.

Two lanes, so that small requests never wait behind large ones
(:class:`unsteady_frames.service.execution.governed.Executor`): the heavy lane runs at most
``UNSTEADY_FRAMES_MAX_CONCURRENT`` jobs on workers of lower CPU priority, the
light lane on a worker of its own.  The heavy lane queues at most
``UNSTEADY_FRAMES_QUEUE_SIZE`` requests, the light lane four times as many; a
request beyond that, or one whose budget runs out while it waits, is refused
with 503 ``server-busy`` and ``Retry-After``.
"""

from __future__ import annotations

import asyncio
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from unsteady_frames.service.errors.catalogue import SERVER_BUSY
from unsteady_frames.service.ops.refusals import refuse


class Lane:
    """``slots`` jobs at once, ``queue_size`` waiting; asyncio, one event loop."""

    def __init__(self, name: str, slots: int, queue_size: int, retry_after_s: float) -> None:
        self.name = name
        self.slots = slots
        self.queue_size = queue_size
        self.retry_after_s = retry_after_s
        self.running = 0
        self.waiting = 0
        self._semaphore: asyncio.Semaphore | None = None

    def _busy(self, why: str) -> None:
        refuse(
            SERVER_BUSY,
            f"The server is busy ({why}); retry in {self.retry_after_s:.0f} s.",
            retry_after_s=self.retry_after_s,
        )

    @asynccontextmanager
    async def slot(self, wait_s: float) -> AsyncIterator[None]:
        """Hold one slot for the block; wait at most ``wait_s`` seconds for it."""
        if self._semaphore is None:
            self._semaphore = asyncio.Semaphore(self.slots)
        semaphore = self._semaphore
        if semaphore.locked():
            if self.waiting >= self.queue_size:
                self._busy(f"{self.running} {self.name} requests computing, {self.waiting} queued")
            self.waiting += 1
            try:
                await asyncio.wait_for(semaphore.acquire(), timeout=max(wait_s, 0.0))
            except TimeoutError:
                self._busy(f"no {self.name} computation slot freed within the request's budget")
            finally:
                self.waiting -= 1
        else:
            await semaphore.acquire()
        self.running += 1
        try:
            yield
        finally:
            self.running -= 1
            semaphore.release()
