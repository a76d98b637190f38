"""``Client`` and ``AsyncClient``: the API's operations as methods, on httpx.

Both keep one pooled httpx client (keep-alive connections, reused across
calls; close it with ``close()`` / ``aclose()`` or a ``with`` block), raise
:class:`~unsteady_frames_client.errors.ProblemError` for every error answer,
and retry a request the server refused for now (503 or 429 with
``Retry-After``) as :class:`~unsteady_frames_client.retry.RetryPolicy` says.
The request-building and answer-reading code is shared; only the sending
differs.
"""

from __future__ import annotations

import asyncio
import time as _time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import httpx

from unsteady_frames_client.bodies import (
    BodySpec,
    DataFile,
    TimeSpec,
    analysis_body,
    dumps,
    upload_parts,
)
from unsteady_frames_client.errors import ProblemError
from unsteady_frames_client.results import Analysis
from unsteady_frames_client.retry import RetryPolicy

FigureFormat = Literal["png", "svg"]
DEFAULT_TIMEOUT = 60.0
DEFAULT_LIMITS = httpx.Limits(max_connections=10, max_keepalive_connections=10)
JSON = "application/json"
CSV = "text/csv"


@dataclass(frozen=True)
class _Call:
    """One HTTP request, ready to send (and to send again)."""

    method: str
    path: str
    content: bytes | None = None
    data: dict[str, str] | None = None
    files: dict[str, tuple[str, bytes, str]] | None = None
    params: dict[str, Any] = field(default_factory=dict)
    headers: dict[str, str] = field(default_factory=dict)

    def build(self, client: httpx.Client | httpx.AsyncClient) -> httpx.Request:
        return client.build_request(
            self.method,
            self.path,
            content=self.content,
            data=self.data,
            files=self.files,
            params=self.params or None,
            headers=self.headers or None,
        )


def _json_call(path: str, document: Mapping[str, Any], accept: str | None) -> _Call:
    headers = {"content-type": JSON}
    if accept is not None:
        headers["accept"] = accept
    return _Call("POST", path, content=dumps(document), headers=headers)


def _analysis_call(
    document: dict[str, Any],
    mav_file: DataFile | None,
    mothership_file: DataFile | None,
    accept: str,
) -> _Call:
    if mav_file is None and mothership_file is None:
        return _json_call("/v1/analyses", document, accept)
    data, files = upload_parts(document, mav_file, mothership_file)
    return _Call("POST", "/v1/analyses/upload", data=data, files=files, headers={"accept": accept})


def _figure_call(
    name: str,
    document: dict[str, Any],
    mav_file: DataFile | None,
    mothership_file: DataFile | None,
    format: FigureFormat,
    width: int | None,
    height: int | None,
) -> _Call:
    params: dict[str, Any] = {"format": format}
    if width is not None:
        params["width"] = width
    if height is not None:
        params["height"] = height
    if mav_file is None and mothership_file is None:
        headers = {"content-type": JSON}
        path = f"/v1/figures/{name}"
        return _Call("POST", path, content=dumps(document), params=params, headers=headers)
    data, files = upload_parts(document, mav_file, mothership_file)
    return _Call("POST", f"/v1/figures/{name}/upload", data=data, files=files, params=params)


def _checked(response: httpx.Response) -> httpx.Response:
    if response.is_error:
        raise ProblemError.from_response(response)
    return response


def _transport_options(policy: RetryPolicy, limits: httpx.Limits | None) -> dict[str, Any]:
    return {"retries": policy.connect_retries, "limits": limits or DEFAULT_LIMITS}


def _document(
    mothership: BodySpec | None,
    mav: BodySpec | None,
    parameters: Mapping[str, float] | None,
    time: TimeSpec | None,
    include: Sequence[str] | None,
    frame: Any,
) -> dict[str, Any]:
    return analysis_body(
        mothership=mothership,
        mav=mav,
        parameters=parameters,
        time=time,
        include=include,
        frame=frame,
    )


