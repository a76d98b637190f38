"""Strict JSON for every body the service parses: one parser, one problem type.

Every parse failure is a 400 ``malformed-json`` problem naming the field
(``body``, or ``request`` for the upload form) with the 1-based line and
column: syntax errors, invalid UTF-8, nesting deeper than 1024 levels
(``[`` x 100 000 is refused at the 1025th, with no recursion), and numbers
outside the range of a double (a 5 000-digit integer, ``1e400``).  orjson
does the parsing: it never recurses in Python and stops at the first error.

Routes with a JSON body use :class:`StrictJsonRoute` (``APIRouter(route_class=...)``),
whose requests parse with :func:`loads_strict`; the upload form's
``request`` field calls :func:`parse_json_field`.  Before parsing, the route
refuses an empty body (400 ``empty-body``) and JSON declared in a charset
other than UTF-8 (415 ``unsupported-media-type``): JSON is UTF-8 (RFC 8259).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Coroutine
from typing import Any

import orjson
from fastapi import Request, Response
from fastapi.routing import APIRoute

from unsteady_frames.service.errors.catalogue import (
    EMPTY_BODY,
    MALFORMED_JSON,
    UNSUPPORTED_MEDIA_TYPE,
)
from unsteady_frames.service.errors.problem import ApiProblem, FieldError, summarize


def loads_strict(raw: bytes | str) -> Any:
    """Parse the JSON value of ``raw``.

    Raises
    ------
    json.JSONDecodeError
        For any failure, with a message for a person and the position
        (``pos`` a character index into ``doc``, the text as far as it could
        be decoded); invalid UTF-8 names its byte offset.
    """
    try:
        return orjson.loads(raw)
    except orjson.JSONDecodeError as exc:
        error = exc
    if isinstance(raw, bytes):
        try:
            raw.decode("utf-8")
        except UnicodeDecodeError as bad:
            doc = raw[: bad.start].decode("utf-8")
            message = f"invalid UTF-8: byte 0x{raw[bad.start]:02x} at byte offset {bad.start}"
            raise json.JSONDecodeError(message, doc, len(doc)) from None
    raise json.JSONDecodeError(_explain(error.msg), error.doc, error.pos) from None


def _explain(message: str) -> str:
    if message == "depth limit exceeded":
        return "nested deeper than 1024 arrays or objects"
    if message.startswith("number is infinity"):
        return "a number out of the range of a double (at most about 1.8e308)"
    return message


def parse_json_field(raw: bytes | str, field: str) -> Any:
    """``raw`` parsed; 400 ``malformed-json`` naming ``field``, its line and column."""
    try:
        return loads_strict(raw)
    except json.JSONDecodeError as exc:
        issue = FieldError(field, exc.msg, column=exc.colno, line=exc.lineno)
        raise ApiProblem(MALFORMED_JSON, summarize([issue]), [issue]) from None


def json_charset(content_type: str) -> str | None:
    """Return the charset a JSON ``Content-Type`` declares (lower case), else None."""
    media, *parameters = content_type.split(";")
    kind, _, subtype = media.strip().lower().partition("/")
    if kind != "application" or not (subtype == "json" or subtype.endswith("+json")):
        return None
    for parameter in parameters:
        name, _, value = parameter.partition("=")
        if name.strip().lower() == "charset":
            return value.strip().strip('"').lower()
    return None


async def require_body(request: Request) -> None:
    """Refuse an empty body (400) and JSON declared in a charset other than UTF-8 (415)."""
    declared = request.headers.get("content-type", "")
    if json_charset(declared) not in (None, "utf-8", "utf8"):
        message = f"JSON is read as UTF-8 only; got Content-Type '{declared}'."
        issue = FieldError("header.content-type", message)
        raise ApiProblem(UNSUPPORTED_MEDIA_TYPE, message, [issue])
    if not await request.body():
        message = "The request has no body; this operation needs one."
        raise ApiProblem(EMPTY_BODY, message, [FieldError("body", message)])


class StrictJsonRequest(Request):
    """A request whose :meth:`json` is :func:`loads_strict` (FastAPI reads bodies with it)."""

    async def json(self) -> Any:
        """Return the body parsed by :func:`loads_strict` (cached)."""
        if not hasattr(self, "_json"):
            self._json = loads_strict(await self.body())
        return self._json


class StrictJsonRoute(APIRoute):
    """Route class of every router with a JSON body: parse failures are ``malformed-json``.

    FastAPI turns the :class:`json.JSONDecodeError` of :func:`loads_strict` into a
    ``json_invalid`` validation error, which the problem handler answers as
    400 ``malformed-json`` with the line and column.  A route with a body
    first passes :func:`require_body`.
    """

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        """Return the route's handler, reading bodies through :class:`StrictJsonRequest`."""
        handler = super().get_route_handler()
        has_body = self.body_field is not None

        async def strict_handler(request: Request) -> Response:
            strict = StrictJsonRequest(request.scope, request.receive)
            if has_body:
                await require_body(strict)
            return await handler(strict)

        return strict_handler
