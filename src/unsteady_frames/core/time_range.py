"""The extrapolation rule: which times lie outside a trajectory's data time range.

A fitted trajectory knows its functions only between the first and the last
sample; outside that range it extrapolates.  The analysis flags those
samples (reason ``extrapolated``) and
:meth:`~unsteady_frames.core.fitting.trajectory.FittedTrajectory.extrapolated` reports them;
both use :func:`outside`, so they always agree.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

TIME_RANGE_RTOL = 1e-9
"""Relative slack of :func:`outside`, a fraction of the larger of the range's length and |t|."""

_SCALE_FLOOR = 1e-300
"""Smallest slack scale: a range [0, 0] still gets a positive (if tiny) slack."""


def outside(time_range: tuple[float, float] | None, t: ArrayLike) -> NDArray[np.bool_]:
    """Flag the times that lie outside a time range, beyond a rounding-level slack.

    The slack is ``TIME_RANGE_RTOL * max(t_max - t_min, |t_min|, |t_max|)``:
    relative to the range's length, and never smaller than 1e-9 of the
    times' own magnitude, so that a grid computed in floating point
    (``linspace`` ending at t_max) and a narrow range far from t = 0 (or a
    single sample, length 0) do not flag samples that only differ from the
    range's ends by rounding.  This is the rule the analysis applied to
    flag extrapolated samples; the fits' own ``extrapolated`` used the
    length alone (a slack at most as large), and now follows this one.

    Parameters
    ----------
    time_range : tuple of 2 float, or None
        (t_min, t_max), time; None for a trajectory defined at every time
        (an expression), which nothing lies outside.
    t : array_like of float, shape (N,)
        Times, in the same unit.

    Returns
    -------
    ndarray of bool, shape (N,)
        True where t < t_min - slack or t > t_max + slack.
    """
    times = np.asarray(t, dtype=np.float64)
    if time_range is None:
        return np.zeros(times.shape, dtype=bool)
    lo, hi = time_range
    slack = TIME_RANGE_RTOL * max(hi - lo, abs(lo), abs(hi), _SCALE_FLOOR)
    return np.asarray((times < lo - slack) | (times > hi + slack))
