"""Problem details (RFC 9457) for every error the service answers.

One shape everywhere, ``Content-Type: application/problem+json``::

    {
      "type": "https://unsteady-frames.dev/problems/invalid-expression",
      "title": "Invalid trajectory expression",
      "status": 422,
      "detail": "mav.position[1]: unknown function 'sinn' (column 1)",
      "instance": "/v1/analyses",
      "request_id": "3f0c...",
      "errors": [{"field": "mav.position[1]", "message": "unknown function 'sinn'",
                  "column": 1}]
    }

``errors`` is always present (empty when the problem concerns no field);
``column`` appears in an item only when the problem has a position inside the
field's text (1-based: the character of an expression, the cell of a data
file's row), and ``line`` (1-based) only for text with lines (an uploaded
file, the ``request`` form field)::

    {"field": "mav_file", "line": 7, "column": 3,
     "message": "expected a number, got 'abc'"}  ``type`` is ``about:blank`` for plain
HTTP errors (404, 405, 500) and one of :data:`PROBLEM_KINDS` otherwise.
"""

from __future__ import annotations

import http
import logging
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import orjson
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.responses import Response
from starlette.types import Scope

from core.errors import (
    DataError,
    ExpressionError,
    GridError,
    NoUsableSampleError,
    UnsteadyFramesError,
)
from service.schemas import LIMIT_SETTINGS, UNION_TAGS

PROBLEM_MEDIA_TYPE = "application/problem+json"
PROBLEM_TYPE_BASE = "https://unsteady-frames.dev/problems/"
REQUEST_ID_KEY = "unsteady_frames.request_id"
"""Key of the request id in the ASGI scope (set by the request-context middleware)."""

logger = logging.getLogger("unsteady_frames")


@dataclass(frozen=True)
class ProblemKind:
    """One documented problem type: its URI slug, HTTP status and title."""

    slug: str | None
    status: int
    title: str
    meaning: str

    @property
    def type(self) -> str:
        return "about:blank" if self.slug is None else PROBLEM_TYPE_BASE + self.slug


MALFORMED_JSON = ProblemKind(
    "malformed-json",
    400,
    "Malformed JSON body",
    "JSON that does not parse (the body, or an upload's `request` field): a syntax error, "
    "invalid UTF-8, nesting deeper than 1024, a number beyond a double; `line` and `column`.",
)
VALIDATION = ProblemKind(
    "validation-error",
    422,
    "Request validation failed",
    "The body does not match the schema or exceeds a limit (samples, expression length).",
)
INVALID_EXPRESSION = ProblemKind(
    "invalid-expression",
    422,
    "Invalid trajectory expression",
    "An expression could not be parsed or uses something not allowed; `column` points at it.",
)
INVALID_TIME_GRID = ProblemKind(
    "invalid-time-grid",
    422,
    "Invalid time grid",
    "The times are not finite or not strictly increasing.",
)
NO_USABLE_SAMPLE = ProblemKind(
    "no-usable-sample",
    422,
    "No usable sample",
    "The mothership's frame is undefined at every sample (it stops or moves straight).",
)
INVALID_DATA = ProblemKind(
    "invalid-data",
    422,
    "Invalid trajectory data",
    "Sampled trajectory data could not be read or fitted; `line` and `column` point at it.",
)
NON_FINITE_RESULT = ProblemKind(
    "non-finite-result",
    422,
    "Non-finite result",
    "The trajectories are not finite at any sample of the grid (they overflow, e.g. "
    "exp(1000), divide by zero or leave a function's domain), or a result overflows.",
)
UNPROCESSABLE = ProblemKind(
    "analysis-failed", 422, "Analysis failed", "The core rejected the input for another reason."
)
BODY_TOO_LARGE = ProblemKind(
    "body-too-large",
    413,
    "Request body too large",
    "The body exceeds UNSTEADY_FRAMES_MAX_BODY_BYTES (a multipart upload: twice "
    "UNSTEADY_FRAMES_MAX_UPLOAD_BYTES plus UNSTEADY_FRAMES_MAX_BODY_BYTES); nothing was parsed.",
)
FILE_TOO_LARGE = ProblemKind(
    "file-too-large",
    413,
    "Uploaded file too large",
    "An uploaded file exceeds UNSTEADY_FRAMES_MAX_UPLOAD_BYTES; `field` names it.",
)
UNSUPPORTED_MEDIA_TYPE = ProblemKind(
    "unsupported-media-type",
    415,
    "Unsupported media type",
    "The body is not sent as application/json (uploads: multipart/form-data).",
)
NOT_ACCEPTABLE = ProblemKind(
    "not-acceptable",
    406,
    "Not acceptable",
    "The Accept header allows neither application/json nor text/csv.",
)
FIGURE_NEEDS_DATA = ProblemKind(
    "figure-needs-data",
    422,
    "Figure needs data input",
    "The `fit` figure draws data and its fit; an analysis of expressions has neither.",
)
COMPUTATION_TOO_LARGE = ProblemKind(
    "computation-too-large",
    422,
    "Computation too large",
    "The request's cost, known before the work, is over a limit (estimated memory "
    "against UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB, the size of an expression's "
    "derivatives, the work of a fit); `field` names what to reduce.",
)
COMPUTATION_TIMEOUT = ProblemKind(
    "computation-timeout",
    503,
    "Computation timed out",
    "The request's work ran past UNSTEADY_FRAMES_REQUEST_TIMEOUT_S and was stopped; "
    "`Retry-After` says when to try again (or ask for less).",
)
SERVER_BUSY = ProblemKind(
    "server-busy",
    503,
    "Server busy",
    "Every computation slot and queue place is taken (UNSTEADY_FRAMES_MAX_CONCURRENT, "
    "UNSTEADY_FRAMES_QUEUE_SIZE), or the server is shutting down; retry after `Retry-After`.",
)
NOT_READY = ProblemKind(
    "not-ready", 503, "Service not ready", "The warm-up analysis has not finished (or failed)."
)
INTERNAL = ProblemKind(
    None, 500, "Internal Server Error", "A bug; the body hides it, the log has the request id."
)
HTTP_ERROR = ProblemKind(
    None, 400, "HTTP error", "Plain HTTP errors (404, 405); the title is the status phrase."
)

