"""Reference derivatives of a trajectory, independent of its own derivative formulas.

The consistency report checks every derivative the analysis consumes (R' to
R'''' and rbar' to rbar''') against the trajectory evaluated near each
sample, and the MAV's v and a against central differences of r(t +- h)
(math.md section 11).  Three ways, chosen per trajectory:

- ``complex_step``: X^(k) = Im X^(k-1)(t + i h) / h with h = 1e-20 T (T the
  sample's time scale).  No subtraction, so no cancellation: exact to
  rounding where X is analytic.  Used for expressions without abs, sign,
  atan2, cbrt or Piecewise, and for polynomial fits.
- ``central_difference``: the Richardson extrapolation of the central
  differences at h and 2h, ``(f(t-2h) - 8 f(t-h) + 8 f(t+h) - f(t+2h)) / 12h``,
  error ``h^4 |X^(k+4)| / 30`` plus rounding ``1.5 eps |X^(k-1)| / h`` (the
  evaluation's, :data:`EVALUATION_ULPS`, and its conditioning in t,
  :func:`time_conditioning`); with
  ``h = eps^(1/5) T`` both are near ``eps^(4/5)`` relative.  Used for any
  other trajectory.
- ``one_sided_difference``: the 5-point one-sided stencil on t, t +- h, ...,
  t +- 4h, kept inside one piece of a spline (whose higher derivatives jump
  at the knots), exact for the piece's polynomial up to rounding.

The time scale T of a sample is its own: ``1 / max_j (|X^(j)| / |X'|)^(1/(j-1))``
over the consumed derivatives j = 2 .. K, invariant to the units of length
and time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sympy

from unsteady_frames.core import vec
from unsteady_frames.core.trajectory import FloatArray, Trajectory

EPS = float(np.finfo(np.float64).eps)
COMPLEX_STEP = 1e-20
"""h / T of the complex step."""
CENTRAL_STEP = EPS ** (1 / 5)
"""h / T of the first-derivative stencils (balances h^4 truncation and eps / h rounding)."""
SECOND_DERIVATIVE_STEP = EPS ** (1 / 6)
"""h / T of the stencils of r, which also give the second derivative (eps / h^2 rounding)."""
EVALUATION_ULPS = 16.0
"""Assumed rounding of one evaluation of a trajectory, in units of eps times its magnitude."""
ROUGH_RTOL = 1e-3
"""Central differences at h and 2h further apart than this (relative) mean a kink there:
smooth functions give about (h / T)^2 = 5e-7."""
SPLINE_PIECE_FRACTION = 0.09
"""h of a one-sided stencil in a spline piece: its 5 h span at most 0.45 of the piece."""

Orientation = Callable[[FloatArray, FloatArray], FloatArray]
"""Times (M,) and R, R', R'' there (3, M, 3) to a frame Q (M, 3, 3), GS components."""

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


def time_scale(derivatives: FloatArray) -> FloatArray:
    """Each sample's own time scale, shape (N,); inf where it has none.

    ``1 / max_j (|X^(j)| / |X'|)^(1/(j-1))`` over j = 2 .. K: inf where X' is 0
    or every higher derivative is (see :func:`with_fallback`).

    Parameters
    ----------
    derivatives : ndarray, shape (K + 1, N, 3)
        X, X', ..., X^(K) (K >= 1).
    """
    speed = vec.norm(derivatives[1])
    safe_speed = np.where(speed > 0.0, speed, 1.0)
    rate = np.zeros(speed.shape)
    with np.errstate(over="ignore", divide="ignore"):
        for j in range(2, derivatives.shape[0]):
            rate = np.maximum(rate, (vec.norm(derivatives[j]) / safe_speed) ** (1.0 / (j - 1)))
        scale = 1.0 / rate
    return np.where((speed > 0.0) & (scale > 0.0), scale, np.inf)


def with_fallback(scale: FloatArray, dt: FloatArray) -> FloatArray:
    """``scale`` where it is finite, else the local grid step (else 1)."""
    fallback = np.where(dt > 0.0, dt, 1.0)
    return np.where(np.isfinite(scale), scale, fallback)


def _power_of_two(h: FloatArray) -> FloatArray:
    """Return the largest power of 2 not above h: t + j h is then exact for most t."""
    return np.exp2(np.floor(np.log2(h)))


# ----------------------------------------------------------------------------
# evaluation of a trajectory at complex times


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


