"""The one numba decorator of the kernels: nopython, cached on disk, typed for mypy."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

from numba import njit

F = TypeVar("F", bound=Callable[..., Any])


def jit(function: F) -> F:
    """Compile ``function`` lazily with ``numba.njit(cache=True)``, keeping its signature."""
    return cast(F, njit(cache=True, nogil=True, error_model="numpy")(function))
