"""The one interface every trajectory kind implements.

A trajectory is a smooth curve X(t) in R^3.  The core only ever asks it for
its derivatives on a grid of times, so expressions, fitted polynomials and
splines are interchangeable.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@runtime_checkable
class Trajectory(Protocol):
    """A curve in time that can be differentiated.

    Attributes
    ----------
    time_range : tuple of float, or None
        ``(t_min, t_max)`` where the trajectory is known (fitted data);
        ``None`` when it is defined for every t (expressions).
    """

    time_range: tuple[float, float] | None

    def derivatives(self, t: FloatArray, order: int) -> FloatArray:
        """Position and its time derivatives.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Times, in the trajectory's time unit.
        order : int
            Highest derivative wanted, 0 to 4.

        Returns
        -------
        ndarray, shape (order + 1, N, 3)
            ``out[k]`` is the k-th derivative d^k X / dt^k, in the
            trajectory's own components (GS for the mothership, Frenet T, N, B
            for the MAV relative position).
        """
        ...