def spline_knots(trajectory: Trajectory) -> FloatArray | None:
    """Return the distinct knots of a spline fit, sorted; None for anything else."""
    chains = getattr(trajectory, "_derivatives", None)
    if chains is None or not all(hasattr(chain[0], "spline") for chain in chains):
        return None
    return np.unique(np.concatenate([np.asarray(chain[0].spline.t) for chain in chains]))


# ----------------------------------------------------------------------------
# the references


def _finite_rows(values: np.ndarray) -> np.ndarray:
    """(K, N, 3) -> (N,): every entry of the sample finite."""
    return np.asarray(np.isfinite(values).all(axis=0).all(axis=1))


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
    valid = _finite_rows(derivatives)
    derivatives = np.where(valid[None, :, None], derivatives, 0.0)
    # Rounding only: Im X^(k-1)(t + ih) carries the relative error of one evaluation.
    bound = EVALUATION_ULPS * EPS * vec.norm(derivatives)
    return Reference("complex_step", derivatives, bound, valid, own_scale)


def time_conditioning(t: FloatArray, reach: FloatArray, rate: FloatArray) -> FloatArray:
    """Error of evaluating X near t that its conditioning in t allows: eps/2 |t| |X'|.

    An expression evaluated at a float time cannot be better than X moved by
    half an ulp of that time, |X'| eps/2 (|t| + reach): each rounding inside
    it is amplified the same way.  For a well-conditioned X near t = 0 this
    is below :data:`EVALUATION_ULPS` eps |X|; it dominates for cos(3 t) at
    t = 1e9 (fl(3 t) alone is off by 2.4e-7) or exp(exp(exp(t))) near t = 1.8
    (relative error about 4e-13, against 3.6e-15 assumed before, which made
    the MAV's acceleration stencil fail on a correct analysis).  Shapes
    broadcast: t, reach (N,), rate (..., N), per unit time.
    """
    return 0.5 * EPS * (np.abs(t) + reach) * rate


def _stencil_values(trajectory: Trajectory, times: FloatArray, order: int) -> FloatArray:
    """X .. X^(order) at the stencil times (J, N): shape (J, order + 1, N, 3)."""
    j, n = times.shape
    with np.errstate(all="ignore"):
        values = np.asarray(trajectory.derivatives(times.reshape(-1), order), dtype=np.float64)
    return np.moveaxis(values.reshape(order + 1, j, n, 3), 1, 0)


def _central(
    trajectory: Trajectory, t: FloatArray, order: int, scale: FloatArray, own_scale: FloatArray
) -> Reference:
    h = _power_of_two(CENTRAL_STEP * scale)
    offsets = np.array([-2.0, -1.0, 1.0, 2.0])
    values = _stencil_values(trajectory, t[None, :] + offsets[:, None] * h[None, :], order - 1)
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
    finite = _finite_rows(values.reshape(-1, t.shape[0], 3)) & _finite_rows(derivatives)
    valid = finite & ~rough
    derivatives = np.where(valid[None, :, None], derivatives, 0.0)
    bound = np.where(valid[None, :], rounding + truncation, 0.0)
    unsmooth = int((finite & rough).sum())
    return Reference("central_difference", derivatives, bound, valid, own_scale, unsmooth)


def _piece_step(t: FloatArray, h: FloatArray, knots: FloatArray) -> FloatArray:
    """Signed steps (N,) that keep t + j step, j <= 5, inside the spline piece of t.

    A spline is right-continuous at its knots: its piece at t is [k_i, k_i+1).
    The stencil goes forward from the first half of a piece (and outside the
    knots), backward from the second half, with h at most 0.09 of the piece.
    """
    index = np.clip(np.searchsorted(knots, t, side="right"), 1, max(knots.size - 1, 1))
    lo = knots[index - 1] if knots.size > 1 else t - 1.0
    hi = knots[index] if knots.size > 1 else t + 1.0
    inside = (t >= lo) & (t < hi)
    width = np.where(inside, hi - lo, np.inf)
    h = _power_of_two(np.minimum(h, SPLINE_PIECE_FRACTION * width))
    return np.where(inside & (hi - t < t - lo), -h, h)


_FORWARD = np.array([-25.0, 48.0, -36.0, 16.0, -3.0]) / 12.0
"""f'(t) h = sum_j c_j f(t + j h), j = 0 .. 4; exact for polynomials of degree 4."""


