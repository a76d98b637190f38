"""Examples of every problem response, for the OpenAPI document.

:func:`problem_responses` is what a route passes in ``responses=`` for one
status: the :class:`~unsteady_frames.service.schemas.responses.Problem` model, a description and one
named example per problem type it can answer (``invalid-expression``,
``validation-error``, ...).  The bodies are real answers' shape (the tests
validate each against the model and its status); only the request id is
made up.
"""

from __future__ import annotations

from typing import Any

from unsteady_frames.service.errors import catalogue
from unsteady_frames.service.errors.catalogue import ProblemKind
from unsteady_frames.service.errors.problem import FieldError, summarize
from unsteady_frames.service.errors.response import PROBLEM_MEDIA_TYPE
from unsteady_frames.service.schemas.responses import Problem

EXAMPLE_REQUEST_ID = "3f0c5a1e9b2d4c7a8e6f1b0d2c4a6e8f"

_TOO_LARGE = "The body is 2500000 bytes; the limit is 2000000 (UNSTEADY_FRAMES_MAX_BODY_BYTES)."

_ERRORS: dict[str, list[FieldError]] = {
    "malformed-json": [FieldError("body", "trailing comma is not allowed", column=44, line=2)],
    "empty-body": [FieldError("body", "The request has no body; this operation needs one.")],
    "undecodable-body": [FieldError("body", "The body is not valid gzip: the stream ends early.")],
    "validation-error": [FieldError("time.samples", "Input should be a valid integer")],
    "invalid-expression": [
        FieldError("mav.position[1]", "unknown function 'sinn'; did you mean 'sin'?", column=1)
    ],
    "invalid-time-grid": [
        FieldError("time", "times must be strictly increasing; sample 2 (1.0) is not after 1.0")
    ],
    "no-usable-sample": [FieldError("mothership.position", "undefined: zero_curvature")],
    "non-finite-result": [
        FieldError(
            "mothership.position",
            "not finite at any sample (overflow, division by zero or outside a domain)",
        )
    ],
    "invalid-data": [FieldError("mav_file", "expected a number, got 'abc'", column=3, line=7)],
    "invalid-frame": [FieldError("frame.up", "Expected a nonzero `up` vector; got [0, 0, 0].")],
    "analysis-failed": [],
    "body-too-large": [
        FieldError(
            "body",
            "The body is 2500000 bytes; the limit is 2000000 (UNSTEADY_FRAMES_MAX_BODY_BYTES).",
        )
    ],
    "file-too-large": [
        FieldError(
            "mav_file",
            "The file is over 2000000 bytes (the limit UNSTEADY_FRAMES_MAX_UPLOAD_BYTES)",
        )
    ],
    "unsupported-media-type": [
        FieldError(
            "header.content-type", "Expected Content-Type application/json; got 'text/plain'."
        )
    ],
    "not-acceptable": [
        FieldError("header.accept", "Accept 'image/png' allows none of application/json, text/csv.")
    ],
    "figure-needs-data": [
        FieldError(
            "path.name",
            "The 'fit' figure needs data input; this request gives expressions only.",
        )
    ],
    "not-ready": [],
    "computation-too-large": [
        FieldError(
            "time.samples",
            "The request needs about 700 MB (500000 samples, 0 data rows); the limit is "
            "512 MB (UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB)",
        )
    ],
    "computation-timeout": [],
    "server-busy": [],
}
"""Field errors of each example, by problem slug (empty: the problem names no field)."""

_DETAILS: dict[str, str] = {
    "analysis-failed": "The core rejected the input.",
    "body-too-large": _TOO_LARGE,
    "not-ready": "The warm-up analysis is still running.",
    "computation-timeout": (
        "The request ran past its budget of 10 s while computing "
        "(UNSTEADY_FRAMES_REQUEST_TIMEOUT_S); the work was stopped. Ask for less "
        "(fewer samples, simpler expressions, fewer data rows) or retry later."
    ),
    "server-busy": "The server is busy (2 heavy requests computing, 16 queued); retry in 5 s.",
    "internal": (
        f"An unexpected error occurred. Quote request id {EXAMPLE_REQUEST_ID} to report it."
    ),
}


def problem_example(kind: ProblemKind, instance: str) -> dict[str, Any]:
    """Return an example body of ``kind`` answered at the path ``instance``."""
    slug = kind.slug or "internal"
    errors = _ERRORS.get(slug, [])
    return {
        "type": kind.type,
        "title": kind.title,
        "status": kind.status,
        "detail": _DETAILS.get(slug) or summarize(errors),
        "instance": instance,
        "request_id": EXAMPLE_REQUEST_ID,
        "errors": [error.as_json() for error in errors],
    }


def problem_responses(
    description: str, kinds: tuple[ProblemKind, ...], instance: str
) -> dict[str, Any]:
    """Return one entry of a route's ``responses``: the Problem model, an example per kind."""
    examples = {
        kind.slug or "internal": {"summary": kind.title, "value": problem_example(kind, instance)}
        for kind in kinds
    }
    return {
        "model": Problem,
        "description": description,
        "content": {PROBLEM_MEDIA_TYPE: {"examples": examples}},
    }


BODY_400 = (catalogue.MALFORMED_JSON, catalogue.EMPTY_BODY, catalogue.UNDECODABLE_BODY)
"""What any route with a body can answer with 400: it is empty, undecodable or not JSON."""

ANALYSIS_422 = (
    catalogue.VALIDATION,
    catalogue.INVALID_EXPRESSION,
    catalogue.INVALID_TIME_GRID,
    catalogue.INVALID_DATA,
    catalogue.INVALID_FRAME,
    catalogue.NO_USABLE_SAMPLE,
    catalogue.NON_FINITE_RESULT,
    catalogue.UNPROCESSABLE,
    catalogue.COMPUTATION_TOO_LARGE,
)
"""What an analysis can answer with 422, in the order of the checks."""

OVERLOAD_503 = (catalogue.COMPUTATION_TIMEOUT, catalogue.SERVER_BUSY)
"""What any computing route can answer with 503 (resource governance)."""

OVERLOAD_DESCRIPTION = (
    "The request ran past UNSTEADY_FRAMES_REQUEST_TIMEOUT_S and was stopped "
    "(`computation-timeout`), or every computation slot and queue place is taken "
    "(`server-busy`); `Retry-After` says when to retry."
)


INTERNAL_DESCRIPTION = "A bug: the body hides it; the log has the request id."
"""The documented 500 of every route."""


def route_problems(
    path: str, problems: dict[int, tuple[str, tuple[ProblemKind, ...]]]
) -> dict[int | str, dict[str, Any]]:
    """Return a route's documented problem responses: those given, then its 500 and 503.

    Parameters
    ----------
    path : str
        The route's path, the ``instance`` of the examples.
    problems : dict of int to (str, tuple of ProblemKind)
        By status, the description and the kinds the route answers with.

    Returns
    -------
    dict
        For ``responses=``: each status's :func:`problem_responses`, then 500
        (a bug) and 503 (:data:`OVERLOAD_503`).
    """
    documented: dict[int | str, dict[str, Any]] = {
        status: problem_responses(description, kinds, path)
        for status, (description, kinds) in problems.items()
    }
    documented[500] = problem_responses(INTERNAL_DESCRIPTION, (catalogue.INTERNAL,), path)
    documented[503] = problem_responses(OVERLOAD_DESCRIPTION, OVERLOAD_503, path)
    return documented
