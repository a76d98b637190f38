"""Trajectories given as three expressions of t, differentiated symbolically.

:func:`compile_trajectory` parses the three component texts with
:func:`unsteady_frames.core.expressions.parser.parse_expression`, differentiates each up to
``max_order`` with SymPy and compiles every derivative order to one numpy
function of t.  The result implements :class:`unsteady_frames.core.trajectory.Trajectory`.
Compiled trajectories are cached, so repeating a request costs nothing.
"""

from __future__ import annotations

import functools
import linecache
import threading
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import sympy
from sympy.printing.numpy import NumPyPrinter

from unsteady_frames.core import kernels
from unsteady_frames.core.errors import ExpressionError, ExpressionTooComplexError
from unsteady_frames.core.expressions import compiled
from unsteady_frames.core.expressions.grammar import DEFAULT_LIMITS, T_SYMBOL, ExpressionLimits
from unsteady_frames.core.expressions.parameters import check_parameters
from unsteady_frames.core.expressions.parser import parse_expression
from unsteady_frames.core.trajectory import FloatArray

_CACHE_SIZE = 256

_TRIAL_TIMES = np.array([0.5, 1.5])
"""Times of the evaluation run at compile time (any times would do: see _trial)."""

NumpyFunction = Callable[[FloatArray], list[Any]]
"""Every derivative order lambdified: t of shape (N,) to 3 (K + 1) arrays (N,) or scalars."""


class ExpressionTrajectory:
    """A curve X(t) whose three components are expressions of t.

    Build it with :func:`compile_trajectory`.  Instances are shared through a
    cache: treat them, ``parameters`` included, as read-only.

    Attributes
    ----------
    time_range : None
        Expressions are defined for every t.
    components : tuple of 3 str
        The texts, as given.
    parameters : dict of str to int or float
        The parameter values substituted into the texts.
    expressions : tuple of 3 sympy.Expr
        The parsed components, expressions of ``unsteady_frames.core.expressions.grammar.T_SYMBOL``.
    max_order : int
        Highest derivative order compiled.
    """

    time_range: tuple[float, float] | None = None

    def __init__(
        self,
        components: tuple[str, str, str],
        parameters: dict[str, int | float],
        expressions: tuple[sympy.Expr, ...],
        function: NumpyFunction,
        numeric: tuple[tuple[sympy.Expr, ...], ...],
    ) -> None:
        self.components = components
        self.parameters = parameters
        self.expressions = expressions
        self._function = function  # every order: 3 (K + 1) values, order-major
        self._numeric = numeric  # numeric[k][c]: what the function computes
        self._calls = 0
        self._evaluated = 0
        self._loop: compiled.CompiledDerivatives | None = None
        self._loop_source: str | None = None
        self._loop_failed = False
        self._lock = threading.Lock()

    @property
    def max_order(self) -> int:
        """Highest derivative order compiled."""
        return len(self._numeric) - 1

    def __repr__(self) -> str:
        """Show the texts and the parameters."""
        return f"ExpressionTrajectory({self.components!r}, parameters={self.parameters!r})"

    def derivatives(self, t: FloatArray, order: int) -> FloatArray:
        """Position and its time derivatives.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Times.
        order : int
            Highest derivative wanted, 0 to ``max_order``.

        Returns
        -------
        ndarray of float64, shape (order + 1, N, 3)
            ``out[k, n]`` is d^k X / dt^k at ``t[n]``, in the components the
            texts are written in.  Values are not filtered: where an
            expression is undefined (``log(0)``, ``1/t`` at 0, the kink of
            ``abs``) they are NaN or infinite.

        Raises
        ------
        ValueError
            ``order`` is outside 0 to ``max_order``, or ``t`` is not 1-D.
        """
        if not 0 <= order <= self.max_order:
            raise ValueError(f"Expected `order` between 0 and {self.max_order}, got {order}.")
        times = np.asarray(t, dtype=np.float64)
        if times.ndim != 1:
            raise ValueError(f"Expected `t` of shape (N,), got shape {times.shape}.")
        loop = self._loop or self._loop_if_it_pays(times.shape[0])
        if loop is not None:
            out = np.empty((self.max_order + 1, times.shape[0], 3))
            loop(times, out)
            return out[: order + 1]
        return _evaluate(self._function, times, self.max_order)[: order + 1]

    def all_orders(self, t: np.ndarray) -> list[Any]:
        """X, X', ... X^(K) at ``t`` (real or complex, shape (N,)): 3 (K + 1) arrays or scalars.

        Order-major (``[x, y, z, x', y', z', ...]``), straight from the numpy
        function (for the complex-step checks of :mod:`unsteady_frames.core.stencils`).
        """
        return self._function(t)

    def _loop_if_it_pays(self, samples: int) -> compiled.CompiledDerivatives | None:
        """Return the compiled loop, once what it would have saved pays for compiling it.

        This call and its ``samples`` are counted first; see
        :mod:`unsteady_frames.core.expressions.compiled` for the break-even.  None until then,
        and where numba is missing or fails.
        """
        self._calls += 1
        self._evaluated += samples
        if self._loop_failed:
            return None
        saved = compiled.saving(self._calls, self._evaluated)
        if saved < compiled.LOAD_SECONDS:
            return None
        if saved < compiled.COMPILE_SECONDS and not compiled.cached(self._source()):
            return None
        return self.compile_loop()

    def _source(self) -> str:
        if self._loop_source is None:
            self._loop_source = compiled.source(self._numeric)
        return self._loop_source

    def compile_loop(self) -> compiled.CompiledDerivatives | None:
        """Compile (or load from the disk cache) the numba loop of every order now.

        Used from then on by :meth:`derivatives`; None, and the numpy functions
        kept, where numba is missing, cannot compile the expressions or disagrees
        with numpy beyond rounding at trial times.
        """
        with self._lock:
            if self._loop is None and not self._loop_failed:
                self._loop = self._compiled_loop()
                self._loop_failed = self._loop is None
        return self._loop

    def _compiled_loop(self) -> compiled.CompiledDerivatives | None:
        if kernels.backend() != "numba" or not self._numeric:
            return None
        try:
            loop = compiled.compile_derivatives(self._source())
            trial = np.empty((self.max_order + 1, _TRIAL_TIMES.shape[0], 3))
            with np.errstate(all="ignore"):
                loop(_TRIAL_TIMES, trial)
        except Exception:  # an expression numba cannot compile: numpy it stays
            return None
        reference = _evaluate(self._function, _TRIAL_TIMES, self.max_order)
        if not np.allclose(trial, reference, rtol=1e-12, atol=0.0, equal_nan=True):
            return None
        return loop