def _one_sided(
    trajectory: Trajectory,
    t: FloatArray,
    consumed: FloatArray,
    scale: FloatArray,
    knots: FloatArray,
    own_scale: FloatArray,
) -> Reference:
    order = consumed.shape[0] - 1
    step = _piece_step(t, CENTRAL_STEP * scale, knots)
    h = np.abs(step)
    offsets = np.arange(5.0)
    values = _stencil_values(trajectory, t[None, :] + offsets[:, None] * step[None, :], order - 1)
    with np.errstate(all="ignore"):
        derivatives = np.tensordot(_FORWARD, values, axes=1) / step[None, :, None]
        magnitude = np.maximum.reduce([vec.norm(v) for v in values])
        moved = time_conditioning(t, 4.0 * h, vec.norm(derivatives))
        rounding = (128.0 / 12.0) * (EVALUATION_ULPS * EPS * magnitude + moved) / h[None, :]
    valid = _finite_rows(values.reshape(-1, t.shape[0], 3)) & _finite_rows(derivatives)
    derivatives = np.where(valid[None, :, None], derivatives, 0.0)
    bound = np.where(valid[None, :], rounding, 0.0)
    return Reference("one_sided_difference", derivatives, bound, valid, own_scale)


# ----------------------------------------------------------------------------
# r(t +- h) for the MAV's v and a


def position_from_inputs(mothership: FloatArray, rbar: FloatArray) -> FloatArray:
    """R = R + T rbar_T + N rbar_N + B rbar_B from R, R', R'' and rbar.

    A third composition, sharing neither the transport theorem's nor the
    direct path's code.  Shapes: mothership (3, ..., 3), rbar (..., 3).
    """
    with np.errstate(all="ignore"):  # stencil times where a body is not finite: left out
        u, _ = vec.scaled(mothership[1])
        w, _ = vec.scaled(mothership[2])
        tangent = u / vec.norm(u)[..., None]
        c = vec.cross(u, w)
        binormal = c / vec.norm(c)[..., None]
        normal = vec.cross(binormal, tangent)
        return (
            mothership[0, ...]
            + rbar[..., 0:1] * tangent
            + rbar[..., 1:2] * normal
            + rbar[..., 2:3] * binormal
        )


@dataclass(frozen=True)
class MotionReference:
    """Central differences of r(t +- h), t +- 2h: v and a, shape (N, 3), with bounds (N,)."""

    velocity: FloatArray
    velocity_bound: FloatArray
    acceleration: FloatArray
    acceleration_bound: FloatArray
    valid: np.ndarray
    rough: np.ndarray | None = None
    """Where the stencil was finite but not smooth (left out of ``valid``)."""


def motion_reference(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    position: FloatArray,
    scale: FloatArray,
    *,
    orientation: Orientation | None = None,
    frame_knots: FloatArray | None = None,
) -> MotionReference:
    """V and a of the MAV from r evaluated at t +- h, t +- 2h.

    Where a body is a spline (whose higher derivatives jump at its knots),
    one-sided stencils on t, t +- h, ..., t +- 5h inside one piece instead.

    Parameters
    ----------
    mothership, mav_relative : Trajectory
    t : ndarray, shape (N,)
    position : ndarray, shape (N, 3)
        r(t) from :func:`position_from_inputs` on the consumed derivatives.
    scale : ndarray, shape (N,)
        Time scale of r at each sample; ``h = eps^(1/6) scale``.
    orientation : callable, optional
        The mothership's frame Q (M, 3, 3) at times (M,) given R, R', R'' there
        (3, M, 3); left out, the Frenet frame (:func:`position_from_inputs`).
    frame_knots : ndarray, optional
        Times where that frame is only piecewise smooth (an attitude spline's samples).
    """
    knots = [
        k
        for k in (spline_knots(mothership), spline_knots(mav_relative), frame_knots)
        if k is not None
    ]
    h = SECOND_DERIVATIVE_STEP * scale
    if knots:
        return _one_sided_motion(
            mothership, mav_relative, t, position, h, np.unique(np.concatenate(knots)), orientation
        )
    h = _power_of_two(h)
    offsets = np.array([-2.0, -1.0, 1.0, 2.0])
    m2, m1, p1, p2 = _positions(
        mothership, mav_relative, t[None, :] + offsets[:, None] * h[None, :], orientation
    )
    h1 = h[:, None]
    with np.errstate(all="ignore"):
        v3 = (p1 - m1) / (2.0 * h1)
        v5 = (4.0 * v3 - (p2 - m2) / (4.0 * h1)) / 3.0
        a3 = (p1 - 2.0 * position + m1) / h1**2
        a5 = (-p2 + 16.0 * p1 - 30.0 * position + 16.0 * m1 - m2) / (12.0 * h1**2)
        magnitude = np.maximum.reduce([vec.norm(v) for v in (m2, m1, position, p1, p2)])
        rounding = EVALUATION_ULPS * EPS * magnitude + time_conditioning(t, 2.0 * h, vec.norm(v5))
        velocity_bound = 1.5 * rounding / h + vec.norm(v5 - v3) * SECOND_DERIVATIVE_STEP**2
        acceleration_bound = (64.0 / 12.0) * rounding / h**2 + vec.norm(
            a5 - a3
        ) * SECOND_DERIVATIVE_STEP**2
        rough = (vec.norm(v5 - v3) > ROUGH_RTOL * vec.norm(v5) + 10.0 * rounding / h) | (
            vec.norm(a5 - a3) > ROUGH_RTOL * vec.norm(a5) + 100.0 * rounding / h**2
        )
    return _motion(np.stack([m2, m1, p1, p2]), v5, a5, velocity_bound, acceleration_bound, rough)


