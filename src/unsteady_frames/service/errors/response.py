"""The ``application/problem+json`` response (RFC 9457) of one problem.

One shape everywhere::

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
     "message": "expected a number, got 'abc'"}

``type`` is ``about:blank`` for plain HTTP errors (404, 405, 500) and one of
:data:`~unsteady_frames.service.errors.catalogue.PROBLEM_KINDS` otherwise.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import orjson
from starlette.responses import Response
from starlette.types import Scope

from unsteady_frames.service.errors.catalogue import ProblemKind
from unsteady_frames.service.errors.problem import FieldError

PROBLEM_MEDIA_TYPE = "application/problem+json"
"""The media type of every problem body."""
REQUEST_ID_KEY = "unsteady_frames.request_id"
"""Key of the request id in the ASGI scope (set by the request-context middleware)."""
PROBLEM_TYPE_KEY = "unsteady_frames.problem_type"
"""Key of the answered problem's ``type`` in the ASGI scope (read by the metrics)."""


def request_id_of(scope: Scope) -> str | None:
    """Return the id the request-context middleware gave this request."""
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
    """Return the ``application/problem+json`` response for one problem.

    ``status`` and ``title`` override the kind's (a plain HTTP error's own);
    the kind's ``type`` is noted in ``scope`` for the metrics.
    """
    scope[PROBLEM_TYPE_KEY] = kind.type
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
