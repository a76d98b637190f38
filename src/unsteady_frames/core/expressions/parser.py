"""Text to a checked SymPy expression, every error with its position.

The text is parsed with Python's :mod:`ast` (``mode="eval"``) and the tree
is walked against the allow-list of :mod:`unsteady_frames.core.expressions.grammar`; the
SymPy expression is built node by node.  User text never reaches SymPy's own
parser or Python's evaluator.  A rejected text raises an
:class:`~unsteady_frames.core.errors.ExpressionError` with the 0-based character offset of
the problem.
"""

from __future__ import annotations

import ast
import difflib
import keyword
import math
import numbers
import warnings
from collections.abc import Mapping

import sympy

from unsteady_frames.core.errors import ExpressionError
from unsteady_frames.core.expressions.grammar import (
    ALIASES,
    CONSTANTS,
    DEFAULT_LIMITS,
    FUNCTIONS,
    NOT_SMOOTH,
    OPERATOR_SYMBOLS,
    REJECTED,
    T_SYMBOL,
    ExpressionLimits,
)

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
    _check_text(text, limits)
    source = _Source(text)
    tree = _parse_tree(source)
    _check_size(tree, limits)
    names: dict[str, sympy.Expr] = dict(CONSTANTS)
    names.update((name, _number(value)) for name, value in values.items())
    names[T_SYMBOL.name] = T_SYMBOL
    return _Builder(source, names, sorted(values), limits).build(tree.body, 1)


def _number(value: int | float) -> sympy.Expr:
    """Make a SymPy number: ints exact, floats with enough digits to print back."""
    if isinstance(value, int):
        return sympy.Integer(value)
    return sympy.Float(value, _FLOAT_DIGITS)


def _check_text(text: str, limits: ExpressionLimits) -> None:
    if len(text) > limits.max_length:
        raise ExpressionError(
            f"expression is too long ({len(text)} characters, at most {limits.max_length})",
            offset=limits.max_length,
        )
    if not text.strip():
        raise ExpressionError("expression is empty", offset=0)
    if "\x00" in text:
        raise ExpressionError("expression contains a NUL character", offset=text.index("\x00"))


class _Source:
    """The text given to ``ast.parse``, and the way back to the user's offsets.

    Leading whitespace is dropped (``mode="eval"`` refuses it) and each ``^``
    becomes ``**``; ``origin[i]`` is the user's offset of code character i.
    """

    def __init__(self, text: str) -> None:
        start = len(text) - len(text.lstrip())
        pieces: list[str] = []
        self.origin: list[int] = []
        for offset in range(start, len(text)):
            piece = "**" if text[offset] == "^" else text[offset]
            pieces.append(piece)
            self.origin.extend([offset] * len(piece))
        self.origin.append(len(text))
        self.text = text
        self.code = "".join(pieces)
        self._line_starts = [0] + [i + 1 for i, char in enumerate(self.code) if char == "\n"]

    def index(self, lineno: int, col_offset: int) -> int:
        """Index into ``code`` of an ast position (1-based line, UTF-8 byte column)."""
        start = self._line_starts[min(max(lineno, 1), len(self._line_starts)) - 1]
        line = self.code[start:]
        if not line.isascii():
            col_offset = len(line.encode("utf-8")[:col_offset].decode("utf-8", "ignore"))
        return start + col_offset

    def start(self, node: ast.expr | ast.keyword) -> int:
        """Index into ``code`` where ``node`` begins."""
        return self.index(node.lineno, node.col_offset)

    def end(self, node: ast.expr) -> int:
        """Index into ``code`` just after ``node``."""
        assert node.end_lineno is not None
        assert node.end_col_offset is not None
        return self.index(node.end_lineno, node.end_col_offset)

    def offset(self, index: int) -> int:
        """Map code index ``index`` back to the user's offset."""
        return self.origin[min(max(index, 0), len(self.code))]

    def segment(self, node: ast.expr) -> str:
        """Return the user's text of ``node``."""
        return self.text[self.offset(self.start(node)) : self.offset(self.end(node))]

    def next_token(self, index: int) -> int:
        """Index of the first character at or after ``index`` that is not a space or ')'."""
        while index < len(self.code) and self.code[index] in " \t\r\n\f)":
            index += 1
        return index

    def previous_char(self, index: int) -> str:
        """Return the last character before ``index`` that is not whitespace ('' if none)."""
        return self.code[:index].rstrip()[-1:]

    def is_caret(self, index: int) -> bool:
        """Whether code index ``index`` was written as ``^``."""
        return self.text[self.offset(index) : self.offset(index) + 1] == "^"


def _parse_tree(source: _Source) -> ast.Expression:
    """``ast.parse`` in eval mode, every failure an ExpressionError.

    SyntaxWarnings (``1if t else 0``: "invalid decimal literal") are silenced:
    the text is the user's, not code to fix, and the tree is checked anyway.
    """
    try:
        with warnings.catch_warnings(action="ignore", category=SyntaxWarning):
            return ast.parse(source.code, mode="eval")
    except SyntaxError as error:
        raise _syntax_error(source, error) from None
    except (MemoryError, RecursionError):
        raise ExpressionError("expression is too complex to parse", offset=0) from None


def _syntax_error(source: _Source, error: SyntaxError) -> ExpressionError:
    """Translate a SyntaxError into an ExpressionError at the column Python reports."""
    if not error.offset or not error.lineno:  # Python points past the end
        return ExpressionError(
            "syntax error: the expression is incomplete", offset=len(source.text)
        )
    index = source.index(error.lineno, 0) + error.offset - 1
    return ExpressionError(f"syntax error: {error.msg}", offset=source.offset(index))


def _check_size(tree: ast.Expression, limits: ExpressionLimits) -> None:
    count = sum(isinstance(node, ast.expr) for node in ast.walk(tree))
    if count > limits.max_nodes:
        raise ExpressionError(
            f"expression is too large ({count} numbers, names and operations; "
            f"at most {limits.max_nodes})",
            offset=0,
        )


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


class _Builder:
    """Builds the SymPy expression of an ast tree, allowed nodes only."""

    def __init__(
        self,
        source: _Source,
        names: Mapping[str, sympy.Expr],
        parameters: list[str],
        limits: ExpressionLimits,
    ) -> None:
        self.source = source
        self.names = names
        self.parameters = parameters
        self.limits = limits

    def error(self, message: str, node: ast.expr | ast.keyword) -> ExpressionError:
        return ExpressionError(message, offset=self.source.offset(self.source.start(node)))

    def error_at(self, message: str, index: int) -> ExpressionError:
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
        return _number(value)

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
