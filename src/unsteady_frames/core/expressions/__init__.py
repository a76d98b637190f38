"""Trajectories given as expressions of t: safe parsing and symbolic derivatives.

Where things live:

- :mod:`~unsteady_frames.core.expressions.grammar`: the allow-list (numbers, ``t``, parameters,
  operators, functions) and the :class:`~unsteady_frames.core.expressions.grammar.ExpressionLimits`.
- :mod:`~unsteady_frames.core.expressions.parser`: text to a checked SymPy expression, errors with
  positions, in three steps: :mod:`~unsteady_frames.core.expressions.parameters` (names and
  values), :mod:`~unsteady_frames.core.expressions.source` (text to an ast tree, offsets back)
  and :mod:`~unsteady_frames.core.expressions.builder` (the tree to SymPy).
- :mod:`~unsteady_frames.core.expressions.trajectory`: SymPy derivatives compiled to numpy, cached,
  as an :class:`~unsteady_frames.core.expressions.trajectory.ExpressionTrajectory`.
  Its steps: :mod:`~unsteady_frames.core.expressions.symbolic` (the SymPy derivatives),
  :mod:`~unsteady_frames.core.expressions.lambdified` (one numpy function of every order) and
  :mod:`~unsteady_frames.core.expressions.compiled` (the numba loop, once it pays).

The names below are re-exported for convenience; new code imports from the submodules.
"""

from unsteady_frames.core.expressions.grammar import DEFAULT_LIMITS, T_SYMBOL, ExpressionLimits
from unsteady_frames.core.expressions.parameters import check_parameters
from unsteady_frames.core.expressions.parser import parse_expression
from unsteady_frames.core.expressions.trajectory import ExpressionTrajectory, compile_trajectory

__all__ = [
    "DEFAULT_LIMITS",
    "T_SYMBOL",
    "ExpressionLimits",
    "ExpressionTrajectory",
    "check_parameters",
    "compile_trajectory",
    "parse_expression",
]
