"""Geodetic positions (WGS-84 latitude, longitude, altitude) to a local tangent plane, with pyproj.

PROJ's ``cart`` step takes the geodetic coordinates to Earth-centred Cartesian ones, and its
``topocentric`` step to East, North, Up at the origin; North, East, Down is that reordered and
negated.  The origin is the caller's, else the first sample.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from pyproj import Transformer

from unsteady_frames.core.logs.model import GroundAxes


def to_local(
    geodetic: NDArray[np.float64],
    axes: GroundAxes,
    origin: tuple[float, float, float] | None = None,
) -> tuple[NDArray[np.float64], tuple[float, float, float]]:
    """Convert geodetic positions to local tangent-plane coordinates.

    Parameters
    ----------
    geodetic : ndarray, shape (n, 3)
        Latitude (deg), longitude (deg), ellipsoidal altitude (m), WGS-84.
    axes : {"NED", "ENU"}
        The axes of the result.
    origin : tuple of float or None
        Latitude (deg), longitude (deg), altitude (m) of the plane's origin; ``None`` is the
        first sample.

    Returns
    -------
    local : ndarray, shape (n, 3)
        Positions in m, components along ``axes``.
    origin : tuple of float
        The origin used.
    """
    chosen = geodetic[0] if origin is None else origin
    latitude, longitude, altitude = (float(chosen[0]), float(chosen[1]), float(chosen[2]))
    pipeline = (
        "+proj=pipeline +step +proj=cart +ellps=WGS84 "
        f"+step +proj=topocentric +ellps=WGS84 +lat_0={latitude!r} +lon_0={longitude!r} "
        f"+h_0={altitude!r}"
    )
    transformer = Transformer.from_pipeline(pipeline)
    east, north, up = transformer.transform(geodetic[:, 1], geodetic[:, 0], geodetic[:, 2])
    enu = np.column_stack((east, north, up)).astype(np.float64)
    local = enu if axes == "ENU" else enu[:, [1, 0, 2]] * np.array([1.0, 1.0, -1.0])
    return local, (latitude, longitude, altitude)