def _positions(
    mothership: Trajectory,
    mav_relative: Trajectory,
    times: FloatArray,
    orientation: Orientation | None = None,
) -> FloatArray:
    """Compose r at the stencil times (J, N), shape (J, N, 3), in the Frenet or the given frame."""
    ms = _stencil_values(mothership, times, 2)  # (J, 3, N, 3)
    rb = _stencil_values(mav_relative, times, 0)[:, 0]  # (J, N, 3)
    if orientation is None:
        return position_from_inputs(np.moveaxis(ms, 1, 0), rb)
    j, n = times.shape
    with np.errstate(all="ignore"):
        stack = np.moveaxis(ms, 1, 0).reshape(3, j * n, 3)
        finite = np.asarray(np.isfinite(stack).all(axis=(0, 2)), dtype=bool)
        q = orientation(times.reshape(-1), np.where(finite[None, :, None], stack, 0.0))
        r = stack[0] + vec.columns_times(q, rb.reshape(j * n, 3))
    return np.where(finite[:, None], r, np.nan).reshape(j, n, 3)


def _motion(
    values: FloatArray,
    velocity: FloatArray,
    acceleration: FloatArray,
    velocity_bound: FloatArray,
    acceleration_bound: FloatArray,
    rough: np.ndarray | None = None,
) -> MotionReference:
    stacked = np.concatenate([values, velocity[None], acceleration[None]])
    finite = np.asarray(np.isfinite(stacked).all(axis=0).all(axis=1))
    valid = finite if rough is None else finite & ~rough
    return MotionReference(
        velocity=np.where(valid[:, None], velocity, 0.0),
        velocity_bound=np.where(valid, velocity_bound, 0.0),
        acceleration=np.where(valid[:, None], acceleration, 0.0),
        acceleration_bound=np.where(valid, acceleration_bound, 0.0),
        valid=valid,
        rough=None if rough is None else finite & rough,
    )


_FORWARD_SECOND = np.array([45.0, -154.0, 214.0, -156.0, 61.0, -10.0]) / 12.0
"""f''(t) h^2 = sum_j c_j f(t + j h), j = 0 .. 5; error O(h^4)."""


def _one_sided_motion(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    position: FloatArray,
    h: FloatArray,
    knots: FloatArray,
    orientation: Orientation | None = None,
) -> MotionReference:
    step = _piece_step(t, h, knots)
    offsets = np.arange(1.0, 6.0)
    times = t[None, :] + offsets[:, None] * step[None, :]
    values = np.concatenate(
        [position[None], _positions(mothership, mav_relative, times, orientation)]
    )
    hh = np.abs(step)
    with np.errstate(all="ignore"):
        velocity = np.tensordot(_FORWARD, values[:5], axes=1) / step[:, None]
        acceleration = np.tensordot(_FORWARD_SECOND, values, axes=1) / (hh**2)[:, None]
        magnitude = np.maximum.reduce([vec.norm(v) for v in values])
        rounding = EVALUATION_ULPS * EPS * magnitude + time_conditioning(
            t, 5.0 * hh, vec.norm(velocity)
        )
        velocity_bound = (128.0 / 12.0) * rounding / hh
        acceleration_bound = (640.0 / 12.0) * rounding / hh**2
    return _motion(values[1:], velocity, acceleration, velocity_bound, acceleration_bound)