PROBLEM_KINDS: tuple[ProblemKind, ...] = (
    MALFORMED_JSON,
    VALIDATION,
    INVALID_EXPRESSION,
    INVALID_TIME_GRID,
    NO_USABLE_SAMPLE,
    INVALID_DATA,
    NON_FINITE_RESULT,
    UNPROCESSABLE,
    BODY_TOO_LARGE,
    FILE_TOO_LARGE,
    UNSUPPORTED_MEDIA_TYPE,
    NOT_ACCEPTABLE,
    FIGURE_NEEDS_DATA,
    COMPUTATION_TOO_LARGE,
    COMPUTATION_TIMEOUT,
    SERVER_BUSY,
    NOT_READY,
)
"""Every problem type with its own URI (``about:blank`` ones are plain HTTP)."""


@dataclass(frozen=True)
class FieldError:
    """One problem with one field of the request.

    ``field`` is a path into the body (``mav.position[1]``, ``time.samples``)
    or a form field (``mav_file``, ``request.mav.fit``); ``line`` and
    ``column`` the 1-based position inside the field's text, when known.
    """

    field: str
    message: str
    column: int | None = None
    line: int | None = None

    def as_json(self) -> dict[str, Any]:
        item: dict[str, Any] = {"field": self.field}
        if self.line is not None:
            item["line"] = self.line
        if self.column is not None:
            item["column"] = self.column
        item["message"] = self.message
        return item

    def where(self) -> str:
        """``" (line 7, column 3)"``, or the part of it that is known, or ``""``."""
        parts = [
            f"{name} {value}"
            for name, value in (("line", self.line), ("column", self.column))
            if value is not None
        ]
        return f" ({', '.join(parts)})" if parts else ""


