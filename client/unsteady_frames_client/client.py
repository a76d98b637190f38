"""``Client`` and ``AsyncClient``: the API's operations as methods, on httpx.

Both keep one pooled httpx client (keep-alive connections, reused across
calls; close it with ``close()`` / ``aclose()`` or a ``with`` block), raise
:class:`~unsteady_frames_client.errors.ProblemError` for every error answer,
and retry a request the server refused for now (503 or 429 with
``Retry-After``) as :class:`~unsteady_frames_client.retry.RetryPolicy` says.
The operations are defined once, in :mod:`unsteady_frames_client.operations`;
only the sending differs.
"""

from __future__ import annotations

import asyncio
import functools
import time
from collections.abc import Callable, Coroutine, Mapping
from typing import Any, Concatenate, Generic, ParamSpec, TypeVar

import httpx

from unsteady_frames_client import operations
from unsteady_frames_client.operations import Call, Operation
from unsteady_frames_client.retry import RetryPolicy

DEFAULT_TIMEOUT = 60.0
DEFAULT_LIMITS = httpx.Limits(max_connections=10, max_keepalive_connections=10)
P = ParamSpec("P")
R = TypeVar("R")
TransportT = TypeVar("TransportT", httpx.BaseTransport, httpx.AsyncBaseTransport)


class _Pooled(Generic[TransportT]):
    """The constructor both clients share: a retry policy and one pooled httpx client."""

    def __init__(
        self,
        base_url: str,
        timeout: float | httpx.Timeout = DEFAULT_TIMEOUT,
        *,
        retry: RetryPolicy | None = None,
        limits: httpx.Limits | None = None,
        headers: Mapping[str, str] | None = None,
        transport: TransportT | None = None,
    ) -> None:
        self.retry = retry or RetryPolicy()
        options = {"retries": self.retry.connect_retries, "limits": limits or DEFAULT_LIMITS}
        self._open(
            {"base_url": base_url, "timeout": timeout, "headers": headers}, transport, options
        )

    def _open(
        self, client: dict[str, Any], transport: TransportT | None, pool: dict[str, Any]
    ) -> None:
        """Open the httpx client with ``client`` options, on ``transport`` or a pool."""
        raise NotImplementedError


def _sync(build: Callable[P, Operation[R]]) -> Callable[Concatenate[Client, P], R]:
    """Return the operation ``build`` as a method of :class:`Client` (same signature, docstring)."""

    @functools.wraps(build)
    def method(self: Client, /, *args: P.args, **kwargs: P.kwargs) -> R:
        return self.run(build(*args, **kwargs))

    return method


def _async(
    build: Callable[P, Operation[R]],
) -> Callable[Concatenate[AsyncClient, P], Coroutine[Any, Any, R]]:
    """Return the operation ``build`` as a coroutine method of :class:`AsyncClient`."""

    @functools.wraps(build)
    async def method(self: AsyncClient, /, *args: P.args, **kwargs: P.kwargs) -> R:
        return await self.run(build(*args, **kwargs))

    return method


