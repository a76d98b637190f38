"""Symbolic derivatives of one component: X, X', ..., X^(K) with SymPy, made numeric.

:func:`derivative_chain` differentiates in t (``grammar.T_SYMBOL``) and
refuses a chain whose size would blow up; :func:`numeric_form` replaces the
distributions that abs and sign leave (DiracDelta, unevaluated Derivatives
of sign) with 0 away from the kink and NaN on it.  Errors are
:class:`~unsteady_frames.core.errors.ExpressionError` with the component's index.
"""

from __future__ import annotations

import sympy

from unsteady_frames.core.errors import ExpressionError, ExpressionTooComplexError
from unsteady_frames.core.expressions.grammar import T_SYMBOL


def derivative_chain(
    index: int, expression: sympy.Expr, max_order: int, max_ops: int
) -> list[sympy.Expr]:
    """Return ``[X, X', ..., X^(max_order)]`` of one component, refusing symbolic blow-up.

    The size of each next derivative is predicted from the growth of the last
    one (``ops_k**2 / ops_(k-1)``), so that a product of many factors, whose
    k-th derivative has about n**k terms, is refused before SymPy spends
    minutes building it.
    """
    chain = [expression]
    previous_ops = max(sympy.count_ops(expression), 1)
    for order in range(1, max_order + 1):
        derivative = chain[-1].diff(T_SYMBOL)
        ops = sympy.count_ops(derivative)
        predicted = ops * ops / previous_ops if order < max_order else 0
        if ops > max_ops or predicted > max_ops:
            raise ExpressionTooComplexError(
                "expression too complex to differentiate", offset=0, component=index
            )
        chain.append(derivative)
        previous_ops = max(ops, 1)
    return chain


def _kink(argument: sympy.Expr) -> sympy.Expr:
    """0, except NaN where ``argument`` is 0: the derivative of sign away from its jump."""
    return sympy.Piecewise((sympy.nan, sympy.Eq(argument, 0)), (0, True))


def _is_sign_derivative(expression: sympy.Basic) -> bool:
    """Return True for an unevaluated derivative of sign(u)."""
    return isinstance(expression, sympy.Derivative) and isinstance(expression.expr, sympy.sign)


def numeric_form(index: int, order: int, expression: sympy.Expr) -> sympy.Expr:
    """Return ``expression`` with the distributions of abs/sign derivatives made numeric.

    d sign(u)/dt is 2 u' DiracDelta(u) for real u and an unevaluated
    Derivative otherwise; both are 0 where u != 0 and undefined where u = 0.
    Any other unevaluated Derivative cannot be computed and is rejected.
    """
    numeric = expression.replace(sympy.DiracDelta, lambda argument, *_: _kink(argument))
    numeric = numeric.replace(_is_sign_derivative, lambda d: _kink(d.expr.args[0]))
    leftover = numeric.atoms(sympy.Derivative)
    if leftover:
        raise ExpressionError(
            f"derivative {order} cannot be computed symbolically "
            f"(it contains {sorted(map(str, leftover))[0]})",
            offset=0,
            component=index,
        )
    return numeric
