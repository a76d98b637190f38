"""What a trajectory expression may contain: the allow-list of the parser.

A component of a trajectory is a text such as ``"t*cos(t)"``.  It is parsed
with Python's :mod:`ast` (``mode="eval"``) and the tree is walked against an
allow-list; the SymPy expression is built node by node.  User text never
reaches SymPy's own parser or Python's evaluator.

Accepted
--------
- int and float literals, scientific notation (``1.5e-3``); ints stay exact,
  so ``1/3`` is the rational 1/3.
- the variable ``t``, the named parameters, and the constants ``pi``, ``e``
  and ``E``.
- ``+ - * / **``, unary ``-`` and ``+``, parentheses.
- ``^`` as a power, for MATLAB users.  It is replaced by ``**`` before
  parsing, so it has the precedence and the right-associativity of ``**``
  (``2*t^2`` is ``2*t**2``, ``-t^2`` is ``-(t**2)``).  Because MATLAB reads
  ``a^b^c`` as ``(a^b)^c`` and Python as ``a^(b^c)``, an unparenthesised
  chain of powers written with ``^`` is rejected as ambiguous.
- the functions sin cos tan sec csc cot asin acos atan atan2(y, x) sinh cosh
  tanh asinh acosh atanh exp log(x) log(x, base) log10 log2 sqrt cbrt (the
  real cube root) abs hypot(x, y) pow(x, y).

Everything else is rejected with an :class:`~unsteady_frames.core.errors.ExpressionError`
that says what is wrong and where (a 0-based character offset into the
text).  Non-smooth functions (sign, min, max, floor, ...) are refused on
purpose: the frame needs derivatives up to the 4th order.  ``abs`` is
accepted: where its argument is 0 its 2nd and higher derivatives are NaN,
and its 1st is sign(0) = 0 (NaN when SymPy cannot prove the argument real).

Limits (:class:`ExpressionLimits`) bound the text length, the nesting depth,
the number of tree nodes, the magnitude of literals and numeric exponents,
so that no text can exhaust memory, time or Python's recursion limit.
"""

from __future__ import annotations

import ast
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import sympy

T_SYMBOL = sympy.Symbol("t", real=True)
"""The time variable of every expression."""


@dataclass(frozen=True)
class ExpressionLimits:
    """Bounds on what one expression may contain.

    Attributes
    ----------
    max_length : int
        Characters in the text.
    max_depth : int
        Nesting levels of the tree; a chain like ``a + b - c + d`` or
        ``a * b / c`` counts as one level.
    max_nodes : int
        Numbers, names and operations in the tree.
    max_literal : float
        Largest magnitude of a number literal.
    max_power : int
        Largest magnitude of a numeric exponent (``t**64``), also after
        SymPy merges nested powers (``(t**8)**16`` is ``t**128``).
    max_derivative_ops : int
        Largest ``sympy.count_ops`` of a derivative (used by
        :func:`unsteady_frames.core.expressions.trajectory.compile_trajectory`).
    """

    max_length: int = 1000
    max_depth: int = 40
    max_nodes: int = 400
    max_literal: float = 1e12
    max_power: int = 64
    max_derivative_ops: int = 20000


DEFAULT_LIMITS = ExpressionLimits()

CONSTANTS: dict[str, sympy.Expr] = {"pi": sympy.pi, "e": sympy.E, "E": sympy.E}

NOT_SMOOTH = frozenset(
    {"sign", "min", "max", "floor", "ceil", "round", "trunc", "mod", "heaviside"}
)

ALIASES = {
    "ln": "log",
    "arcsin": "asin",
    "arccos": "acos",
    "arctan": "atan",
    "arctan2": "atan2",
    "arcsinh": "asinh",
    "arccosh": "acosh",
    "arctanh": "atanh",
    "power": "pow",
    "fabs": "abs",
    "absolute": "abs",
}
"""Names from numpy, MATLAB or C that users try, and what to write instead."""


def _real_abs(x: sympy.Expr) -> sympy.Expr:
    """|x|, written so that SymPy can differentiate it.

    SymPy's ``Abs`` of an argument it cannot prove real (``log(t)``)
    differentiates into re/im parts and unevaluated derivatives;
    ``sqrt(x**2)`` is the same function for real x and differentiates cleanly.
    """
    return sympy.Abs(x) if x.is_extended_real else sympy.sqrt(x**2)


