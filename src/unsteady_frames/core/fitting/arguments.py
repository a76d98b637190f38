"""Checks of the arguments shared by the fits: degrees, numbers of samples, the data's range."""

from __future__ import annotations

import operator
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

from unsteady_frames.core.errors import DataError
from unsteady_frames.core.samples import Samples, show_float

MAX_FIT_MAGNITUDE = 1e100
"""Largest time or position magnitude a fit takes (squares and sums of squares stay finite)."""

MIN_FIT_STEP = 1e-30
"""Smallest step between two times a fit takes (a spline's penalty goes as step^-(2m-1))."""

MIN_FIT_RESOLUTION = 1e-14
"""Smallest step between two times relative to their magnitude (about 45 rounding units)."""


def non_negative_int(value: Any, name: str) -> int:
    """``value`` as an int >= 0, or a DataError."""
    expected = f"expected {name} to be an integer >= 0"
    if isinstance(value, bool | float | str):
        raise DataError(f"{expected}, got {value!r}")
    try:
        number = operator.index(value)
    except TypeError:
        raise DataError(f"{expected}, got {value!r}") from None
    if number < 0:
        raise DataError(f"{expected}, got {number}")
    return number


def require_points(n: int, needed: int, what: str, component: int) -> None:
    """Raise a DataError naming the component (1-based) if n < needed samples."""
    if n < needed:
        raise DataError(
            f"component {component + 1} needs at least {needed} points for {what}, got {n}",
            component=component,
        )


def require_fit_range(samples: Samples) -> None:
    """Raise a DataError unless a fit can compute in doubles with these samples.

    A fit sums squares of the positions and divides by time steps (a
    spline's penalty by their 5th power): positions and times at most
    :data:`MAX_FIT_MAGNITUDE` in magnitude, steps at least :data:`MIN_FIT_STEP`
    and :data:`MIN_FIT_RESOLUTION` of the times' magnitude.  The error names
    the component (position) or says times; rescaling the units fixes it.
    """
    largest = np.max(np.abs(samples.position), axis=0)
    for j in np.flatnonzero(largest > MAX_FIT_MAGNITUDE):
        raise DataError(
            f"component {j + 1} has values up to {show_float(float(largest[j]))}; a fit takes "
            f"values up to {MAX_FIT_MAGNITUDE:g} in magnitude: rescale them (another length unit)",
            component=int(j),
        )
    t = samples.t
    reach = float(np.max(np.abs(t)))
    if reach > MAX_FIT_MAGNITUDE:
        raise DataError(
            f"times reach {show_float(reach)}; a fit takes times up to {MAX_FIT_MAGNITUDE:g} "
            "in magnitude: rescale them (another time unit or origin)"
        )
    step = float(np.min(np.diff(t)))
    if step < max(MIN_FIT_STEP, MIN_FIT_RESOLUTION * reach):
        raise DataError(
            f"two times are only {show_float(step)} apart (times reach {show_float(reach)}); a "
            f"fit needs steps of at least {MIN_FIT_STEP:g} and {MIN_FIT_RESOLUTION:g} of the "
            "times' magnitude: rescale them (another time unit or origin) or drop the duplicate"
        )


@contextmanager
def numeric_failure(component: int) -> Iterator[None]:
    """Turn an overflow or a failed decomposition in the fit of ``component`` into a DataError."""
    try:
        yield
    except (OverflowError, FloatingPointError, np.linalg.LinAlgError) as exc:
        raise DataError(
            f"component {component + 1} cannot be fitted in doubles ({exc}): rescale the data",
            component=component,
        ) from exc
