"""The app's exception handlers: every handled error is answered with a problem body.

Unexpected exceptions are answered (500) by the request-context middleware
(:mod:`unsteady_frames.service.api.middleware`), which also logs them.
"""

from __future__ import annotations

import http
from collections.abc import Sequence
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.responses import Response

from unsteady_frames.core.errors import UnsteadyFramesError
from unsteady_frames.service.errors.catalogue import HTTP_ERROR, MALFORMED_JSON, VALIDATION
from unsteady_frames.service.errors.problem import ApiProblem, FieldError, summarize
from unsteady_frames.service.errors.response import problem_response
from unsteady_frames.service.errors.table import core_problem
from unsteady_frames.service.execution.spooling import is_disk_full, refuse_disk_full
from unsteady_frames.service.schemas.validation import validation_errors


def _json_issue(reason: str, loc: Sequence[Any], doc: Any) -> FieldError:
    """Return the body's JSON error at character ``loc[-1]`` of ``doc``, as line and column."""
    position = loc[-1] if len(loc) > 1 and isinstance(loc[-1], int) else None
    if position is None or not isinstance(doc, str):
        return FieldError("body", reason)
    line = doc.count("\n", 0, position) + 1
    column = position - (doc.rfind("\n", 0, position) + 1) + 1
    return FieldError("body", reason, column=column, line=line)


async def _api_problem_handler(request: Request, exc: Exception) -> Response:
    """Answer an :class:`ApiProblem` raised anywhere in the service."""
    assert isinstance(exc, ApiProblem)
    return problem_response(request.scope, exc.kind, exc.detail, exc.errors, headers=exc.headers)


async def _core_error_handler(request: Request, exc: Exception) -> Response:
    """Answer a core error that reached a route without field context."""
    assert isinstance(exc, UnsteadyFramesError)
    return await _api_problem_handler(request, core_problem(exc))


async def _validation_handler(request: Request, exc: Exception) -> Response:
    """Answer a body FastAPI could not parse (400) or validate (422)."""
    assert isinstance(exc, RequestValidationError)
    raw = list(exc.errors())
    for error in raw:
        if error.get("type") == "json_invalid":
            reason = str((error.get("ctx") or {}).get("error", error.get("msg")))
            issue = _json_issue(reason, error.get("loc", ()), exc.body)
            return problem_response(request.scope, MALFORMED_JSON, summarize([issue]), [issue])
    issues = validation_errors(raw)
    return problem_response(request.scope, VALIDATION, summarize(issues), issues)


async def _http_handler(request: Request, exc: Exception) -> Response:
    """Answer a plain HTTP error (404, 405) as ``about:blank`` titled by its status."""
    assert isinstance(exc, StarletteHTTPException)
    if exc.__cause__ is not None and is_disk_full(exc.__cause__):  # an upload's parts
        return await _disk_full(request, exc.__cause__)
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


async def _disk_full(request: Request, exc: BaseException) -> Response:
    """503 ``server-busy`` with ``Retry-After`` for an upload the full disk could not hold."""
    try:
        refuse_disk_full("the uploaded files", exc)
    except ApiProblem as problem:
        return await _api_problem_handler(request, problem)


def install_problem_handlers(app: FastAPI) -> None:
    """Answer every handled error with a problem body (unexpected ones: middleware)."""
    app.add_exception_handler(ApiProblem, _api_problem_handler)
    app.add_exception_handler(UnsteadyFramesError, _core_error_handler)
    app.add_exception_handler(RequestValidationError, _validation_handler)
    app.add_exception_handler(StarletteHTTPException, _http_handler)
