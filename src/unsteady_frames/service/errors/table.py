"""The one table from core errors to problem types, and the problems built from it.

Every error the core raises on purpose (:mod:`unsteady_frames.core.errors`: expressions,
columnar data and fits, the time grid, a grid without a usable sample) is
answered with the problem kind :data:`CORE_ERROR_KINDS` gives its class, the
first row it is an instance of.  The caller that knows which request field
the error concerns passes the field errors (``mav.position[1]``,
``mav_file``); without them :func:`core_problem` names the field it can tell
from the error alone (``position``, ``time``, ``data``).
"""

from __future__ import annotations

from collections.abc import Sequence

from unsteady_frames.core.errors import (
    DataError,
    ExpressionError,
    ExpressionTooComplexError,
    FrameError,
    GridError,
    NoUsableSampleError,
    UnsteadyFramesError,
)
from unsteady_frames.core.names import NOT_FINITE
from unsteady_frames.service.errors.catalogue import (
    COMPUTATION_TOO_LARGE,
    INVALID_DATA,
    INVALID_EXPRESSION,
    INVALID_FRAME,
    INVALID_TIME_GRID,
    NO_USABLE_SAMPLE,
    NON_FINITE_RESULT,
    UNPROCESSABLE,
    ProblemKind,
)
from unsteady_frames.service.errors.problem import ApiProblem, FieldError, summarize

CORE_ERROR_KINDS: tuple[tuple[type[UnsteadyFramesError], ProblemKind], ...] = (
    (ExpressionTooComplexError, COMPUTATION_TOO_LARGE),
    (ExpressionError, INVALID_EXPRESSION),
    (GridError, INVALID_TIME_GRID),
    (DataError, INVALID_DATA),
    (FrameError, INVALID_FRAME),
    (NoUsableSampleError, NO_USABLE_SAMPLE),
    (UnsteadyFramesError, UNPROCESSABLE),
)
"""Core error class -> problem kind, most specific first (the first match wins).

A :class:`~unsteady_frames.core.errors.NoUsableSampleError` whose every reason is
``not_finite`` (the trajectories overflow on the whole grid) is
``non-finite-result``: :func:`problem_kind` says so."""

NOT_FINITE_MESSAGE = "not finite at any sample (overflow, division by zero or outside a domain)"
"""The field error of a grid on which the trajectories are never finite."""


def problem_kind(error: UnsteadyFramesError) -> ProblemKind:
    """Return the problem kind that answers ``error`` (see :data:`CORE_ERROR_KINDS`)."""
    if isinstance(error, NoUsableSampleError) and _never_finite(error):
        return NON_FINITE_RESULT
    return next(kind for cls, kind in CORE_ERROR_KINDS if isinstance(error, cls))


def expression_issue(error: ExpressionError, position_field: str) -> FieldError:
    """Return the field error of an expression of ``<position_field>[component]``."""
    field = position_field if error.component is None else f"{position_field}[{error.component}]"
    return FieldError(field, error.message, error.column)


def core_problem(
    error: UnsteadyFramesError, issues: Sequence[FieldError] | None = None
) -> ApiProblem:
    """Return the problem answering a core error.

    Parameters
    ----------
    error : UnsteadyFramesError
        What the core raised.
    issues : sequence of FieldError, optional
        The request fields it concerns, from a caller that knows them; left
        out, the field the error alone tells (``position``, ``time``,
        ``mothership.position``, ``data``).

    Returns
    -------
    ApiProblem
        Of the kind :func:`problem_kind` gives, its detail naming the first
        field (a grid without a usable sample: the core's message).
    """
    kind = problem_kind(error)
    found = list(_default_issues(error) if issues is None else issues)
    if kind is NON_FINITE_RESULT:
        fields = ", ".join(dict.fromkeys(issue.field for issue in found))
        detail = (
            f"{fields}: not finite at any sample of the grid (the expressions overflow a "
            "double, about 1.8e308, divide by zero or leave a function's domain, like log of "
            "a negative number); rescale them or choose another grid."
        )
        return ApiProblem(kind, detail, [FieldError(i.field, NOT_FINITE_MESSAGE) for i in found])
    if kind in (NO_USABLE_SAMPLE, UNPROCESSABLE):
        return ApiProblem(kind, str(error), found)
    return ApiProblem(kind, summarize(found), found)


def _default_issues(error: UnsteadyFramesError) -> list[FieldError]:
    """Return the field errors of ``error`` told from the error alone."""
    if isinstance(error, ExpressionError):
        return [expression_issue(error, "position")]
    if isinstance(error, GridError):
        return [FieldError("time", str(error))]
    if isinstance(error, NoUsableSampleError):
        return [FieldError("mothership.position", str(error))]
    if isinstance(error, DataError):
        return [FieldError("data", error.message, error.column, error.line)]
    if isinstance(error, FrameError):
        return [FieldError(error.field or "frame", error.message)]
    return []


def _never_finite(error: NoUsableSampleError) -> bool:
    """Tell whether every reason the grid is unusable is a value that is not finite."""
    return bool(error.reasons) and all(reason == NOT_FINITE for _, reason in error.reasons)
