"""Checks of the arguments shared by the fits: degrees and numbers of samples."""

from __future__ import annotations

import operator
from typing import Any

from unsteady_frames.core.errors import DataError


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
