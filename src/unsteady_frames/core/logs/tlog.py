"""MAVLink telemetry logs (``.tlog``), read with pymavlink's ``mavlink_connection``.

A telemetry log is each received MAVLink message after the 8-byte time at which the ground station
received it.  The readers use the vehicle's own clock inside the message instead (``time_boot_ms``
or ``time_usec``, since boot), so that the times are the ones the vehicle measured at.  The frames
are NED and FRD; ``ATTITUDE_QUATERNION`` is ``q1`` (scalar) to ``q4`` and ``ATTITUDE`` holds 3-2-1
angles in rad.  ``RAW_IMU`` and ``SCALED_IMU`` carry mrad/s and milli-g (ArduPilot's scaling);
``GLOBAL_POSITION_INT`` 1e-7 degrees and mm.  A log can hold several vehicles: the instance is the
MAVLink system id, by default that of the first chosen message.
"""

from __future__ import annotations

from operator import attrgetter
from pathlib import Path

import numpy as np
from pymavlink import mavutil

from unsteady_frames.core.logs.choices import Choice, px4_series, resolve
from unsteady_frames.core.logs.columns import stream_table
from unsteady_frames.core.logs.errors import LogError
from unsteady_frames.core.logs.model import Quantity, RawSeries, Source

_MILLI = (1e-3,) * 3
_MILLI_G = (9.80665e-3,) * 3
_GYRO = ("xgyro", "ygyro", "zgyro")
_ACC = ("xacc", "yacc", "zacc")
DEFAULTS: dict[Quantity, tuple[Choice, ...]] = {
    "attitude": (
        Choice("ATTITUDE_QUATERNION", ("q1", "q2", "q3", "q4"), "quaternion"),
        Choice("ATTITUDE", ("roll", "pitch", "yaw"), "euler"),
    ),
    "position": (
        Choice("LOCAL_POSITION_NED", ("x", "y", "z"), "vector"),
        Choice("GLOBAL_POSITION_INT", ("lat", "lon", "alt"), "geodetic", (1e-7, 1e-7, 1e-3)),
    ),
    "angular_velocity": (
        Choice("HIGHRES_IMU", _GYRO, "vector"),
        Choice("RAW_IMU", _GYRO, "vector", _MILLI),
        Choice("SCALED_IMU", _GYRO, "vector", _MILLI),
    ),
    "acceleration": (
        Choice("HIGHRES_IMU", _ACC, "vector"),
        Choice("RAW_IMU", _ACC, "vector", _MILLI_G),
        Choice("SCALED_IMU", _ACC, "vector", _MILLI_G),
    ),
}
"""The messages and fields read by default, preferred first."""

CLOCKS = (("time_usec", 1e-6), ("time_boot_ms", 1e-3))
"""The vehicle-clock field of a message and its unit in s, preferred first."""


def read_tlog(path: Path, quantity: Quantity, source: Source, *, part: str) -> RawSeries:
    """Read ``quantity`` from the MAVLink telemetry log at ``path`` (a name ending in ``.tlog``).

    ``source.topic`` is a message name and ``source.instance`` the sending system's id; ``part``
    names the file in errors.  Times are in s of the vehicle's clock, values in NED and FRD.
    """
    wanted = {choice.topic for choice in DEFAULTS[quantity]}
    if source.topic is not None:
        wanted.add(source.topic)
    log = mavutil.mavlink_connection(str(path), robust_parsing=True)
    try:
        tables = {
            record.get_type(): list(record.get_fieldnames())
            for record in iter(lambda: log.recv_match(type=sorted(wanted)), None)
        }
        if source.topic is not None and source.topic not in tables:
            log.rewind()
            seen = {record.get_type() for record in iter(log.recv_msg, None)} - {"BAD_DATA"}
            raise LogError(
                "no such message in the log", part=part, topic=source.topic, available=seen
            )
        choice = resolve(quantity, DEFAULTS[quantity], source, tables, part=part)
        clock, unit = _clock(choice.topic, tables[choice.topic], part)
        fields = attrgetter(clock, *choice.fields)
        log.rewind()
        table = stream_table(
            iter(lambda: log.recv_match(type=choice.topic), None),
            lambda record: (record.get_srcSystem(), *fields(record)),
            len(choice.fields) + 2,
        )
    finally:
        log.close()
    systems = table[:, 0]
    instance = int(systems[0]) if source.instance is None else source.instance
    mine = systems == instance
    if not np.any(mine):
        raise LogError(
            f"no {choice.topic} from system {instance}",
            part=part,
            topic=choice.topic,
            available=(f"system {system:.0f}" for system in np.unique(systems)),
        )
    return px4_series(choice, table[mine, 1] * unit, table[mine, 2:], instance)


def _clock(topic: str, fields: list[str], part: str) -> tuple[str, float]:
    """Return the message's vehicle-clock field and its unit in s."""
    clocks = [(name, unit) for name, unit in CLOCKS if name in fields]
    if not clocks:
        raise LogError(
            "the message has no vehicle clock",
            part=part,
            topic=topic,
            expected=" or ".join(name for name, _ in CLOCKS),
        )
    return clocks[0]
