"""ArduPilot DataFlash logs (``.bin``), read with pymavlink's ``mavlink_connection``.

pymavlink applies each field's multiplier (centidegrees to degrees, 1e-7 degrees to degrees), so
``ATT`` angles are in degrees, ``POS`` latitude and longitude in degrees and altitudes in m.  Times
are ``TimeUS``, microseconds since boot.  ArduPilot's frames are NED and FRD; the EKF quaternion
``XKQ`` (``Q1`` scalar) rotates FRD components into NED ones.  A multi-instance message (``XKQ``,
``XKF1``: EKF core ``C``; ``IMU``: sensor ``I``) is read for instance 0 unless ``source.instance``
says otherwise.
"""

from __future__ import annotations

import math
from operator import attrgetter
from pathlib import Path

from pymavlink import mavutil

from unsteady_frames.core.logs.choices import Choice, px4_series, resolve
from unsteady_frames.core.logs.columns import stream_table
from unsteady_frames.core.logs.model import Quantity, RawSeries, Source
from unsteady_frames.core.logs.prints import counted_prints

_DEG = math.pi / 180.0
DEFAULTS: dict[Quantity, tuple[Choice, ...]] = {
    "attitude": (
        Choice("XKQ", ("Q1", "Q2", "Q3", "Q4"), "quaternion"),
        Choice("ATT", ("Roll", "Pitch", "Yaw"), "euler", (_DEG,) * 3),
    ),
    "position": (
        Choice("XKF1", ("PN", "PE", "PD"), "vector"),
        Choice("POS", ("Lat", "Lng", "Alt"), "geodetic"),
    ),
    "angular_velocity": (Choice("IMU", ("GyrX", "GyrY", "GyrZ"), "vector"),),
    "acceleration": (Choice("IMU", ("AccX", "AccY", "AccZ"), "vector"),),
}
"""The messages and fields read by default, preferred first."""

CORRUPTION_WARNING = "the DataFlash log has corrupt bytes or records, which pymavlink skipped"

INSTANCE_COLUMNS = ("C", "I")
"""Columns that number a message's instances (EKF core, sensor)."""


def read_dataflash(path: Path, quantity: Quantity, source: Source, *, part: str) -> RawSeries:
    """Read ``quantity`` from the ArduPilot DataFlash log at ``path`` (a name ending in ``.bin``).

    ``source.topic`` is a message name and ``source.instance`` the value of its ``C`` or ``I``
    column; ``part`` names the file in errors.  Times are in s since boot, values in NED and FRD.
    """
    with counted_prints() as prints:
        log = mavutil.mavlink_connection(str(path))
        try:
            tables = {
                fmt.name: list(fmt.columns)
                for type_id, fmt in log.formats.items()
                if log.counts[type_id] > 0
            }
            choice = resolve(quantity, DEFAULTS[quantity], source, tables, part=part)
            numbered = [name for name in INSTANCE_COLUMNS if name in tables[choice.topic]]
            columns = ("TimeUS", *choice.fields, *numbered[:1])
            records = iter(lambda: log.recv_match(type=choice.topic), None)
            table = stream_table(records, attrgetter(*columns), len(columns))
        finally:
            log.close()
    instance = None
    if numbered:
        instance = source.instance or 0
        table = table[table[:, -1] == instance, :-1]
    warnings = (CORRUPTION_WARNING,) if prints.writes else ()
    return px4_series(choice, table[:, 0] * 1e-6, table[:, 1:], instance, warnings=warnings)
