"""When to try a request again: a 503 (or 429) with ``Retry-After``, a bounded number of times."""

from __future__ import annotations

import email.utils
import math
import time
from dataclasses import dataclass

import httpx

RETRY_STATUSES = frozenset({429, 503})


def retry_after_seconds(value: str | None, now: float | None = None) -> float | None:
    """``Retry-After`` in seconds from now: delay-seconds or an HTTP date (RFC 9110 10.2.3).

    None when absent or unreadable; never negative.
    """
    if value is None:
        return None
    text = value.strip()
    if text.isascii() and text.isdigit():
        return float(text)
    try:
        when = email.utils.parsedate_to_datetime(text)
    except (TypeError, ValueError):
        return None
    if when.tzinfo is None:
        return None
    current = time.time() if now is None else now
    return max(0.0, when.timestamp() - current)


@dataclass(frozen=True)
class RetryPolicy:
    """Retries of a request the server refused for now.

    Only an answer with status 503 or 429 *and* a ``Retry-After`` header is
    tried again (the server says it is busy, not that the request is bad),
    at most ``retries`` times.  Each wait is the larger of ``Retry-After``
    and the exponential backoff ``backoff * 2**attempt`` (attempt 0, 1, ...),
    and is skipped (the problem is raised) when it would take the total
    waiting past ``max_wait`` seconds.  Connection failures are retried by the
    transport (``connect_retries``), before any byte of the request is sent.
    """

    retries: int = 3
    backoff: float = 0.25
    max_wait: float = 30.0
    connect_retries: int = 2

    def delay(self, response: httpx.Response, attempt: int, waited: float) -> float | None:
        """Seconds to wait before attempt ``attempt + 1``, or None to give up."""
        if response.status_code not in RETRY_STATUSES or attempt >= self.retries:
            return None
        asked = retry_after_seconds(response.headers.get("retry-after"))
        if asked is None:
            return None
        wait = max(asked, self.backoff * 2.0**attempt)
        if not math.isfinite(wait) or waited + wait > self.max_wait:
            return None
        return wait
