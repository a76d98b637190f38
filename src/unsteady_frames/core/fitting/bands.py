"""The 1-sigma bands of a fitted body's own derivatives, and warnings where they are wide.

A fit's derivatives at a sample are linear in its coefficients, so their
covariance (:meth:`~unsteady_frames.core.fitting.trajectory.FittedTrajectory.derivative_covariance`,
(N, 3, K + 1, K + 1)) gives each derivative's 1-sigma directly, per
component, in the data's units (L, L/T, ...).  What the bands of the
analysis's outputs are is :mod:`unsteady_frames.core.uncertainty`'s.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.trajectory import FloatArray

BAND_WARNING_RATIO = 0.1
"""A derivative's band counts as wide when its 1-sigma exceeds this fraction of its magnitude."""

BAND_WARNING_FRACTION = 0.1
"""Warn when the band is wide on more than this fraction of the grid."""

BAND_WARNING_SAMPLES = 4096
"""The band warnings look at most this many (evenly spaced) samples of the grid."""

_DERIVATIVE_NAMES = {1: "velocity", 2: "acceleration", 3: "3rd derivative", 4: "4th derivative"}


def derivative_bands(fitted: Any, t: FloatArray, order: int) -> FloatArray:
    """1-sigma of a fitted body's derivatives, shape (order + 1, N, 3), from its covariance."""
    covariance = fitted.derivative_covariance(t, order)  # (N, 3, K + 1, K + 1)
    diagonal = np.diagonal(covariance, axis1=2, axis2=3)  # (N, 3, K + 1)
    return np.asarray(np.sqrt(np.clip(np.moveaxis(diagonal, 2, 0), 0.0, None)))


def band_warnings(fitted: Any, t: FloatArray, body: str, order: int) -> list[str]:
    """Warn where a fitted body's derivative is uncertain by more than 10 % over the grid.

    For each derivative k = 1 .. order: the 1-sigma vector's norm against
    the derivative's norm at (at most ``BAND_WARNING_SAMPLES``) samples of
    the grid ``t``; a warning when it exceeds ``BAND_WARNING_RATIO`` at more
    than ``BAND_WARNING_FRACTION`` of them, naming the body, the derivative
    and the time where the ratio is worst.
    """
    if not getattr(fitted, "covariance_known", True):
        return []
    t = np.asarray(t, dtype=np.float64)
    index = np.unique(np.linspace(0, t.size - 1, min(t.size, BAND_WARNING_SAMPLES)).round())
    ts = t[index.astype(int)]
    bands = derivative_bands(fitted, ts, order)
    values = fitted.derivatives(ts, order)
    messages = []
    for k in range(1, order + 1):
        band = vec.norm(bands[k])
        magnitude = vec.norm(values[k])
        wide = band > BAND_WARNING_RATIO * magnitude
        if not wide.mean() > BAND_WARNING_FRACTION:
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(magnitude > 0, band / magnitude, np.inf)
        worst = int(np.argmax(ratio))
        times = "" if math.isinf(ratio[worst]) else f" ({ratio[worst]:.2g} times its magnitude)"
        name = _DERIVATIVE_NAMES.get(k, f"{k}th derivative")
        messages.append(
            f"{body}: the 1-sigma band of the fitted {name}"
            f" exceeds {BAND_WARNING_RATIO:.0%} of its magnitude at {wide.mean():.0%} of the "
            f"samples, worst at t={ts[worst]:.6g}{times}; what is built from it is as uncertain"
        )
    return messages
