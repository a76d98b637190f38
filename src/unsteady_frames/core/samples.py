"""Trajectory samples as arrays: the checked :class:`Samples` type and its rules.

``Samples`` holds times of shape (N,) and positions of shape (N, 3) (the
components of the data's frame: T, N, B for the MAV's rbar, GS x, y, z for
the mothership), in the data's own time and length units.  The checks are
the ones a columnar file passes (:mod:`unsteady_frames.core.columnar`):
shapes, at least 2 samples, finite values, times strictly increasing in the
given order.  Errors on arrays have ``line=None`` and name the entry, as in
``t[9]`` or ``position[4][1]`` (0-based, as in JSON arrays).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from unsteady_frames.core.errors import DataError
from unsteady_frames.core.trajectory import FloatArray

__all__ = ["MIN_ROWS", "Samples", "check_increasing", "show_float", "validate_samples"]

MIN_ROWS = 2
"""Fewest samples a trajectory can be made from."""


@dataclass(frozen=True, eq=False)
class Samples:
    """Validated trajectory samples.

    The invariants are checked on construction (see :func:`validate_samples`
    for the rules), and the arrays are stored as read-only float64 copies.
    Instances compare by identity (array fields have no single truth value).

    Attributes
    ----------
    t : ndarray, shape (N,)
        Times, strictly increasing, finite; N >= 2.  In the data's time unit.
    position : ndarray, shape (N, 3)
        Position components at those times, finite, in the data's length unit.
    header : tuple of str, or None
        The cells of the file's header row, when it had one.
    """

    t: FloatArray
    position: FloatArray
    header: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        """Check the samples (finite, times increasing) and store them as float64 arrays."""
        t, position = _as_arrays(self.t, self.position)
        _check_finite(t, position)
        check_increasing(
            t,
            lambda i: f"t[{i}] = {show_float(t[i])}",
            lambda i: None,
            entry_of=lambda i: f"t[{i}]",
        )
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "position", position)

    @property
    def n(self) -> int:
        """Number of samples N."""
        return int(self.t.shape[0])


def validate_samples(
    t: Any, position: Any, *, max_rows: int = 200_000, header: tuple[str, ...] | None = None
) -> Samples:
    """Check samples given as arrays (JSON lists) and wrap them.

    Parameters
    ----------
    t : array_like, shape (N,)
        Times, in the data's time unit.
    position : array_like, shape (N, 3)
        Position components at those times, in the data's length unit.
    max_rows : int
        Largest accepted N.
    header : tuple of str, optional
        Column names to carry along.

    Returns
    -------
    Samples

    Raises
    ------
    DataError
        With ``line=None`` and a message naming the entry (0-based, as in the
        JSON arrays): wrong shapes, fewer than 2 or more than ``max_rows``
        samples, non-finite values (``"position[4][1] is nan; expected a finite
        number"``), times not strictly increasing ("t[9] = 1.5 is not after
        t[8] = 1.5").
    """
    t_arr, pos_arr = _as_arrays(t, position)
    if t_arr.shape[0] > max_rows:
        raise DataError(f"expected at most {max_rows} samples, got {t_arr.shape[0]}")
    return Samples(t_arr, pos_arr, header)


def _as_arrays(t: Any, position: Any) -> tuple[FloatArray, FloatArray]:
    """Read-only float64 copies with shapes (N,) and (N, 3), N >= 2."""
    try:
        t_arr = np.array(t, dtype=np.float64)
        pos_arr = np.array(position, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DataError(f"expected arrays of numbers for t and position ({exc})") from None
    if t_arr.ndim != 1:
        raise DataError(f"expected t of shape (N,), got shape {t_arr.shape}")
    if pos_arr.ndim != 2 or pos_arr.shape[1] != 3:
        raise DataError(f"expected position of shape (N, 3), got shape {pos_arr.shape}")
    if pos_arr.shape[0] != t_arr.shape[0]:
        raise DataError(
            f"expected as many positions as times, got {pos_arr.shape[0]} and {t_arr.shape[0]}"
        )
    if t_arr.shape[0] < MIN_ROWS:
        raise DataError(f"expected at least {MIN_ROWS} samples, got {t_arr.shape[0]}")
    t_arr.flags.writeable = False
    pos_arr.flags.writeable = False
    return t_arr, pos_arr


def _check_finite(t: FloatArray, position: FloatArray) -> None:
    """Name the first non-finite entry, times first."""
    bad_t = np.flatnonzero(~np.isfinite(t))
    if bad_t.size:
        i = int(bad_t[0])
        raise DataError(f"t[{i}] is {show_float(t[i])}; expected a finite number", entry=f"t[{i}]")
    bad = np.argwhere(~np.isfinite(position))
    if bad.size:
        i, j = (int(k) for k in bad[0])
        raise DataError(
            f"position[{i}][{j}] is {show_float(position[i, j])}; expected a finite number",
            entry=f"position[{i}][{j}]",
        )


def check_increasing(
    t: FloatArray,
    describe: Callable[[int], str],
    line_of: Callable[[int], int | None],
    previous: Callable[[int], str] | None = None,
    entry_of: Callable[[int], str | None] = lambda i: None,
) -> None:
    """Raise at the first sample whose time is not after the one before it.

    ``describe(i)`` names sample i in the message, ``previous(i)`` names the
    one it is compared with (default: ``describe``), ``line_of(i)`` gives the
    DataError's line (or None).
    """
    bad = np.flatnonzero(t[1:] <= t[:-1])  # no subtraction: -1e308 to 1e308 does not overflow
    if not bad.size:
        return
    i = int(bad[0]) + 1
    before = (previous or describe)(i - 1)
    kind = "a duplicate time" if t[i] == t[i - 1] else "times decrease"
    line = line_of(i)
    raise DataError(
        f"{describe(i)} is not after {before} ({kind}); times must be strictly increasing",
        line=line,
        column=None if line is None else 1,
        entry=entry_of(i),
    )


def show_float(value: float) -> str:
    """Return the shortest round-trip form of a float: 1.5, 0.1, nan, inf."""
    return repr(float(value))