class RealCbrt(sympy.Function):  # type: ignore[misc]  # sympy is untyped
    """The real cube root, negative for negative x; ``numpy.cbrt`` once compiled.

    SymPy's ``cbrt(x)`` is ``x**(1/3)``, complex for x < 0.  Written with
    elementary functions the real root needs x twice (``sign(x)*|x|**(1/3)``),
    which doubles the tree at every nesting level; this function needs it once
    and differentiates to itself: d cbrt(x)/dx = 1 / (3 cbrt(x)**2).  It is
    left unevaluated, numbers included.
    """

    nargs = 1

    def fdiff(self, argindex: int = 1) -> sympy.Expr:
        """Differentiate: d cbrt(x)/dx = 1 / (3 cbrt(x)**2)."""
        return 1 / (3 * self**2)

    def _eval_is_extended_real(self) -> bool | None:
        real: bool | None = self.args[0].is_extended_real
        return real

    def _numpycode(self, printer: Any) -> str:
        return f"{printer._module_format('numpy.cbrt')}({printer._print(self.args[0])})"


@dataclass(frozen=True)
class AllowedFunction:
    """A function the grammar accepts: its numbers of arguments and its SymPy builder."""

    arities: tuple[int, ...]
    build: Callable[..., sympy.Expr]


def _unary(function: Callable[[sympy.Expr], sympy.Expr]) -> AllowedFunction:
    return AllowedFunction((1,), function)


FUNCTIONS: dict[str, AllowedFunction] = {
    "sin": _unary(sympy.sin),
    "cos": _unary(sympy.cos),
    "tan": _unary(sympy.tan),
    "sec": _unary(sympy.sec),
    "csc": _unary(sympy.csc),
    "cot": _unary(sympy.cot),
    "asin": _unary(sympy.asin),
    "acos": _unary(sympy.acos),
    "atan": _unary(sympy.atan),
    "atan2": AllowedFunction((2,), sympy.atan2),
    "sinh": _unary(sympy.sinh),
    "cosh": _unary(sympy.cosh),
    "tanh": _unary(sympy.tanh),
    "asinh": _unary(sympy.asinh),
    "acosh": _unary(sympy.acosh),
    "atanh": _unary(sympy.atanh),
    "exp": _unary(sympy.exp),
    "log": AllowedFunction((1, 2), sympy.log),
    "log10": _unary(lambda x: sympy.log(x, 10)),
    "log2": _unary(lambda x: sympy.log(x, 2)),
    "sqrt": _unary(sympy.sqrt),
    "cbrt": _unary(RealCbrt),
    "abs": _unary(_real_abs),
    "hypot": AllowedFunction((2,), lambda x, y: sympy.sqrt(x**2 + y**2)),
    "pow": AllowedFunction((2,), sympy.Pow),  # built by _Builder._power, for its checks
}

REJECTED: dict[type[ast.AST], str] = {
    ast.Lambda: "lambda is not allowed",
    ast.ListComp: "comprehensions are not allowed",
    ast.SetComp: "comprehensions are not allowed",
    ast.DictComp: "comprehensions are not allowed",
    ast.GeneratorExp: "comprehensions are not allowed",
    ast.List: "lists are not allowed",
    ast.Tuple: "tuples are not allowed (is there a stray comma?)",
    ast.Dict: "dicts are not allowed",
    ast.Set: "sets are not allowed",
    ast.Subscript: "subscripts (x[...]) are not allowed",
    ast.Slice: "slices are not allowed",
    ast.Compare: "comparisons are not allowed",
    ast.BoolOp: "boolean operators (and, or) are not allowed",
    ast.IfExp: "conditional expressions (a if c else b) are not allowed",
    ast.NamedExpr: "assignments (:=) are not allowed",
    ast.Starred: "starred arguments (*x) are not allowed",
    ast.JoinedStr: "f-strings are not allowed",
    ast.FormattedValue: "f-strings are not allowed",
    ast.Await: "await is not allowed",
    ast.Yield: "yield is not allowed",
    ast.YieldFrom: "yield is not allowed",
}

OPERATOR_SYMBOLS: dict[type[ast.AST], str] = {
    ast.Mod: "%",
    ast.FloorDiv: "//",
    ast.MatMult: "@",
    ast.LShift: "<<",
    ast.RShift: ">>",
    ast.BitOr: "|",
    ast.BitAnd: "&",
    ast.BitXor: "^",
    ast.Not: "not",
    ast.Invert: "~",
}
