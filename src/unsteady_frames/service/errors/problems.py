"""The problem vocabulary most of the service imports, gathered from :mod:`service.errors`.

Raise :class:`ApiProblem` with a kind of the catalogue and the field errors;
the handlers answer it as ``application/problem+json``.  Where each name is
defined: the catalogue of kinds in :mod:`unsteady_frames.service.errors.catalogue`, the core
error table in :mod:`unsteady_frames.service.errors.table`, the pydantic translation in
:mod:`unsteady_frames.service.errors.validation`, the response in
:mod:`unsteady_frames.service.errors.response`.
"""

from unsteady_frames.service.errors.catalogue import (
    BODY_TOO_LARGE,
    COMPUTATION_TIMEOUT,
    COMPUTATION_TOO_LARGE,
    EMPTY_BODY,
    FIGURE_NEEDS_DATA,
    FILE_TOO_LARGE,
    HTTP_ERROR,
    INTERNAL,
    INVALID_DATA,
    INVALID_EXPRESSION,
    INVALID_TIME_GRID,
    MALFORMED_JSON,
    NO_USABLE_SAMPLE,
    NON_FINITE_RESULT,
    NOT_ACCEPTABLE,
    NOT_READY,
    PROBLEM_KINDS,
    PROBLEM_TYPE_BASE,
    SERVER_BUSY,
    UNDECODABLE_BODY,
    UNPROCESSABLE,
    UNSUPPORTED_MEDIA_TYPE,
    VALIDATION,
    ProblemKind,
)
from unsteady_frames.service.errors.handlers import install_problem_handlers
from unsteady_frames.service.errors.problem import ApiProblem, FieldError, field_problem, summarize
from unsteady_frames.service.errors.response import (
    PROBLEM_MEDIA_TYPE,
    PROBLEM_TYPE_KEY,
    REQUEST_ID_KEY,
    problem_response,
    request_id_of,
)
from unsteady_frames.service.errors.table import core_problem, expression_issue, problem_kind
from unsteady_frames.service.errors.validation import field_path, validation_errors

__all__ = [
    "BODY_TOO_LARGE",
    "COMPUTATION_TIMEOUT",
    "COMPUTATION_TOO_LARGE",
    "EMPTY_BODY",
    "FIGURE_NEEDS_DATA",
    "FILE_TOO_LARGE",
    "HTTP_ERROR",
    "INTERNAL",
    "INVALID_DATA",
    "INVALID_EXPRESSION",
    "INVALID_TIME_GRID",
    "MALFORMED_JSON",
    "NON_FINITE_RESULT",
    "NOT_ACCEPTABLE",
    "NOT_READY",
    "NO_USABLE_SAMPLE",
    "PROBLEM_KINDS",
    "PROBLEM_MEDIA_TYPE",
    "PROBLEM_TYPE_BASE",
    "PROBLEM_TYPE_KEY",
    "REQUEST_ID_KEY",
    "SERVER_BUSY",
    "UNDECODABLE_BODY",
    "UNPROCESSABLE",
    "UNSUPPORTED_MEDIA_TYPE",
    "VALIDATION",
    "ApiProblem",
    "FieldError",
    "ProblemKind",
    "core_problem",
    "expression_issue",
    "field_path",
    "field_problem",
    "install_problem_handlers",
    "problem_kind",
    "problem_response",
    "request_id_of",
    "summarize",
    "validation_errors",
]
