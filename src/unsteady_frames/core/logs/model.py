"""What the log readers take (:class:`Source`) and give back (:class:`LogSeries`).

Every series is named with its conventions: the time in seconds of the log's own clock, the ground
axes (``NED`` or ``ENU``), the body axes (``FRD`` or ``FLU``), the quaternion order (always
``wxyz``, scalar first, rotating body components into ground components) and the unit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Quantity = Literal["attitude", "position", "angular_velocity", "acceleration"]
"""What is read: a body-to-ground quaternion, a position, gyro rates or accelerometer readings."""

QUANTITIES: tuple[Quantity, ...] = ("attitude", "position", "angular_velocity", "acceleration")

GroundAxes = Literal["NED", "ENU"]
BodyAxes = Literal["FRD", "FLU"]

QUATERNION_ORDER = "wxyz"
"""The order of every quaternion a reader returns: scalar first."""

UNITS: dict[Quantity, str] = {
    "attitude": "1",
    "position": "m",
    "angular_velocity": "rad/s",
    "acceleration": "m/s^2",
}
"""The unit of each quantity's values (a quaternion is dimensionless)."""

WIDTHS: dict[Quantity, int] = {
    "attitude": 4,
    "position": 3,
    "angular_velocity": 3,
    "acceleration": 3,
}
"""Columns of each quantity's values."""

GAP_MEDIAN_STEPS = 5.0
"""A step longer than this many median steps is a gap, reported and never bridged."""


@dataclass(frozen=True)
class Source:
    """Which part of a log to read; every field left ``None`` takes the format's default.

    Parameters
    ----------
    topic : str or None
        ULog topic, DataFlash or MAVLink message name, or ROS topic.
    instance : int or None
        Instance of a multi-instance topic (ULog multi_id, DataFlash instance column, MAVLink
        system id); ``None`` is instance 0 (MAVLink: the first system that sends the message).
    fields : tuple of str or None
        Field names of the values, in order: three for a vector (x, y, z or latitude, longitude,
        altitude), four for a quaternion (w, x, y, z), three for Euler angles (roll, pitch, yaw).
        Not for ROS topics, whose message types fix the fields.
    child_frame : str or None
        The ``child_frame_id`` of a ``tf2_msgs/TFMessage`` topic.
    start, stop : float or None
        Time window in log seconds, both ends included.
    origin : tuple of float or None
        Latitude (deg), longitude (deg), ellipsoidal altitude (m) of the local tangent plane for
        geodetic positions; ``None`` is the first sample.
    """

    topic: str | None = None
    instance: int | None = None
    fields: tuple[str, ...] | None = None
    child_frame: str | None = None
    start: float | None = None
    stop: float | None = None
    origin: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        """Check the selection's values before any file is opened."""
        if self.topic is not None and not self.topic.strip():
            raise ValueError("source.topic must not be empty")
        if self.instance is not None and not 0 <= self.instance <= 255:
            raise ValueError(f"source.instance must be 0 to 255, got {self.instance}")
        if self.fields is not None:
            if len(self.fields) not in (3, 4) or not all(name.strip() for name in self.fields):
                raise ValueError(f"source.fields must name 3 or 4 fields, got {list(self.fields)}")
            if len(set(self.fields)) != len(self.fields):
                raise ValueError(f"source.fields must not repeat a name, got {list(self.fields)}")
        for name in ("start", "stop"):
            value = getattr(self, name)
            if value is not None and not math.isfinite(value):
                raise ValueError(f"source.{name} must be finite, got {value}")
        if self.start is not None and self.stop is not None and not self.start < self.stop:
            raise ValueError(
                f"source.start ({self.start}) must be before source.stop ({self.stop})"
            )
        if self.origin is not None:
            latitude, longitude, altitude = self.origin
            if not (-90.0 <= latitude <= 90.0 and -180.0 <= longitude <= 180.0):
                raise ValueError(f"source.origin latitude or longitude out of range: {self.origin}")
            if not math.isfinite(altitude):
                raise ValueError(f"source.origin altitude must be finite, got {altitude}")


@dataclass(frozen=True, eq=False)
class LogSeries:
    """One series read from a log, with its conventions named.

    Attributes
    ----------
    quantity : Quantity
        What the values are.
    format : str
        The log format recognised from the content (``"ulog"``, ``"dataflash"``, ``"tlog"``,
        ``"rosbag1"``, ``"rosbag2"``).
    t : ndarray, shape (n,)
        Strictly increasing time in s of the log's clock (since boot, or ROS time).
    values : ndarray, shape (n, 3) or (n, 4)
        Positions in m (ground axes), quaternions ``wxyz`` rotating body components into ground
        components, angular velocity in rad/s or specific force in m/s^2 (body axes).
    ground_axes, body_axes : str
        ``NED`` or ``ENU``; ``FRD`` or ``FLU``.
    unit : str
        Unit of ``values`` (``"m"``, ``"1"``, ``"rad/s"``, ``"m/s^2"``); time is always s.
    topic : str
        The topic or message read.
    instance : int or None
        Its instance (MAVLink: system id), ``None`` where the format has none.
    fields : tuple of str
        The fields the values came from, in order.
    origin : tuple of float or None
        Latitude (deg), longitude (deg), altitude (m) of the local tangent plane, for positions
        that came from geodetic coordinates or carry a reference (PX4 ``ref_lat``); else ``None``.
    duplicates_dropped : int
        Records dropped because their time equalled the previous record's.
    gaps : ndarray, shape (g, 2)
        Start and stop time (s) of each step longer than ``GAP_MEDIAN_STEPS`` median steps.
    warnings : tuple of str
        Sentences for the caller to pass on (duplicates dropped, gaps, Euler conversion).
    """

    quantity: Quantity
    format: str
    t: NDArray[np.float64]
    values: NDArray[np.float64]
    ground_axes: GroundAxes
    body_axes: BodyAxes
    unit: str
    topic: str
    instance: int | None
    fields: tuple[str, ...]
    origin: tuple[float, float, float] | None = None
    duplicates_dropped: int = 0
    gaps: NDArray[np.float64] = field(default_factory=lambda: np.empty((0, 2)))
    warnings: tuple[str, ...] = ()

    @property
    def quaternion_order(self) -> str | None:
        """Return ``"wxyz"`` for attitude, ``None`` for vectors."""
        return QUATERNION_ORDER if self.quantity == "attitude" else None


@dataclass(frozen=True, eq=False)
class RawSeries:
    """A series as one format's reader extracts it, before the time rules and the window.

    ``t`` is in s of the log's clock, in record order; ``values`` are already in the units and
    conventions named, except geodetic positions (``geodetic`` true: latitude and longitude in
    degrees, altitude in m), which :func:`~unsteady_frames.core.logs.geodetic.to_local` converts.
    """

    t: NDArray[np.float64]
    values: NDArray[np.float64]
    topic: str
    instance: int | None
    fields: tuple[str, ...]
    ground_axes: GroundAxes
    body_axes: BodyAxes
    geodetic: bool = False
    origin: tuple[float, float, float] | None = None
    warnings: tuple[str, ...] = ()
