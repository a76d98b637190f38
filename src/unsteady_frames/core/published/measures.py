"""How far one of the report's variants is off: discrepancies, and Fig. 5's motion.

A :class:`Discrepancy` is ``max_n |x_n - y_n| / max_n |truth_n|`` (Euclidean
norms per sample, GS components) over the samples where the truth and the
variant are both defined, with the time and index of the peak.
:class:`PublishedMotion` is the speed, a_T and a_N of one approach, shape (N,)
each.  Everything measured here is a reproduction of the report's errors,
made on purpose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import degeneracy, vec
from unsteady_frames.core.trajectory import FloatArray


@dataclass(frozen=True)
class Discrepancy:
    """Largest difference of two vector series, relative to the truth's largest norm.

    Attributes
    ----------
    max_rel : float or None
        ``max |x - y| / max |truth|`` over the compared samples; None when no
        sample was compared or the truth is 0 there.
    max_abs : float or None
        ``max |x - y|``, in the quantity's units.
    at_time : float or None
        Time of the peak (on the variant's grid).
    at_index : int or None
        0-based sample index of the peak.
    """

    max_rel: float | None
    max_abs: float | None
    at_time: float | None
    at_index: int | None


@dataclass(frozen=True)
class QuantityDiscrepancies:
    """One quantity (v or a) of one variant: its two approaches, and each against the truth."""

    approaches: Discrepancy
    transport_vs_truth: Discrepancy
    direct_vs_truth: Discrepancy


@dataclass(frozen=True)
class PublishedMotion:
    """Speed, a_T and a_N from one of the report's approaches, shape (N,) each.

    Masked where the variant is undefined; a_T and a_N also where the speed is 0.
    """

    speed: np.ma.MaskedArray
    tangential_acceleration: np.ma.MaskedArray
    normal_acceleration: np.ma.MaskedArray


def discrepancy(
    time: FloatArray, value: FloatArray, other: FloatArray, truth: FloatArray, valid: np.ndarray
) -> Discrepancy:
    """Return the peak of ``|value - other|`` over ``valid`` samples, relative to ``max |truth|``.

    Measures how far a reproduction of the report's errors (made on purpose) is off.
    """
    if not valid.any():
        return Discrepancy(None, None, None, None)
    index = np.arange(valid.size) if valid.all() else np.flatnonzero(valid)
    delta = vec.norm(vec.select(value, valid) - vec.select(other, valid))
    peak = int(np.argmax(delta))
    scale = float(vec.norm(vec.select(truth, valid)).max())
    max_abs = float(delta[peak])
    return Discrepancy(
        max_rel=max_abs / scale if scale > 0.0 else None,
        max_abs=max_abs,
        at_time=float(time[index[peak]]),
        at_index=int(index[peak]),
    )


def quantity_discrepancies(
    time: FloatArray,
    transport: FloatArray,
    direct: FloatArray,
    truth: FloatArray,
    valid: np.ndarray,
) -> QuantityDiscrepancies:
    """Compare a variant's approaches with each other and the truth (its errors in on purpose)."""
    return QuantityDiscrepancies(
        approaches=discrepancy(time, transport, direct, truth, valid),
        transport_vs_truth=discrepancy(time, transport, truth, truth, valid),
        direct_vs_truth=discrepancy(time, direct, truth, truth, valid),
    )


def published_motion(
    velocity: FloatArray, acceleration: FloatArray, valid: np.ndarray, time: FloatArray
) -> PublishedMotion:
    """Return Fig. 5's speed, a_T, a_N of one of the report's approaches (errors in on purpose)."""
    speed = vec.norm(velocity)
    change = vec.norm(acceleration) * degeneracy.local_step(time)  # the speed's change in a step
    moving = valid & ~degeneracy.zero_speed(speed, change)
    safe = np.where(moving, speed, 1.0)
    return PublishedMotion(
        speed=np.ma.MaskedArray(np.where(valid, speed, 0.0), mask=~valid),
        tangential_acceleration=np.ma.MaskedArray(
            np.where(moving, vec.dot(velocity, acceleration) / safe, 0.0), mask=~moving
        ),
        normal_acceleration=np.ma.MaskedArray(
            np.where(moving, vec.norm(vec.cross(velocity, acceleration)) / safe, 0.0),
            mask=~moving,
        ),
    )