class Client(_Pooled[httpx.BaseTransport]):
    """A synchronous client of the Unsteady Frames API.

    Parameters
    ----------
    base_url : str
        Where the service runs, e.g. ``"http://127.0.0.1:8000"``.
    timeout : float or httpx.Timeout
        Seconds for each of connect, read, write and pool (default 60).
    retry : RetryPolicy
        Retries of a 503/429 with ``Retry-After`` (bounded; see RetryPolicy).
    limits : httpx.Limits
        Connection pool size (default 10 connections, kept alive).
    headers : mapping
        Sent with every request (an ``Authorization`` for a gateway, say).
    transport : httpx.BaseTransport
        Instead of the default pooled HTTP transport (then ``limits`` and the
        connect retries are the transport's own business).

    Methods: :meth:`health`, :meth:`ready`, :meth:`wait_ready`,
    :meth:`report_example`, :meth:`analyze`, :meth:`analyze_csv`,
    :meth:`analyze_upload`, :meth:`figure` (see
    :mod:`unsteady_frames_client.operations` for each one's arguments).
    """

    def _open(
        self, client: dict[str, Any], transport: httpx.BaseTransport | None, pool: dict[str, Any]
    ) -> None:
        self._http = httpx.Client(**client, transport=transport or httpx.HTTPTransport(**pool))

    def __enter__(self) -> Client:
        """Return the client, for a ``with`` block."""
        return self

    def __exit__(self, *exc: object) -> None:
        """Close the client at the end of the ``with`` block."""
        self.close()

    def close(self) -> None:
        """Close the pooled connections."""
        self._http.close()

    def send(self, call: Call, *, retry: bool = True) -> httpx.Response:
        """Send ``call``, again while the retry policy allows; the last answer, read."""
        waited, attempt = 0.0, 0
        while True:
            response = self._http.send(call.build(self._http))
            wait = self.retry.delay(response, attempt, waited) if retry else None
            if wait is None:
                return response
            response.close()
            time.sleep(wait)
            waited += wait
            attempt += 1

    def run(self, operation: Operation[R]) -> R:
        """Send an operation and read its answer."""
        return operation.read(self.send(operation.call, retry=operation.retry))

    health = _sync(operations.health)
    ready = _sync(operations.ready)
    report_example = _sync(operations.report_example)
    analyze = _sync(operations.analyze)
    analyze_csv = _sync(operations.analyze_csv)
    analyze_upload = _sync(operations.analyze_upload)
    figure = _sync(operations.figure)

    def wait_ready(self, timeout: float = 30.0, interval: float = 0.1) -> None:
        """Poll :meth:`ready` until True; TimeoutError after ``timeout`` seconds."""
        deadline = time.monotonic() + timeout
        while True:
            try:
                if self.ready():
                    return
            except httpx.TransportError:
                pass
            if time.monotonic() > deadline:
                raise TimeoutError(f"the service was not ready within {timeout} s")
            time.sleep(interval)


class AsyncClient(_Pooled[httpx.AsyncBaseTransport]):
    """The :class:`Client`'s operations as coroutines, on ``httpx.AsyncClient``.

    Same parameters and methods; use ``async with AsyncClient(url) as api:``
    and ``await api.analyze(...)``.  Calls may run concurrently (they share
    the connection pool).
    """

    def _open(
        self,
        client: dict[str, Any],
        transport: httpx.AsyncBaseTransport | None,
        pool: dict[str, Any],
    ) -> None:
        self._http = httpx.AsyncClient(
            **client, transport=transport or httpx.AsyncHTTPTransport(**pool)
        )

    async def __aenter__(self) -> AsyncClient:
        """Return the client, for an ``async with`` block."""
        return self

    async def __aexit__(self, *exc: object) -> None:
        """Close the client at the end of the ``async with`` block."""
        await self.aclose()

    async def aclose(self) -> None:
        """Close the pooled connections."""
        await self._http.aclose()

    async def send(self, call: Call, *, retry: bool = True) -> httpx.Response:
        """Send ``call``, again while the retry policy allows; the last answer, read."""
        waited, attempt = 0.0, 0
        while True:
            response = await self._http.send(call.build(self._http))
            wait = self.retry.delay(response, attempt, waited) if retry else None
            if wait is None:
                return response
            await response.aclose()
            await asyncio.sleep(wait)
            waited += wait
            attempt += 1

    async def run(self, operation: Operation[R]) -> R:
        """Send an operation and read its answer."""
        return operation.read(await self.send(operation.call, retry=operation.retry))

    health = _async(operations.health)
    ready = _async(operations.ready)
    report_example = _async(operations.report_example)
    analyze = _async(operations.analyze)
    analyze_csv = _async(operations.analyze_csv)
    analyze_upload = _async(operations.analyze_upload)
    figure = _async(operations.figure)

    async def wait_ready(self, timeout: float = 30.0, interval: float = 0.1) -> None:
        """Poll :meth:`ready` until True; TimeoutError after ``timeout`` seconds."""
        deadline = time.monotonic() + timeout
        while True:
            try:
                if await self.ready():
                    return
            except httpx.TransportError:
                pass
            if time.monotonic() > deadline:
                raise TimeoutError(f"the service was not ready within {timeout} s")
            await asyncio.sleep(interval)
