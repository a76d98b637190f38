"""The one table from core errors to problem types (unsteady_frames.service.errors.table)."""

from __future__ import annotations

import inspect

import pytest

from unsteady_frames.core import errors
from unsteady_frames.service.errors import catalogue
from unsteady_frames.service.errors.problem import FieldError
from unsteady_frames.service.errors.table import CORE_ERROR_KINDS, core_problem, problem_kind


def test_every_core_error_class_has_its_own_row() -> None:
    """Each class of core/errors.py is in the table once, with a documented kind."""
    classes = {
        cls
        for _, cls in inspect.getmembers(errors, inspect.isclass)
        if issubclass(cls, errors.UnsteadyFramesError)
    }
    rows = [cls for cls, _ in CORE_ERROR_KINDS]
    assert set(rows) == classes
    assert len(rows) == len(set(rows))
    assert all(kind in catalogue.PROBLEM_KINDS for _, kind in CORE_ERROR_KINDS)


@pytest.mark.parametrize(
    ("error", "kind"),
    [
        (
            errors.ExpressionTooComplexError("derivatives too large", component=1),
            catalogue.COMPUTATION_TOO_LARGE,
        ),
        (
            errors.ExpressionError("unknown function 'sinn'", component=1, offset=0),
            catalogue.INVALID_EXPRESSION,
        ),
        (errors.GridError("times must be strictly increasing"), catalogue.INVALID_TIME_GRID),
        (
            errors.DataError("expected a number, got 'abc'", line=7, column=3),
            catalogue.INVALID_DATA,
        ),
        (
            errors.NoUsableSampleError("no usable sample", [("mothership", "zero_speed")]),
            catalogue.NO_USABLE_SAMPLE,
        ),
        (
            errors.NoUsableSampleError("no usable sample", [("mav", "not_finite")]),
            catalogue.NON_FINITE_RESULT,
        ),
        (errors.UnsteadyFramesError("something else"), catalogue.UNPROCESSABLE),
    ],
)
def test_the_same_kind_with_and_without_field_context(
    error: errors.UnsteadyFramesError, kind: object
) -> None:
    """The route's fallback and the runner (with field context) answer one kind."""
    assert problem_kind(error) is kind
    assert core_problem(error).kind is kind
    assert core_problem(error, [FieldError("mav.position[1]", "why")]).kind is kind


def test_an_expression_problem_names_the_component_and_column() -> None:
    """Without field context the path is ``position[component]``, with the column."""
    problem = core_problem(errors.ExpressionError("unknown function 'sinn'", component=1, offset=0))
    assert [error.as_json() for error in problem.errors] == [
        {"field": "position[1]", "column": 1, "message": "unknown function 'sinn'"}
    ]
    assert problem.detail == "position[1]: unknown function 'sinn' (column 1)"


def test_a_grid_never_finite_names_every_field_once() -> None:
    """Every reason ``not_finite``: non-finite-result, each field named once."""
    error = errors.NoUsableSampleError(
        "no usable sample", [("mothership", "not_finite"), ("mav", "not_finite")]
    )
    fields = [FieldError("mothership.position", "a"), FieldError("mav.position", "b")]
    problem = core_problem(error, fields)
    assert problem.detail.startswith("mothership.position, mav.position: not finite at any")
    assert [issue.field for issue in problem.errors] == ["mothership.position", "mav.position"]
