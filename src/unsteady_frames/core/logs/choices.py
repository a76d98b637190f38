"""Which topic and fields a series comes from, for the formats whose records are flat tables.

PX4 ULog topics, DataFlash messages and MAVLink messages are tables of named numeric fields.  A
:class:`Choice` names one table, its fields and how they become the quantity; each reader lists its
defaults, in order of preference, and :func:`resolve` picks one from the caller's
:class:`~unsteady_frames.core.logs.model.Source` and what the log has.  A missing topic or field is
an error that lists what the log has.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from unsteady_frames.core.logs.errors import LogError
from unsteady_frames.core.logs.model import Quantity, RawSeries, Source

Encoding = Literal["quaternion", "euler", "vector", "geodetic"]
"""How a choice's columns become values: ``wxyz`` quaternion, 3-2-1 angles (roll, pitch, yaw),
a vector, or latitude, longitude, altitude."""


@dataclass(frozen=True)
class Choice:
    """One table's fields and how they become a quantity.

    ``scale`` multiplies each column (degrees to rad, 1e-7 degrees to degrees, mm to m) before
    ``encoding`` applies.
    """

    topic: str
    fields: tuple[str, ...]
    encoding: Encoding
    scale: tuple[float, ...] = (1.0, 1.0, 1.0, 1.0)


def resolve(
    quantity: Quantity,
    defaults: Sequence[Choice],
    source: Source,
    tables: Mapping[str, Sequence[str]],
    *,
    part: str,
) -> Choice:
    """Pick the choice that ``source`` asks for, or the first default the log has.

    Parameters
    ----------
    quantity : Quantity
        What is read (names the error when no default fits).
    defaults : sequence of Choice
        The format's choices for the quantity, preferred first.
    source : Source
        The caller's selection.
    tables : mapping of str to sequence of str
        Each table the log has (of those that could be read), to its field names.
    part : str
        The file part, named in errors.

    Raises
    ------
    LogError
        The topic, or one of its fields, is not in the log.
    """
    if source.topic is None:
        present = [choice for choice in defaults if _has(tables, choice)]
        if not present:
            raise LogError(
                f"no {quantity} topic",
                part=part,
                expected=" or ".join(dict.fromkeys(choice.topic for choice in defaults)),
                available=tables,
            )
        return _with_fields(present[0], source.fields, tables, part)
    if source.topic not in tables:
        raise LogError("no such topic in the log", part=part, topic=source.topic, available=tables)
    known = [choice for choice in defaults if choice.topic == source.topic]
    fitting = [choice for choice in known if _has(tables, choice)]
    if fitting or (known and source.fields is not None):
        return _with_fields((fitting or known)[0], source.fields, tables, part)
    if source.fields is None:
        raise LogError(
            f"no default fields for {quantity} in this topic: name them in source.fields",
            part=part,
            topic=source.topic,
            available=tables[source.topic],
        )
    encoding: Encoding = "vector"
    if quantity == "attitude":
        encoding = "quaternion" if len(source.fields) == 4 else "euler"
    return _with_fields(Choice(source.topic, source.fields, encoding), None, tables, part)


def _has(tables: Mapping[str, Sequence[str]], choice: Choice) -> bool:
    return choice.topic in tables and set(choice.fields) <= set(tables[choice.topic])


def _with_fields(
    choice: Choice,
    fields: tuple[str, ...] | None,
    tables: Mapping[str, Sequence[str]],
    part: str,
) -> Choice:
    if fields is not None:
        encoding = choice.encoding
        if choice.encoding in ("quaternion", "euler"):
            encoding = "quaternion" if len(fields) == 4 else "euler"
        if encoding != choice.encoding:
            choice = replace(choice, encoding=encoding, scale=(1.0, 1.0, 1.0, 1.0))
        choice = replace(choice, fields=fields)
    width = 4 if choice.encoding == "quaternion" else 3
    if len(choice.fields) != width:
        raise LogError(
            f"{choice.encoding} needs {width} fields, got {list(choice.fields)}",
            part=part,
            topic=choice.topic,
        )
    missing = [name for name in choice.fields if name not in tables[choice.topic]]
    if missing:
        raise LogError(
            f"no field {missing[0]!r}",
            part=part,
            topic=choice.topic,
            available=tables[choice.topic],
        )
    return choice


def encode(choice: Choice, columns: NDArray[np.float64]) -> NDArray[np.float64]:
    """Turn a choice's columns into values.

    Parameters
    ----------
    choice : Choice
        The table, fields and encoding.
    columns : ndarray, shape (n, 3) or (n, 4)
        The fields' values in the log's units, in ``choice.fields`` order.

    Returns
    -------
    ndarray, shape (n, 3) or (n, 4)
        Vectors (or latitude, longitude, altitude) scaled to SI units and degrees, or ``wxyz``
        quaternions; Euler angles become quaternions with scipy's ``Rotation.from_euler("ZYX",
        [yaw, pitch, roll])``, the body-to-ground rotation of the 3-2-1 sequence.
    """
    scaled = columns * np.asarray(choice.scale[: columns.shape[1]])
    if choice.encoding != "euler":
        return np.asarray(scaled, dtype=np.float64)
    if scaled.shape[0] == 0:
        return np.empty((0, 4))
    xyzw = Rotation.from_euler("ZYX", scaled[:, ::-1]).as_quat()
    return np.asarray(np.roll(xyzw, 1, axis=1), dtype=np.float64)


def px4_series(
    choice: Choice,
    t: NDArray[np.float64],
    columns: NDArray[np.float64],
    instance: int | None,
    *,
    origin: tuple[float, float, float] | None = None,
    warnings: tuple[str, ...] = (),
) -> RawSeries:
    """Return a choice's records as a series in NED and FRD, the frames of PX4 and ArduPilot.

    ``t`` is in s, ``columns`` of shape (n, 3) or (n, 4) the fields in the log's units.
    """
    return RawSeries(
        t=t,
        values=encode(choice, columns),
        topic=choice.topic,
        instance=instance,
        fields=choice.fields,
        ground_axes="NED",
        body_axes="FRD",
        geodetic=choice.encoding == "geodetic",
        origin=origin,
        warnings=warnings,
    )
