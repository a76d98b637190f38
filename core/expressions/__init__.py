"""Trajectories given as expressions of t: safe parsing and symbolic derivatives.

Where things live:

- :mod:`~core.expressions.grammar`: the allow-list (numbers, ``t``, parameters,
  operators, functions) and the :class:`~core.expressions.grammar.ExpressionLimits`.
- :mod:`~core.expressions.parser`: text to a checked SymPy expression, errors with positions.
- :mod:`~core.expressions.trajectory`: SymPy derivatives compiled to numpy, cached,
  as an :class:`~core.expressions.trajectory.ExpressionTrajectory`.

The names below are re-exported for convenience; new code imports from the submodules.
"""

from core.expressions.grammar import DEFAULT_LIMITS, T_SYMBOL, ExpressionLimits
from core.expressions.parser import check_parameters, parse_expression
from core.expressions.trajectory import ExpressionTrajectory, compile_trajectory

__all__ = [
    "DEFAULT_LIMITS",
    "T_SYMBOL",
    "ExpressionLimits",
    "ExpressionTrajectory",
    "check_parameters",
    "compile_trajectory",
    "parse_expression",
]