def compile_trajectory(
    components: Sequence[str],
    parameters: Mapping[str, float] | None = None,
    *,
    max_order: int = 4,
    limits: ExpressionLimits = DEFAULT_LIMITS,
) -> ExpressionTrajectory:
    """Parse, differentiate and compile a trajectory given by expressions.

    Parameters
    ----------
    components : sequence of 3 str
        The x, y, z (or T, N, B) components as expressions of t.
    parameters : mapping of str to float, optional
        Named constants the expressions may use.
    max_order : int, optional
        Highest derivative order to compile (the frame needs 4).
    limits : ExpressionLimits, optional
        Bounds on each text and on the size of its derivatives.

    Returns
    -------
    ExpressionTrajectory
        The same object for equal arguments (cached).

    Raises
    ------
    ExpressionError
        A text or parameter is rejected, a derivative grows too large, or a
        derivative cannot be evaluated with numpy.  ``component`` is the
        index of the offending text when there is one.
    ValueError
        ``max_order`` is not a non-negative int.
    """
    texts = _check_components(components)
    values = check_parameters(parameters)
    if isinstance(max_order, bool) or not isinstance(max_order, int) or max_order < 0:
        raise ValueError(f"Expected `max_order` to be a non-negative int, got {max_order!r}.")
    # The int flag keeps 1 and 1.0 apart: they compare equal but build different SymPy numbers.
    key = tuple(sorted((name, value, isinstance(value, int)) for name, value in values.items()))
    return _compile(texts, key, max_order, limits)


def _check_components(components: Sequence[str]) -> tuple[str, str, str]:
    if isinstance(components, str):
        raise ExpressionError("expected 3 component expressions, got one string")
    texts = tuple(components)
    if len(texts) != 3:
        raise ExpressionError(f"expected 3 component expressions, got {len(texts)}")
    for index, text in enumerate(texts):
        if not isinstance(text, str):
            raise ExpressionError(f"expected a string, got {type(text).__name__}", component=index)
    return texts[0], texts[1], texts[2]


def compile_cache_info() -> tuple[int, int]:
    """(hits, misses) of this process's compiled-trajectory cache since start-up."""
    info = _compile.cache_info()
    return info.hits, info.misses


@functools.lru_cache(maxsize=_CACHE_SIZE)
def _compile(
    texts: tuple[str, str, str],
    parameter_key: tuple[tuple[str, int | float, bool], ...],
    max_order: int,
    limits: ExpressionLimits,
) -> ExpressionTrajectory:
    parameters = {name: value for name, value, _ in parameter_key}
    expressions = tuple(
        _parse_component(index, text, parameters, limits) for index, text in enumerate(texts)
    )
    chains = [
        _derivative_chain(index, expression, max_order, limits.max_derivative_ops)
        for index, expression in enumerate(expressions)
    ]
    numeric = tuple(
        tuple(_numeric_form(index, order, chain[order]) for index, chain in enumerate(chains))
        for order in range(max_order + 1)
    )
    return ExpressionTrajectory(texts, parameters, expressions, _compile_all(numeric), numeric)


def _parse_component(
    index: int, text: str, parameters: Mapping[str, float], limits: ExpressionLimits
) -> sympy.Expr:
    try:
        return parse_expression(text, parameters, limits=limits)
    except ExpressionError as error:
        raise error.with_component(index) from None


def _derivative_chain(
    index: int, expression: sympy.Expr, max_order: int, max_ops: int
) -> list[sympy.Expr]:
    """``[X, X', ..., X^(max_order)]`` of one component, refusing symbolic blow-up.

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
    return isinstance(expression, sympy.Derivative) and isinstance(expression.expr, sympy.sign)


def _numeric_form(index: int, order: int, expression: sympy.Expr) -> sympy.Expr:
    """``expression`` with the distributions of abs/sign derivatives made numeric.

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


def _compile_all(numeric: tuple[tuple[sympy.Expr, ...], ...]) -> NumpyFunction:
    """One numpy function of every order and component (one common-subexpression pass).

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
    _evaluate(function, _TRIAL_TIMES, max_order)


def _evaluation_error(
    numeric: tuple[tuple[sympy.Expr, ...], ...], error: Exception
) -> ExpressionError:
    """Translate a failed trial into an ExpressionError tagged with the failing component."""
    message = f"expression cannot be evaluated numerically ({error})"
    for index in range(3):
        component = [order[index] for order in numeric]
        try:
            _evaluate(_lambdify(component), _TRIAL_TIMES, len(numeric) - 1, columns=1)
        except (ArithmeticError, TypeError, NameError, ValueError):
            return ExpressionError(message, offset=0, component=index)
    return ExpressionError(message, offset=0)


def _evaluate(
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