class Client:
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

    Every method that analyses takes the request body's fields as keyword
    arguments (``mothership``, ``mav``, ``parameters``, ``time``, ``include``,
    ``frame``); a field left None is not sent, so the server's default
    applies.  A body is a JSON object or just its three expressions; ``time``
    may be the times themselves (a list or an array).
    """

    def __init__(
        self,
        base_url: str,
        timeout: float | httpx.Timeout = DEFAULT_TIMEOUT,
        *,
        retry: RetryPolicy | None = None,
        limits: httpx.Limits | None = None,
        headers: Mapping[str, str] | None = None,
        transport: httpx.BaseTransport | None = None,
    ) -> None:
        self.retry = retry or RetryPolicy()
        if transport is None:
            transport = httpx.HTTPTransport(**_transport_options(self.retry, limits))
        self._http = httpx.Client(
            base_url=base_url, timeout=timeout, headers=headers, transport=transport
        )

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the pooled connections."""
        self._http.close()

    def _send(self, call: _Call, *, retry: bool = True) -> httpx.Response:
        waited, attempt = 0.0, 0
        while True:
            response = self._http.send(call.build(self._http))
            wait = self.retry.delay(response, attempt, waited) if retry else None
            if wait is None:
                return response
            response.close()
            _time.sleep(wait)
            waited += wait
            attempt += 1

    def health(self) -> dict[str, Any]:
        """``GET /healthz``: ``{"status": "ok"}`` whenever the server runs."""
        result: dict[str, Any] = _checked(self._send(_Call("GET", "/healthz"))).json()
        return result

    def ready(self) -> bool:
        """``GET /readyz``: True once the warm-up analysis ran, False while not ready (503)."""
        response = self._send(_Call("GET", "/readyz"), retry=False)
        if response.status_code == 503:
            return False
        _checked(response)
        return True

    def wait_ready(self, timeout: float = 30.0, interval: float = 0.1) -> None:
        """Poll :meth:`ready` until True; TimeoutError after ``timeout`` seconds."""
        deadline = _time.monotonic() + timeout
        while True:
            try:
                if self.ready():
                    return
            except httpx.TransportError:
                pass
            if _time.monotonic() > deadline:
                raise TimeoutError(f"the service was not ready within {timeout} s")
            _time.sleep(interval)

    def report_example(self) -> dict[str, Any]:
        """``GET /v1/examples/report``: the report's body; ``analyze(**example)`` posts it."""
        result: dict[str, Any] = _checked(self._send(_Call("GET", "/v1/examples/report"))).json()
        return result

    def analyze(
        self,
        *,
        mothership: BodySpec,
        mav: BodySpec,
        parameters: Mapping[str, float] | None = None,
        time: TimeSpec | None = None,
        include: Sequence[str] | None = None,
        frame: Any = None,
    ) -> Analysis:
        """``POST /v1/analyses``: every series as numpy arrays (masked where null)."""
        document = _document(mothership, mav, parameters, time, include, frame)
        response = _checked(self._send(_analysis_call(document, None, None, JSON)))
        return Analysis(response.json())

    def analyze_csv(
        self,
        *,
        mothership: BodySpec,
        mav: BodySpec,
        parameters: Mapping[str, float] | None = None,
        time: TimeSpec | None = None,
        include: Sequence[str] | None = None,
        frame: Any = None,
    ) -> str:
        """``POST /v1/analyses`` answered as CSV (``Accept: text/csv``): the text."""
        document = _document(mothership, mav, parameters, time, include, frame)
        return _checked(self._send(_analysis_call(document, None, None, CSV))).text

    def analyze_upload(
        self,
        *,
        mav_file: DataFile | None = None,
        mothership_file: DataFile | None = None,
        mothership: BodySpec | None = None,
        mav: BodySpec | None = None,
        parameters: Mapping[str, float] | None = None,
        time: TimeSpec | None = None,
        include: Sequence[str] | None = None,
        frame: Any = None,
    ) -> Analysis:
        """``POST /v1/analyses/upload``: data files (paths, bytes or binary files) and the rest.

        For an uploaded body, ``mav={"fit": {...}}`` says how to fit it (left
        out: polynomial of degree ``auto``); a body not uploaded is given as
        for :meth:`analyze`.  The answer has ``fit``, the fit report.
        """
        document = _document(mothership, mav, parameters, time, include, frame)
        call = _analysis_call(document, mav_file, mothership_file, JSON)
        return Analysis(_checked(self._send(call)).json())

    def figure(
        self,
        name: str,
        *,
        mothership: BodySpec | None = None,
        mav: BodySpec | None = None,
        parameters: Mapping[str, float] | None = None,
        time: TimeSpec | None = None,
        include: Sequence[str] | None = None,
        frame: Any = None,
        mav_file: DataFile | None = None,
        mothership_file: DataFile | None = None,
        format: FigureFormat = "png",
        width: int | None = None,
        height: int | None = None,
    ) -> bytes:
        """``POST /v1/figures/{name}`` (``.../upload`` when a data file is given): the image bytes.

        ``name``: frames, kinematics, trajectory, comparison or fit; ``format``
        png or svg; ``width``/``height`` in pixels (server defaults if None).
        """
        document = _document(mothership, mav, parameters, time, include, frame)
        call = _figure_call(name, document, mav_file, mothership_file, format, width, height)
        return _checked(self._send(call)).content


