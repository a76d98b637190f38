"""The API's operations, each defined once: the request to send and how to read the answer.

No I/O here.  :class:`~unsteady_frames_client.Client` sends an operation and
returns what it reads; :class:`~unsteady_frames_client.AsyncClient` does the
same in a coroutine.  Each builder's signature and docstring become both
clients' method.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Generic, Literal, TypeVar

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

FigureFormat = Literal["png", "svg"]
JSON = "application/json"
CSV = "text/csv"
R = TypeVar("R")


@dataclass(frozen=True)
class Call:
    """One HTTP request, ready to send (and to send again on a retry)."""

    method: str
    path: str
    content: bytes | None = None
    data: dict[str, str] | None = None
    files: dict[str, tuple[str, bytes, str]] | None = None
    params: dict[str, Any] = field(default_factory=dict)
    headers: dict[str, str] = field(default_factory=dict)

    def build(self, client: httpx.Client | httpx.AsyncClient) -> httpx.Request:
        """Build the httpx request of this call on ``client``."""
        return client.build_request(
            self.method,
            self.path,
            content=self.content,
            data=self.data,
            files=self.files,
            params=self.params or None,
            headers=self.headers or None,
        )


@dataclass(frozen=True)
class Operation(Generic[R]):
    """A call, the reading of its answer, and whether a refusal for now may be retried."""

    call: Call
    read: Callable[[httpx.Response], R]
    retry: bool = True


def checked(response: httpx.Response) -> httpx.Response:
    """Return the response, unless it is an error answer: then raise its :class:`ProblemError`."""
    if response.is_error:
        raise ProblemError.from_response(response)
    return response


def _json_object(response: httpx.Response) -> dict[str, Any]:
    document = checked(response).json()
    if not isinstance(document, dict):
        raise ProblemError(
            type="about:blank",
            status=response.status_code,
            title="Unexpected answer",
            detail="expected a JSON object",
            headers=response.headers,
        )
    return document


def _analysis(response: httpx.Response) -> Analysis:
    return Analysis(_json_object(response))


def _text(response: httpx.Response) -> str:
    return checked(response).text


def _content(response: httpx.Response) -> bytes:
    return checked(response).content


def _readiness(response: httpx.Response) -> bool:
    if response.status_code == 503:
        return False
    checked(response)
    return True


def _body_call(
    path: str,
    document: dict[str, Any],
    mav_file: DataFile | None,
    mothership_file: DataFile | None,
    params: dict[str, Any] | None = None,
    accept: str | None = None,
) -> Call:
    """JSON to ``path``, or, when a file is given, the multipart form to ``path/upload``."""
    headers = {} if accept is None else {"accept": accept}
    if mav_file is None and mothership_file is None:
        headers["content-type"] = JSON
        return Call("POST", path, content=dumps(document), params=params or {}, headers=headers)
    data, files = upload_parts(document, mav_file, mothership_file)
    return Call(
        "POST", f"{path}/upload", data=data, files=files, params=params or {}, headers=headers
    )


def health() -> Operation[dict[str, Any]]:
    """``GET /healthz``: ``{"status": "ok"}`` whenever the server runs."""
    return Operation(Call("GET", "/healthz"), _json_object)


def ready() -> Operation[bool]:
    """``GET /readyz``: True once the warm-up analysis ran, False while not ready (503)."""
    return Operation(Call("GET", "/readyz"), _readiness, retry=False)


def report_example() -> Operation[dict[str, Any]]:
    """``GET /v1/examples/report``: the report's body; ``analyze(**example)`` posts it."""
    return Operation(Call("GET", "/v1/examples/report"), _json_object)


def analyze(
    *,
    mothership: BodySpec,
    mav: BodySpec,
    parameters: Mapping[str, float] | None = None,
    time: TimeSpec | None = None,
    include: Sequence[str] | None = None,
    frame: Any = None,
) -> Operation[Analysis]:
    """``POST /v1/analyses``: every series as numpy arrays (masked where the JSON has null).

    The keyword arguments are the request body's fields; one left None is
    not sent (``frame`` included), so the server's default applies.  A body
    is its JSON object or just its three expressions; ``time`` may be the
    times themselves (a list or an array).
    """
    document = analysis_body(mothership, mav, parameters, time, include, frame)
    return Operation(_body_call("/v1/analyses", document, None, None, accept=JSON), _analysis)


def analyze_csv(
    *,
    mothership: BodySpec,
    mav: BodySpec,
    parameters: Mapping[str, float] | None = None,
    time: TimeSpec | None = None,
    include: Sequence[str] | None = None,
    frame: Any = None,
) -> Operation[str]:
    """``POST /v1/analyses`` answered as CSV (``Accept: text/csv``): the text."""
    document = analysis_body(mothership, mav, parameters, time, include, frame)
    return Operation(_body_call("/v1/analyses", document, None, None, accept=CSV), _text)


def analyze_upload(
    *,
    mav_file: DataFile | None = None,
    mothership_file: DataFile | None = None,
    mothership: BodySpec | None = None,
    mav: BodySpec | None = None,
    parameters: Mapping[str, float] | None = None,
    time: TimeSpec | None = None,
    include: Sequence[str] | None = None,
    frame: Any = None,
) -> Operation[Analysis]:
    """``POST /v1/analyses/upload``: data files (paths, bytes or binary files) and the rest.

    For an uploaded body, ``mav={"fit": {...}}`` says how to fit it (left
    out: polynomial of degree ``auto``); a body not uploaded is given as for
    ``analyze``.  The answer has ``fit``, the fit report.
    """
    if mav_file is None and mothership_file is None:
        raise ValueError("an upload needs mav_file or mothership_file")
    document = analysis_body(mothership, mav, parameters, time, include, frame)
    call = _body_call("/v1/analyses", document, mav_file, mothership_file, accept=JSON)
    return Operation(call, _analysis)


def figure(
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
) -> Operation[bytes]:
    """``POST /v1/figures/{name}`` (``.../upload`` when a data file is given): the image bytes.

    ``name``: frames, kinematics, trajectory, comparison or fit; ``format``
    png or svg; ``width`` and ``height`` in pixels (the server's defaults
    when None).
    """
    params: dict[str, Any] = {"format": format}
    if width is not None:
        params["width"] = width
    if height is not None:
        params["height"] = height
    document = analysis_body(mothership, mav, parameters, time, include, frame)
    call = _body_call(f"/v1/figures/{name}", document, mav_file, mothership_file, params)
    return Operation(call, _content)
