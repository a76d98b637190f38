"""Build the SymPy expression of a parsed tree, allowed nodes only.

:class:`Builder` walks an :mod:`ast` tree against the allow-list of
:mod:`unsteady_frames.core.expressions.grammar` (numbers, ``t``,
parameters, + - * / ** ^, the listed functions) and builds the SymPy
expression node by node, refusing what is not allowed, what is too deep or
too large, and constants SymPy already knows are infinite or complex.  Each
error is an :class:`~unsteady_frames.core.errors.ExpressionError` at the
user's 0-based offset (through :class:`~unsteady_frames.core.expressions.source.Source`).
"""

from __future__ import annotations

import ast
import difflib
import math
from collections.abc import Mapping

import sympy

from unsteady_frames.core.errors import ExpressionError
from unsteady_frames.core.expressions.grammar import (
    ALIASES,
    CONSTANTS,
    FUNCTIONS,
    NOT_SMOOTH,
    OPERATOR_SYMBOLS,
    REJECTED,
    ExpressionLimits,
)
from unsteady_frames.core.expressions.source import Source

_FLOAT_DIGITS = 17
"""Decimal digits of SymPy Floats: enough for a float64 to survive printing."""

_MAX_NUMBER_DIGITS = 308.0
"""log10 of the largest numeric power result accepted (the float64 range)."""

_NON_FINITE = (
    sympy.S.ComplexInfinity,
    sympy.S.NaN,
    sympy.S.Infinity,
    sympy.S.NegativeInfinity,
    sympy.S.ImaginaryUnit,
)


def number(value: int | float) -> sympy.Expr:
    """Make a SymPy number: ints exact, floats with enough digits to print back."""
    if isinstance(value, int):
        return sympy.Integer(value)
    return sympy.Float(value, _FLOAT_DIGITS)


def _hint(name: str, candidates: list[str]) -> str:
    """Suggest a close candidate for ``name``: "; did you mean 'sin'?", else ""."""
    if name in ALIASES:
        return f"; did you mean '{ALIASES[name]}'?"
    close = difflib.get_close_matches(name, candidates, n=1)
    return f"; did you mean '{close[0]}'?" if close else ""


def _log10_magnitude(number: sympy.Expr) -> float:
    """log10 of |number| for a nonzero constant SymPy expression."""
    if number.is_Rational:
        return math.log10(abs(int(number.p))) - math.log10(int(number.q))
    return float(sympy.log(abs(number)).evalf(_FLOAT_DIGITS)) / math.log(10)


def _is_finite_real(value: sympy.Expr) -> bool:
    """Return False when SymPy already knows ``value`` is infinite, undefined or complex."""
    if value.has(*_NON_FINITE):
        return False
    return not (value.is_number and value.is_extended_real is False)