class AsyncClient:
    """The :class:`Client`'s operations as coroutines, on ``httpx.AsyncClient``.

    Same parameters and methods; use ``async with AsyncClient(url) as api:``
    and ``await api.analyze(...)``.  Calls may run concurrently (they share
    the connection pool).
    """

    def __init__(
        self,
        base_url: str,
        timeout: float | httpx.Timeout = DEFAULT_TIMEOUT,
        *,
        retry: RetryPolicy | None = None,
        limits: httpx.Limits | None = None,
        headers: Mapping[str, str] | None = None,
        transport: httpx.AsyncBaseTransport | None = None,
    ) -> None:
        self.retry = retry or RetryPolicy()
        if transport is None:
            transport = httpx.AsyncHTTPTransport(**_transport_options(self.retry, limits))
        self._http = httpx.AsyncClient(
            base_url=base_url, timeout=timeout, headers=headers, transport=transport
        )

    async def __aenter__(self) -> AsyncClient:
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.aclose()

    async def aclose(self) -> None:
        """Close the pooled connections."""
        await self._http.aclose()

    async def _send(self, call: _Call, *, retry: bool = True) -> httpx.Response:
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

    async def health(self) -> dict[str, Any]:
        """``GET /healthz``."""
        result: dict[str, Any] = _checked(await self._send(_Call("GET", "/healthz"))).json()
        return result

    async def ready(self) -> bool:
        """``GET /readyz``: True when ready, False on 503."""
        response = await self._send(_Call("GET", "/readyz"), retry=False)
        if response.status_code == 503:
            return False
        _checked(response)
        return True

    async def wait_ready(self, timeout: float = 30.0, interval: float = 0.1) -> None:
        """Poll :meth:`ready` until True; TimeoutError after ``timeout`` seconds."""
        deadline = _time.monotonic() + timeout
        while True:
            try:
                if await self.ready():
                    return
            except httpx.TransportError:
                pass
            if _time.monotonic() > deadline:
                raise TimeoutError(f"the service was not ready within {timeout} s")
            await asyncio.sleep(interval)

    async def report_example(self) -> dict[str, Any]:
        """``GET /v1/examples/report``."""
        call = _Call("GET", "/v1/examples/report")
        result: dict[str, Any] = _checked(await self._send(call)).json()
        return result

    async def analyze(
        self,
        *,
        mothership: BodySpec,
        mav: BodySpec,
        parameters: Mapping[str, float] | None = None,
        time: TimeSpec | None = None,
        include: Sequence[str] | None = None,
        frame: Any = None,
    ) -> Analysis:
        """``POST /v1/analyses`` (see :meth:`Client.analyze`)."""
        document = _document(mothership, mav, parameters, time, include, frame)
        response = _checked(await self._send(_analysis_call(document, None, None, JSON)))
        return Analysis(response.json())

    async def analyze_csv(
        self,
        *,
        mothership: BodySpec,
        mav: BodySpec,
        parameters: Mapping[str, float] | None = None,
        time: TimeSpec | None = None,
        include: Sequence[str] | None = None,
        frame: Any = None,
    ) -> str:
        """``POST /v1/analyses`` as CSV (see :meth:`Client.analyze_csv`)."""
        document = _document(mothership, mav, parameters, time, include, frame)
        return _checked(await self._send(_analysis_call(document, None, None, CSV))).text

    async def analyze_upload(
        self,
        *,
        mav_file: DataFile | None = None,
        mothership_file: DataFile | None = None,
        mothership: BodySpec | None = None,
        mav: BodySpec | None = None,
        parameters: Mapping[str, float] | None = None,
        time: TimeSpec | None = None,
        include: Sequence[str] | None = None,
        frame: Any = None,
    ) -> Analysis:
        """``POST /v1/analyses/upload`` (see :meth:`Client.analyze_upload`)."""
        document = _document(mothership, mav, parameters, time, include, frame)
        call = _analysis_call(document, mav_file, mothership_file, JSON)
        return Analysis(_checked(await self._send(call)).json())

    async def figure(
        self,
        name: str,
        *,
        mothership: BodySpec | None = None,
        mav: BodySpec | None = None,
        parameters: Mapping[str, float] | None = None,
        time: TimeSpec | None = None,
        include: Sequence[str] | None = None,
        frame: Any = None,
        mav_file: DataFile | None = None,
        mothership_file: DataFile | None = None,
        format: FigureFormat = "png",
        width: int | None = None,
        height: int | None = None,
    ) -> bytes:
        """``POST /v1/figures/{name}`` (see :meth:`Client.figure`)."""
        document = _document(mothership, mav, parameters, time, include, frame)
        call = _figure_call(name, document, mav_file, mothership_file, format, width, height)
        return _checked(await self._send(call)).content