class ApiProblem(Exception):
    """Raise anywhere in ``service/`` to answer with a problem body."""

    def __init__(
        self,
        kind: ProblemKind,
        detail: str,
        errors: Sequence[FieldError] = (),
        headers: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(detail)
        self.kind = kind
        self.detail = detail
        self.errors = tuple(errors)
        self.headers = dict(headers or {})

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickled across the worker-process boundary (service.workers).
        return (ApiProblem, (self.kind, self.detail, self.errors, self.headers))


def request_id_of(scope: Scope) -> str | None:
    """The id the request-context middleware gave this request."""
    value = scope.get(REQUEST_ID_KEY)
    return value if isinstance(value, str) else None


def problem_response(
    scope: Scope,
    kind: ProblemKind,
    detail: str,
    errors: Iterable[FieldError] = (),
    *,
    status: int | None = None,
    title: str | None = None,
    headers: Mapping[str, str] | None = None,
) -> Response:
    """The ``application/problem+json`` response for one problem."""
    body = {
        "type": kind.type,
        "title": title or kind.title,
        "status": status or kind.status,
        "detail": detail,
        "instance": scope.get("path"),
        "request_id": request_id_of(scope),
        "errors": [error.as_json() for error in errors],
    }
    return Response(
        orjson.dumps(body),
        status_code=status or kind.status,
        media_type=PROBLEM_MEDIA_TYPE,
        headers=dict(headers or {}),
    )


def summarize(errors: Sequence[FieldError]) -> str:
    """A one-line ``detail`` naming the first of the field errors."""
    if not errors:
        return "The request is invalid."
    first = errors[0]
    text = f"{first.field}: {first.message}{first.where()}"
    return text if len(errors) == 1 else f"{len(errors)} problems; the first: {text}"


def field_path(loc: Sequence[int | str], skip: frozenset[str] = frozenset()) -> str:
    """``("body", "mav", "position", 1)`` -> ``"mav.position[1]"``.

    Leading ``"body"`` is dropped; parts in ``skip`` (union tags) are left out.
    """
    parts = list(loc[1:]) if loc and loc[0] == "body" else list(loc)
    text = ""
    for part in parts:
        if isinstance(part, int):
            text += f"[{part}]"
        elif part in skip:
            continue
        elif part == "[key]":
            text += " (key)"
        else:
            text += f".{part}" if text else str(part)
    return text or "body"


def validation_errors(
    errors: Iterable[Mapping[str, Any]], prefix: tuple[str, ...] = ()
) -> list[FieldError]:
    """Pydantic / FastAPI error dicts as :class:`FieldError` items.

    ``prefix`` goes before each location: ``("request",)`` for a body that
    came in the ``request`` form field of an upload.
    """
    issues = []
    for error in errors:
        loc = prefix + tuple(error.get("loc", ()))
        message = str(error.get("msg"))
        setting = _limit_setting(loc, str(error.get("type")))
        if setting is not None:
            message += f" (the limit {setting})"
        issues.append(FieldError(field_path(loc, UNION_TAGS), message))
    return issues


def _limit_setting(loc: Sequence[int | str], kind: str) -> str | None:
    """The variable of a configurable limit the error is about (see LIMIT_SETTINGS)."""
    names = [part for part in loc if isinstance(part, str) and part not in UNION_TAGS]
    if not names:
        return None
    if len(names) >= 2 and isinstance(loc[-1], str):  # the field itself, not one of its items
        setting = LIMIT_SETTINGS.get((".".join(names[-2:]), kind))
        if setting is not None:
            return setting
    return LIMIT_SETTINGS.get((names[-1], kind))


def expression_problem(error: ExpressionError, position_field: str) -> ApiProblem:
    """422 for an expression of ``<position_field>[component]``."""
    field = position_field if error.component is None else f"{position_field}[{error.component}]"
    issue = FieldError(field, error.message, error.column)
    return ApiProblem(INVALID_EXPRESSION, summarize([issue]), [issue])


def core_problem(error: UnsteadyFramesError) -> ApiProblem:
    """Fallback mapping of a core error that reached a route without field context."""
    if isinstance(error, ExpressionError):
        return expression_problem(error, "position")
    if isinstance(error, GridError):
        issue = FieldError("time", str(error))
        return ApiProblem(INVALID_TIME_GRID, summarize([issue]), [issue])
    if isinstance(error, NoUsableSampleError):
        issue = FieldError("mothership.position", str(error))
        return ApiProblem(NO_USABLE_SAMPLE, str(error), [issue])
    if isinstance(error, DataError):
        issue = FieldError("data", error.message, error.column, error.line)
        return ApiProblem(INVALID_DATA, summarize([issue]), [issue])
    return ApiProblem(UNPROCESSABLE, str(error))


async def _api_problem_handler(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, ApiProblem)
    return problem_response(request.scope, exc.kind, exc.detail, exc.errors, headers=exc.headers)


async def _core_error_handler(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, UnsteadyFramesError)
    return await _api_problem_handler(request, core_problem(exc))


async def _validation_handler(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, RequestValidationError)
    raw = list(exc.errors())
    for error in raw:
        if error.get("type") == "json_invalid":
            reason = str((error.get("ctx") or {}).get("error", error.get("msg")))
            issue = _json_issue(reason, error.get("loc", ()), exc.body)
            return problem_response(request.scope, MALFORMED_JSON, summarize([issue]), [issue])
    issues = validation_errors(raw)
    return problem_response(request.scope, VALIDATION, summarize(issues), issues)


def _json_issue(reason: str, loc: Sequence[Any], doc: Any) -> FieldError:
    """The body's JSON error at character ``loc[-1]`` of ``doc``, as line and column."""
    position = loc[-1] if len(loc) > 1 and isinstance(loc[-1], int) else None
    if position is None or not isinstance(doc, str):
        return FieldError("body", reason)
    line = doc.count("\n", 0, position) + 1
    column = position - (doc.rfind("\n", 0, position) + 1) + 1
    return FieldError("body", reason, column=column, line=line)


async def _http_handler(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, StarletteHTTPException)
    try:
        phrase = http.HTTPStatus(exc.status_code).phrase
    except ValueError:
        phrase = "Error"
    return problem_response(
        request.scope,
        HTTP_ERROR,
        str(exc.detail),
        status=exc.status_code,
        title=phrase,
        headers=exc.headers,
    )


def install_problem_handlers(app: FastAPI) -> None:
    """Answer every handled error with a problem body (unexpected ones: middleware)."""
    app.add_exception_handler(ApiProblem, _api_problem_handler)
    app.add_exception_handler(UnsteadyFramesError, _core_error_handler)
    app.add_exception_handler(RequestValidationError, _validation_handler)
    app.add_exception_handler(StarletteHTTPException, _http_handler)
