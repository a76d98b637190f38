"""The time rules every log series obeys: duplicates dropped and counted, no going back, gaps named.

A log's records come in time order, but loggers repeat a timestamp when two records share one
clock tick.  The rules, applied to the whole series before the time window:

- a record whose time equals the previous record's is dropped (the first is kept) and counted;
- a time smaller than the previous one is an error naming the record index and the topic;
- a step longer than :data:`~unsteady_frames.core.logs.model.GAP_MEDIAN_STEPS` median steps is a
  gap, returned as an interval (start, stop) in s, never bridged silently.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from unsteady_frames.core.logs.errors import LogError
from unsteady_frames.core.logs.model import GAP_MEDIAN_STEPS


@dataclass(frozen=True, eq=False)
class Timeline:
    """Which records to keep and what the times say.

    Attributes
    ----------
    keep : ndarray of bool, shape (n,)
        False for the records dropped as exact duplicates of the previous record's time.
    duplicates : int
        How many were dropped.
    gaps : ndarray, shape (g, 2)
        Start and stop (s) of each step longer than the gap threshold.
    """

    keep: NDArray[np.bool_]
    duplicates: int
    gaps: NDArray[np.float64]


def check_times(t: NDArray[np.float64], *, part: str, topic: str) -> Timeline:
    """Apply the time rules to one series' times.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Record times in s, in record order.
    part, topic : str
        The file part and topic, named in the error.

    Returns
    -------
    Timeline
        The records to keep, the duplicate count and the gaps.

    Raises
    ------
    LogError
        A time is not finite, or goes backwards (the first such record is named).
    """
    if not np.all(np.isfinite(t)):
        record = int(np.flatnonzero(~np.isfinite(t))[0])
        raise LogError("time is not finite", part=part, topic=topic, record=record)
    steps = np.diff(t)
    backwards = np.flatnonzero(steps < 0)
    if backwards.size:
        record = int(backwards[0]) + 1
        raise LogError(
            f"time goes backwards, from {float(t[record - 1])!r} s to {float(t[record])!r} s",
            part=part,
            topic=topic,
            record=record,
            expected="times in increasing order",
        )
    keep = np.concatenate(([True], steps > 0))
    kept = t[keep]
    kept_steps = np.diff(kept)
    if kept_steps.size == 0:
        gaps = np.empty((0, 2))
    else:
        long = np.flatnonzero(kept_steps > GAP_MEDIAN_STEPS * np.median(kept_steps))
        gaps = np.column_stack((kept[long], kept[long + 1]))
    return Timeline(keep=keep, duplicates=int(np.count_nonzero(~keep)), gaps=gaps)


def window_mask(
    t: NDArray[np.float64], start: float | None, stop: float | None
) -> NDArray[np.bool_]:
    """Return the records inside ``[start, stop]`` (an end that is ``None`` is open)."""
    inside = np.ones(t.shape, dtype=bool)
    if start is not None:
        inside &= t >= start
    if stop is not None:
        inside &= t <= stop
    return inside
