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
  evaluation's, :data:`~.arithmetic.EVALUATION_ULPS`, and its conditioning in
  t, :func:`~.arithmetic.time_conditioning`); with ``h = eps^(1/5) T`` both
  are near ``eps^(4/5)`` relative.  Used for any other trajectory.
- ``one_sided_difference``: the 5-point one-sided stencil on t, t +- h, ...,
  t +- 4h, kept inside one piece of a spline (whose higher derivatives jump
  at the knots), exact for the piece's polynomial up to rounding.

The time scale T of a sample is its own: ``1 / max_j (|X^(j)| / |X'|)^(1/(j-1))``
over the consumed derivatives j = 2 .. K, invariant to the units of length
and time.

The package: :mod:`~unsteady_frames.core.stencils.arithmetic` (steps, time
scales, coefficients, spline pieces), :mod:`~unsteady_frames.core.stencils.derivatives`
(X' .. X^(K) of one body) and :mod:`~unsteady_frames.core.stencils.motion` (the
MAV's v and a from r near each sample).  Callers use the names below.
"""

from unsteady_frames.core.stencils.arithmetic import time_scale, with_fallback
from unsteady_frames.core.stencils.derivatives import Reference, derivative_reference
from unsteady_frames.core.stencils.motion import (
    MotionReference,
    motion_reference,
    position_from_inputs,
)

__all__ = [
    "MotionReference",
    "Reference",
    "derivative_reference",
    "motion_reference",
    "position_from_inputs",
    "time_scale",
    "with_fallback",
]
