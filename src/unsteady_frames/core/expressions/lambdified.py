"""Every derivative order of three components as one numpy function of t.

:func:`compile_all` lambdifies the (K + 1) x 3 numeric expressions with one
common-subexpression pass and runs the function once at
:data:`TRIAL_TIMES`, so that what would fail at evaluation fails at compile
time; :func:`evaluate` calls it on times of shape (N,) and returns the
values as (K + 1, N, 3), in the components the texts are written in.
"""

from __future__ import annotations

import linecache
from collections.abc import Callable
from typing import Any

import numpy as np
import sympy
from sympy.printing.numpy import NumPyPrinter

from unsteady_frames.core.errors import ExpressionError
from unsteady_frames.core.expressions.grammar import T_SYMBOL
from unsteady_frames.core.trajectory import FloatArray

TRIAL_TIMES = np.array([0.5, 1.5])
"""Times of the evaluation run at compile time (any times would do: see ``_trial``)."""

NumpyFunction = Callable[[FloatArray], list[Any]]
"""Every derivative order lambdified: t of shape (N,) to 3 (K + 1) arrays (N,) or scalars."""


def compile_all(numeric: tuple[tuple[sympy.Expr, ...], ...]) -> NumpyFunction:
    """Return one numpy function of every order and component (one common-subexpression pass).

    Sin t, cos 2t and the like are then computed once for all orders.
    """
    function = _lambdify([expression for order in numeric for expression in order])
    try:
        _trial(function, len(numeric) - 1)
    except (ArithmeticError, TypeError, NameError, ValueError) as error:
        raise _evaluation_error(numeric, error) from None
    return function


def _lambdify(expressions: list[sympy.Expr]) -> NumpyFunction:
    """``sympy.lambdify`` of the expressions, as one function of t returning a list.

    lambdify files the generated source in ``linecache`` (for ``inspect``)
    and never removes it: a slow leak in a service compiling many distinct
    expressions.  The entry is dropped; the function does not need it.
    """
    function: NumpyFunction = sympy.lambdify(
        T_SYMBOL, expressions, modules="numpy", printer=_printer(), cse=True
    )
    linecache.cache.pop(function.__code__.co_filename, None)
    return function


def _printer() -> NumPyPrinter:
    """Make lambdify's numpy printer, printing the terms of a sum in SymPy's own order.

    lambdify's default sorts the terms of every sum for display, a third of
    the cost of compiling the report's example; the order of the terms
    changes nothing but the rounding.
    """
    return NumPyPrinter(
        {
            "fully_qualified_modules": False,
            "inline": True,
            "allow_unknown_functions": True,
            "user_functions": {},
            "order": "none",
        }
    )


def _trial(function: NumpyFunction, max_order: int) -> None:
    """Run ``function`` once, so that what fails at evaluation fails at compile time.

    Python-level failures (an unknown name, a constant too large for a
    float, a complex constant) do not depend on t: numpy operations on
    arrays never raise under ``np.errstate(all="ignore")``.
    """
    evaluate(function, TRIAL_TIMES, max_order)


def _evaluation_error(
    numeric: tuple[tuple[sympy.Expr, ...], ...], error: Exception
) -> ExpressionError:
    """Translate a failed trial into an ExpressionError tagged with the failing component."""
    message = f"expression cannot be evaluated numerically ({error})"
    for index in range(3):
        component = [order[index] for order in numeric]
        try:
            evaluate(_lambdify(component), TRIAL_TIMES, len(numeric) - 1, columns=1)
        except (ArithmeticError, TypeError, NameError, ValueError):
            return ExpressionError(message, offset=0, component=index)
    return ExpressionError(message, offset=0)


def evaluate(
    function: NumpyFunction, times: FloatArray, max_order: int, columns: int = 3
) -> FloatArray:
    """Evaluate every order at ``times``: shape (max_order + 1, N, columns).

    ``function`` returns the values order-major; constant components come
    back from numpy as scalars and are broadcast.
    """
    out = np.empty((max_order + 1, times.shape[0], columns))
    with np.errstate(all="ignore"):
        for j, value in enumerate(function(times)):
            if np.iscomplexobj(value):
                raise TypeError("the expression has complex values")
            out[j // columns, :, j % columns] = value
    return out