class Builder:
    """Builds the SymPy expression of an ast tree, allowed nodes only."""

    def __init__(
        self,
        source: Source,
        names: Mapping[str, sympy.Expr],
        parameters: list[str],
        limits: ExpressionLimits,
    ) -> None:
        self.source = source
        self.names = names
        self.parameters = parameters
        self.limits = limits

    def error(self, message: str, node: ast.expr | ast.keyword) -> ExpressionError:
        """Return an ExpressionError at the user's offset where ``node`` begins."""
        return ExpressionError(message, offset=self.source.offset(self.source.start(node)))

    def error_at(self, message: str, index: int) -> ExpressionError:
        """Return an ExpressionError at the user's offset of code index ``index``."""
        return ExpressionError(message, offset=self.source.offset(index))

    def build(self, node: ast.expr, depth: int) -> sympy.Expr:
        """Build the SymPy expression of ``node``, ``depth`` levels below the top (1)."""
        if depth > self.limits.max_depth:
            raise self.error(
                f"expression is nested too deeply (more than {self.limits.max_depth} levels)",
                node,
            )
        if isinstance(node, ast.Constant):
            return self._constant(node)
        if isinstance(node, ast.Name):
            return self._name(node)
        if isinstance(node, ast.UnaryOp):
            return self._unary(node, depth)
        if isinstance(node, ast.BinOp):
            return self._binary(node, depth)
        if isinstance(node, ast.Call):
            return self._call(node, depth)
        if isinstance(node, ast.Attribute):
            raise self._attribute_error(node)
        message = REJECTED.get(type(node), f"{type(node).__name__} is not allowed")
        raise self.error(message, node)

    def _attribute_error(self, node: ast.Attribute) -> ExpressionError:
        dot = self.source.code.find(".", self.source.end(node.value))
        return self.error_at(f"attribute access (.{node.attr}) is not allowed", dot)

    def _constant(self, node: ast.Constant) -> sympy.Expr:
        value = node.value
        if isinstance(value, bool) or value is None or value is Ellipsis:
            raise self.error(f"{value!r} is not allowed", node)
        if isinstance(value, complex):
            raise self.error("complex numbers (1j) are not allowed", node)
        if isinstance(value, str | bytes):
            raise self.error("strings are not allowed", node)
        if not isinstance(value, int | float):
            raise self.error(f"{type(value).__name__} literals are not allowed", node)
        if not abs(value) <= self.limits.max_literal:  # also catches 1e999 (inf)
            raise self.error(
                f"number {self.source.segment(node)} is too large "
                f"(at most {self.limits.max_literal:g})",
                node,
            )
        return number(value)

    def _name(self, node: ast.Name) -> sympy.Expr:
        name = node.id
        if name.startswith("__"):
            raise self.error(f"'{name}' is not allowed", node)
        if name in self.names:
            return self.names[name]
        if name in FUNCTIONS or name in NOT_SMOOTH:
            raise self.error(f"'{name}' is a function; call it as {name}(...)", node)
        message = f"unknown name '{name}'; the variable is 't'"
        if self.parameters:
            message += f", the parameters are {', '.join(self.parameters)}"
        raise self.error(message + _hint(name, [*self.parameters, *CONSTANTS]), node)

    def _unary(self, node: ast.UnaryOp, depth: int) -> sympy.Expr:
        if isinstance(node.op, ast.USub):
            return -self.build(node.operand, depth + 1)
        if isinstance(node.op, ast.UAdd):
            return self.build(node.operand, depth + 1)
        raise self.error(f"operator '{OPERATOR_SYMBOLS[type(node.op)]}' is not allowed", node)

    def _binary(self, node: ast.BinOp, depth: int) -> sympy.Expr:
        if isinstance(node.op, ast.Add | ast.Sub):
            return self._sum(node, depth)
        if isinstance(node.op, ast.Mult | ast.Div):
            return self._product(node, depth)
        if isinstance(node.op, ast.Pow):
            self._check_caret_chain(node)
            base = self.build(node.left, depth + 1)
            exponent = self.build(node.right, depth + 1)
            return self._power(base, exponent, node, node.right)
        symbol = OPERATOR_SYMBOLS.get(type(node.op), type(node.op).__name__)
        raise self.error_at(f"operator '{symbol}' is not allowed", self._operator_index(node))

    def _operator_index(self, node: ast.BinOp) -> int:
        return self.source.next_token(self.source.end(node.left))

    def _chain(
        self, node: ast.BinOp, kinds: tuple[type, ...]
    ) -> tuple[ast.expr, list[tuple[ast.BinOp, ast.expr]]]:
        """Unroll a left-nested chain ``a op b op c``: ``(a, [(op node, b), (op node, c)])``."""
        links: list[tuple[ast.BinOp, ast.expr]] = []
        current: ast.expr = node
        while isinstance(current, ast.BinOp) and isinstance(current.op, kinds):
            links.append((current, current.right))
            current = current.left
        return current, links[::-1]

    def _sum(self, node: ast.BinOp, depth: int) -> sympy.Expr:
        first, links = self._chain(node, (ast.Add, ast.Sub))
        terms = [self.build(first, depth + 1)]
        for link, operand in links:
            term = self.build(operand, depth + 1)
            terms.append(-term if isinstance(link.op, ast.Sub) else term)
        return sympy.Add(*terms)

    def _product(self, node: ast.BinOp, depth: int) -> sympy.Expr:
        first, links = self._chain(node, (ast.Mult, ast.Div))
        factors = [self.build(first, depth + 1)]
        for link, operand in links:
            factor = self.build(operand, depth + 1)
            if isinstance(link.op, ast.Div):
                if factor == 0:
                    raise self.error_at("division by zero", self._operator_index(link))
                factor = sympy.Pow(factor, -1)
            factors.append(factor)
        return self._checked(sympy.Mul(*factors), node)

    def _check_caret_chain(self, node: ast.BinOp) -> None:
        """Reject ``a^b^c``: MATLAB and Python group it differently."""
        right = node.right
        if not (isinstance(right, ast.BinOp) and isinstance(right.op, ast.Pow)):
            return
        if self.source.previous_char(self.source.start(right)) == "(":
            return  # a^(b^c)
        first, second = self._operator_index(node), self._operator_index(right)
        if self.source.is_caret(first) or self.source.is_caret(second):
            raise self.error_at(
                "a^b^c is ambiguous (MATLAB reads (a^b)^c, Python a^(b^c)); add parentheses",
                second,
            )

    def _power(
        self, base: sympy.Expr, exponent: sympy.Expr, node: ast.expr, exponent_node: ast.expr
    ) -> sympy.Expr:
        max_power = self.limits.max_power
        if exponent.is_Number and abs(exponent) > max_power:
            raise self.error(
                f"exponent {exponent} is too large (at most {max_power})", exponent_node
            )
        if base.is_number and exponent.is_Number and base != 0:
            digits = float(exponent) * _log10_magnitude(base)
            if abs(digits) > _MAX_NUMBER_DIGITS:
                raise self.error(
                    f"{self.source.segment(node)} is out of range (about 10^{digits:.0f})", node
                )
        result = sympy.Pow(base, exponent)
        if result.is_Pow and result.exp.is_Number and abs(result.exp) > max_power:
            raise self.error(
                f"exponent {result.exp} of the merged power is too large (at most {max_power})",
                node,
            )
        return self._checked(result, node)

    def _checked(self, value: sympy.Expr, node: ast.expr) -> sympy.Expr:
        if not _is_finite_real(value):
            raise self.error(f"{self.source.segment(node)} is undefined or not real", node)
        return value

    def _call(self, node: ast.Call, depth: int) -> sympy.Expr:
        name = self._function_name(node)
        function = FUNCTIONS[name]
        if node.keywords:
            keyword_ = node.keywords[0]
            shown = f" ({keyword_.arg}=...)" if keyword_.arg else ""
            raise self.error(f"keyword arguments are not allowed{shown}", keyword_)
        if len(node.args) not in function.arities:
            counts = " or ".join(str(n) for n in function.arities)
            plural = "" if function.arities == (1,) else "s"
            raise self.error(f"{name} takes {counts} argument{plural}, got {len(node.args)}", node)
        args = [self.build(arg, depth + 1) for arg in node.args]
        if name == "pow":
            return self._power(args[0], args[1], node, node.args[1])
        return self._checked(function.build(*args), node)

    def _function_name(self, node: ast.Call) -> str:
        """Return the name of the allowed function ``node`` calls, or raise an ExpressionError."""
        func = node.func
        if isinstance(func, ast.Attribute):
            raise self._attribute_error(func)
        if not isinstance(func, ast.Name):
            raise self.error("only a function name can be called, as in sin(t)", func)
        name = func.id
        if name.startswith("__"):
            raise self.error(f"'{name}' is not allowed", func)
        if name in FUNCTIONS:
            return name
        if name in NOT_SMOOTH:
            raise self.error(
                f"{name} is not allowed: it is not smooth, and the frame needs "
                "derivatives up to the 4th order",
                func,
            )
        if name in self.names:
            raise self.error(f"'{name}' is not a function; use '*' to multiply", func)
        raise self.error(f"unknown function '{name}'" + _hint(name, list(FUNCTIONS)), func)
