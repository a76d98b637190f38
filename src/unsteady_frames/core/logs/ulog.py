"""PX4 ULog logs, read with pyulog: only the candidate topics of the quantity are parsed.

Times are the topic's ``timestamp``, microseconds since boot.  PX4's frames are NED (ground) and
FRD (body); ``vehicle_attitude.q`` is scalar first and rotates FRD components into NED ones.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pyulog import ULog

from unsteady_frames.core.logs.choices import Choice, px4_series, resolve
from unsteady_frames.core.logs.errors import LogError
from unsteady_frames.core.logs.model import Quantity, RawSeries, Source

_XYZ = ("x", "y", "z")
_DEG7 = 1e-7
DEFAULTS: dict[Quantity, tuple[Choice, ...]] = {
    "attitude": (Choice("vehicle_attitude", ("q[0]", "q[1]", "q[2]", "q[3]"), "quaternion"),),
    "position": (
        Choice("vehicle_local_position", _XYZ, "vector"),
        Choice("vehicle_global_position", ("lat", "lon", "alt"), "geodetic"),
        Choice(
            "vehicle_gps_position",
            ("latitude_deg", "longitude_deg", "altitude_ellipsoid_m"),
            "geodetic",
        ),
        Choice(
            "vehicle_gps_position",
            ("lat", "lon", "alt_ellipsoid"),
            "geodetic",
            (_DEG7,) * 2 + (1e-3,),
        ),
    ),
    "angular_velocity": (
        Choice("vehicle_angular_velocity", ("xyz[0]", "xyz[1]", "xyz[2]"), "vector"),
        Choice("sensor_combined", ("gyro_rad[0]", "gyro_rad[1]", "gyro_rad[2]"), "vector"),
    ),
    "acceleration": (
        Choice(
            "sensor_combined",
            ("accelerometer_m_s2[0]", "accelerometer_m_s2[1]", "accelerometer_m_s2[2]"),
            "vector",
        ),
    ),
}
"""The topics and fields read by default, preferred first."""

_REFERENCE = ("ref_lat", "ref_lon", "ref_alt")
CORRUPTION_WARNING = "the ULog has corrupt records, which pyulog skipped"


def read_ulog(path: Path, quantity: Quantity, source: Source, *, part: str) -> RawSeries:
    """Read ``quantity`` from the PX4 ULog at ``path``, parsing only the candidate topics.

    ``source.topic`` is a ULog topic and ``source.instance`` its ``multi_id``; ``part`` names the
    file in errors.  Times are in s since boot, values in NED and FRD.
    """
    topics = sorted({choice.topic for choice in DEFAULTS[quantity]})
    if source.topic is not None:
        topics.append(source.topic)
    log = ULog(str(path), message_name_filter_list=topics)
    instance = source.instance or 0
    datasets = {data.name: data for data in log.data_list if data.multi_id == instance}
    tables = {name: list(data.data) for name, data in datasets.items()}
    if source.topic is not None and source.topic not in tables:
        logged = {data.name for data in log.data_list}
        what = f"no instance {instance} of this topic" if source.topic in logged else None
        raise LogError(
            what or "no such topic in the log",
            part=part,
            topic=source.topic,
            available=logged if what else log.message_formats,
        )
    choice = resolve(quantity, DEFAULTS[quantity], source, tables, part=part)
    data = datasets[choice.topic].data
    columns = np.column_stack([np.asarray(data[name], dtype=np.float64) for name in choice.fields])
    origin = _reference(data) if choice.topic == "vehicle_local_position" else None
    return px4_series(
        choice,
        np.asarray(data["timestamp"], dtype=np.float64) * 1e-6,
        columns,
        instance,
        origin=origin,
        warnings=(CORRUPTION_WARNING,) if log.file_corruption else (),
    )


def _reference(data: Mapping[str, NDArray[Any]]) -> tuple[float, float, float] | None:
    """Return the local frame's reference (lat deg, lon deg, alt m) where PX4 says it is valid."""
    if not set(_REFERENCE) <= set(data) or ("xy_global" in data and not data["xy_global"][0]):
        return None
    latitude, longitude, altitude = (float(data[name][0]) for name in _REFERENCE)
    finite = all(map(math.isfinite, (latitude, longitude, altitude)))
    return (latitude, longitude, altitude) if finite else None
