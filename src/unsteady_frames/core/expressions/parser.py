"""Text to a checked SymPy expression, every error with its position.

The text is parsed with Python's :mod:`ast` (``mode="eval"``) and the tree
is walked against the allow-list of :mod:`unsteady_frames.core.expressions.grammar`; the
SymPy expression is built node by node.  User text never reaches SymPy's own
parser or Python's evaluator.  A rejected text raises an
:class:`~unsteady_frames.core.errors.ExpressionError` with the 0-based character offset of
the problem.

The steps live in :mod:`~unsteady_frames.core.expressions.parameters` (the
parameters' names and values), :mod:`~unsteady_frames.core.expressions.source`
(the text to an ast tree, offsets back to the text) and
:mod:`~unsteady_frames.core.expressions.builder` (the tree to SymPy).
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy

from unsteady_frames.core.expressions.builder import Builder, number
from unsteady_frames.core.expressions.grammar import (
    CONSTANTS,
    DEFAULT_LIMITS,
    T_SYMBOL,
    ExpressionLimits,
)
from unsteady_frames.core.expressions.parameters import check_parameters
from unsteady_frames.core.expressions.source import Source, check_size, check_text, parse_tree


def parse_expression(
    text: str,
    parameters: Mapping[str, float] | None = None,
    *,
    limits: ExpressionLimits = DEFAULT_LIMITS,
) -> sympy.Expr:
    """Parse one trajectory component into a SymPy expression of ``T_SYMBOL``.

    Parameters
    ----------
    text : str
        The expression, e.g. ``"t*cos(t)"`` (grammar in the module docstring).
    parameters : mapping of str to float, optional
        Named constants the text may use; they are substituted by their
        values (ints exactly).
    limits : ExpressionLimits, optional
        Bounds on the text and its tree.

    Returns
    -------
    sympy.Expr
        The expression; its only free symbol, if any, is ``T_SYMBOL``.

    Raises
    ------
    ExpressionError
        The text or a parameter is rejected.  ``offset`` is the 0-based
        character offset of the problem in ``text`` (None for parameters);
        ``component`` is left for the caller to set.
    """
    values = check_parameters(parameters)
    check_text(text, limits)
    source = Source(text)
    tree = parse_tree(source)
    check_size(tree, limits)
    names: dict[str, sympy.Expr] = dict(CONSTANTS)
    names.update((name, number(value)) for name, value in values.items())
    names[T_SYMBOL.name] = T_SYMBOL
    return Builder(source, names, sorted(values), limits).build(tree.body, 1)
