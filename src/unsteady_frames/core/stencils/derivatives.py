"""Reference derivatives X' .. X^(K) of one trajectory at N samples.

By complex step where the trajectory is analytic (expressions free of abs,
sign, Piecewise ..., polynomial fits), by one-sided stencils inside one piece
of a spline, and by Richardson-extrapolated central differences otherwise
(:mod:`unsteady_frames.core.stencils`).  Shapes: derivatives (K, N, 3), bounds
(K, N), in the trajectory's units and components.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sympy

from unsteady_frames.core import vec
from unsteady_frames.core.stencils.arithmetic import (
    CENTRAL_STEP,
    COMPLEX_STEP,
    EPS,
    EVALUATION_ULPS,
    FORWARD,
    ROUGH_RTOL,
    finite_rows,
    piece_step,
    power_of_two,
    spline_knots,
    stencil_values,
    time_conditioning,
    time_scale,
    with_fallback,
)
from unsteady_frames.core.trajectory import FloatArray, Trajectory

ComplexEvaluator = Callable[[np.ndarray, int], np.ndarray]
"""Complex times (N,) and an order K to values (K + 1, N, 3) of X .. X^(K)."""

_NOT_ANALYTIC = (
    sympy.Abs,
    sympy.sign,
    sympy.Piecewise,
    sympy.Heaviside,
    sympy.DiracDelta,
    sympy.floor,
    sympy.ceiling,
    sympy.Min,
    sympy.Max,
    sympy.re,
    sympy.im,
    sympy.arg,
    sympy.conjugate,
    sympy.atan2,
)


@dataclass(frozen=True)
class Reference:
    """Reference derivatives of one body at N samples.

    Attributes
    ----------
    method : str
        ``complex_step``, ``central_difference`` or ``one_sided_difference``.
    derivatives : ndarray, shape (K, N, 3)
        ``derivatives[k - 1]`` is the reference for X^(k), k = 1 .. K.
    bound : ndarray, shape (K, N)
        Estimated error of each reference (rounding and truncation), same units.
    valid : ndarray of bool, shape (N,)
        Where every stencil value was finite.
    scale : ndarray, shape (N,)
        The body's own time scale (:func:`time_scale`; inf where it has none).
    unsmooth : int
        Samples left out because the trajectory is not smooth within the
        stencil (its two Richardson levels disagree: a kink of abs or sign).
    """

    method: str
    derivatives: FloatArray
    bound: FloatArray
    valid: np.ndarray
    scale: FloatArray
    unsmooth: int = 0


def _expression_evaluator(trajectory: Trajectory) -> ComplexEvaluator | None:
    all_orders = getattr(trajectory, "all_orders", None)
    expressions = getattr(trajectory, "expressions", None)
    if all_orders is None or expressions is None:
        return None
    for expression in expressions:
        if not isinstance(expression, sympy.Basic) or expression.has(*_NOT_ANALYTIC):
            return None

    def evaluate(t: np.ndarray, order: int) -> np.ndarray:
        out = np.empty((order + 1, t.shape[0], 3), dtype=np.complex128)
        for j, value in enumerate(all_orders(t)[: 3 * (order + 1)]):
            out[j // 3, :, j % 3] = value
        return out

    return evaluate


def _polynomial_evaluator(trajectory: Trajectory) -> ComplexEvaluator | None:
    chains = getattr(trajectory, "_derivatives", None)
    if chains is None or len(chains) != 3:
        return None
    if not all(hasattr(chain[0], "polynomial") for chain in chains):
        return None

    def evaluate(t: np.ndarray, order: int) -> np.ndarray:
        out = np.zeros((order + 1, t.shape[0], 3), dtype=np.complex128)
        for j, chain in enumerate(chains):
            for k, model in enumerate(chain[: order + 1]):
                out[k, :, j] = model.polynomial(t)
        return out

    return evaluate


def complex_evaluator(trajectory: Trajectory) -> ComplexEvaluator | None:
    """Return a function evaluating X .. X^(K) at complex times, or None where X is not analytic.

    Expressions (:class:`unsteady_frames.core.expressions.trajectory.ExpressionTrajectory`) free
    of non-analytic functions, and polynomial fits, qualify; splines and other
    trajectories do not.
    """
    return _expression_evaluator(trajectory) or _polynomial_evaluator(trajectory)


def derivative_reference(
    trajectory: Trajectory, t: FloatArray, consumed: FloatArray, dt: FloatArray
) -> Reference:
    """Compute references for X' .. X^(K) of ``trajectory`` at the times ``t``.

    Parameters
    ----------
    trajectory : Trajectory
    t : ndarray, shape (N,)
    consumed : ndarray, shape (K + 1, N, 3)
        The derivatives the analysis uses (only their magnitudes choose h).
    dt : ndarray, shape (N,)
        Local grid step.
    """
    order = consumed.shape[0] - 1
    own_scale = time_scale(consumed)
    scale = with_fallback(own_scale, dt)
    evaluator = complex_evaluator(trajectory)
    if evaluator is not None:
        reference = _complex_step(evaluator, t, order, scale, own_scale)
        if reference is not None:
            return reference
    knots = spline_knots(trajectory)
    if knots is not None:
        return _one_sided(trajectory, t, consumed, scale, knots, own_scale)
    return _central(trajectory, t, order, scale, own_scale)


def _complex_step(
    evaluator: ComplexEvaluator,
    t: FloatArray,
    order: int,
    scale: FloatArray,
    own_scale: FloatArray,
) -> Reference | None:
    h = COMPLEX_STEP * scale
    try:
        with np.errstate(all="ignore"):
            values = evaluator(t + 1j * h, order - 1)
            derivatives = values.imag / h[None, :, None]
    except (TypeError, ValueError, ArithmeticError, AttributeError):
        return None  # a function numpy cannot evaluate at complex arguments
    valid = finite_rows(derivatives)
    derivatives = np.where(valid[None, :, None], derivatives, 0.0)
    # Rounding only: Im X^(k-1)(t + ih) carries the relative error of one evaluation.
    bound = EVALUATION_ULPS * EPS * vec.norm(derivatives)
    return Reference("complex_step", derivatives, bound, valid, own_scale)


def _central(
    trajectory: Trajectory, t: FloatArray, order: int, scale: FloatArray, own_scale: FloatArray
) -> Reference:
    h = power_of_two(CENTRAL_STEP * scale)
    offsets = np.array([-2.0, -1.0, 1.0, 2.0])
    values = stencil_values(trajectory, t[None, :] + offsets[:, None] * h[None, :], order - 1)
    m2, m1, p1, p2 = values  # each (order, N, 3): X .. X^(order - 1)
    with np.errstate(all="ignore"):
        h3 = h[None, :, None]
        d1 = (p1 - m1) / (2.0 * h3)  # central difference at h
        d2 = (p2 - m2) / (4.0 * h3)  # and at 2h
        derivatives = (4.0 * d1 - d2) / 3.0  # Richardson: the 5-point stencil
        magnitude = np.maximum.reduce([vec.norm(v) for v in values])
        moved = time_conditioning(t, 2.0 * h, vec.norm(derivatives))
        rounding = 1.5 * (EVALUATION_ULPS * EPS * magnitude + moved) / h[None, :]
        # |d1 - d2| / 3 ~ h^2 |f'''| / 6 is the error of d1; the stencil's is smaller
        # by about (h / T)^2 for a function of time scale T.
        truncation = vec.norm(d1 - d2) / 3.0 * CENTRAL_STEP**2
        # A kink within t +- 2h (abs, sign) makes the two levels disagree at first order.
        rough = (
            truncation / CENTRAL_STEP**2 > ROUGH_RTOL * vec.norm(derivatives) + 10.0 * rounding
        ).any(axis=0)
    finite = finite_rows(values.reshape(-1, t.shape[0], 3)) & finite_rows(derivatives)
    valid = finite & ~rough
    derivatives = np.where(valid[None, :, None], derivatives, 0.0)
    bound = np.where(valid[None, :], rounding + truncation, 0.0)
    unsmooth = int((finite & rough).sum())
    return Reference("central_difference", derivatives, bound, valid, own_scale, unsmooth)


def _one_sided(
    trajectory: Trajectory,
    t: FloatArray,
    consumed: FloatArray,
    scale: FloatArray,
    knots: FloatArray,
    own_scale: FloatArray,
) -> Reference:
    order = consumed.shape[0] - 1
    step = piece_step(t, CENTRAL_STEP * scale, knots)
    h = np.abs(step)
    offsets = np.arange(5.0)
    values = stencil_values(trajectory, t[None, :] + offsets[:, None] * step[None, :], order - 1)
    with np.errstate(all="ignore"):
        derivatives = np.tensordot(FORWARD, values, axes=1) / step[None, :, None]
        magnitude = np.maximum.reduce([vec.norm(v) for v in values])
        moved = time_conditioning(t, 4.0 * h, vec.norm(derivatives))
        rounding = (128.0 / 12.0) * (EVALUATION_ULPS * EPS * magnitude + moved) / h[None, :]
    valid = finite_rows(values.reshape(-1, t.shape[0], 3)) & finite_rows(derivatives)
    derivatives = np.where(valid[None, :, None], derivatives, 0.0)
    bound = np.where(valid[None, :], rounding, 0.0)
    return Reference("one_sided_difference", derivatives, bound, valid, own_scale)
