"""Check the parameters an expression may name: identifiers, finite real values.

A parameter may not shadow ``t``, a function or a constant of
:mod:`unsteady_frames.core.expressions.grammar`; integers are kept exact,
the other values become floats.  Errors are
:class:`~unsteady_frames.core.errors.ExpressionError` with ``offset=None``.
"""

from __future__ import annotations

import keyword
import math
import numbers
from collections.abc import Mapping

from unsteady_frames.core.errors import ExpressionError
from unsteady_frames.core.expressions.grammar import CONSTANTS, FUNCTIONS, NOT_SMOOTH, T_SYMBOL


def check_parameters(parameters: Mapping[str, float] | None) -> dict[str, int | float]:
    """Validate parameter names and values.

    Parameters
    ----------
    parameters : mapping of str to int or float, or None
        Names usable in expressions and their values.

    Returns
    -------
    dict of str to int or float
        The same parameters, integers as ``int`` (kept exact), the rest as
        ``float``.

    Raises
    ------
    ExpressionError
        A name is not an identifier or shadows ``t``, a function or a
        constant; a value is not a finite real number.  ``offset`` is None.
    """
    checked: dict[str, int | float] = {}
    for name, value in (parameters or {}).items():
        _check_parameter_name(name)
        checked[name] = _check_parameter_value(name, value)
    return checked


def _check_parameter_name(name: object) -> None:
    if not isinstance(name, str) or not name.isidentifier() or keyword.iskeyword(name):
        raise ExpressionError(f"parameter name {name!r} is not an identifier")
    if name.startswith("__"):
        raise ExpressionError(f"parameter name '{name}' is not allowed")
    if name == T_SYMBOL.name:
        raise ExpressionError(f"parameter '{name}' would shadow the variable t")
    if name in FUNCTIONS or name in NOT_SMOOTH:
        raise ExpressionError(f"parameter '{name}' would shadow the function {name}")
    if name in CONSTANTS:
        raise ExpressionError(f"parameter '{name}' would shadow the constant {name}")


def _check_parameter_value(name: str, value: object) -> int | float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ExpressionError(
            f"parameter '{name}' must be a real number, got {type(value).__name__}"
        )
    if isinstance(value, numbers.Integral):
        return int(value)
    number = float(value)
    if not math.isfinite(number):
        raise ExpressionError(f"parameter '{name}' must be finite, got {number}")
    return number
