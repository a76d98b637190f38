"""Trajectories given as three expressions of t, differentiated symbolically.

:func:`compile_trajectory` parses the three component texts with
:func:`unsteady_frames.core.expressions.parser.parse_expression`, differentiates each up to
``max_order`` with SymPy (:mod:`~unsteady_frames.core.expressions.symbolic`)
and compiles every derivative order to one numpy function of t
(:mod:`~unsteady_frames.core.expressions.lambdified`).  The result implements
:class:`unsteady_frames.core.trajectory.Trajectory`.
Compiled trajectories are cached, so repeating a request costs nothing.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import sympy

from unsteady_frames.core import kernels
from unsteady_frames.core.errors import ExpressionError
from unsteady_frames.core.expressions import compiled
from unsteady_frames.core.expressions.grammar import DEFAULT_LIMITS, ExpressionLimits
from unsteady_frames.core.expressions.lambdified import (
    TRIAL_TIMES,
    NumpyFunction,
    compile_all,
    evaluate,
)
from unsteady_frames.core.expressions.parameters import check_parameters
from unsteady_frames.core.expressions.parser import parse_expression
from unsteady_frames.core.expressions.symbolic import derivative_chain, numeric_form
from unsteady_frames.core.trajectory import FloatArray

_CACHE_SIZE = 256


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
        return evaluate(self._function, times, self.max_order)[: order + 1]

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
            trial = np.empty((self.max_order + 1, TRIAL_TIMES.shape[0], 3))
            with np.errstate(all="ignore"):
                loop(TRIAL_TIMES, trial)
        except Exception:  # an expression numba cannot compile: numpy it stays
            return None
        reference = evaluate(self._function, TRIAL_TIMES, self.max_order)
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
        derivative_chain(index, expression, max_order, limits.max_derivative_ops)
        for index, expression in enumerate(expressions)
    ]
    numeric = tuple(
        tuple(numeric_form(index, order, chain[order]) for index, chain in enumerate(chains))
        for order in range(max_order + 1)
    )
    return ExpressionTrajectory(texts, parameters, expressions, compile_all(numeric), numeric)


def _parse_component(
    index: int, text: str, parameters: Mapping[str, float], limits: ExpressionLimits
) -> sympy.Expr:
    try:
        return parse_expression(text, parameters, limits=limits)
    except ExpressionError as error:
        raise error.with_component(index) from None
