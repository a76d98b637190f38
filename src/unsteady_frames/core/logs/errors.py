"""The error a flight-log reader raises: :class:`LogError`, a kind of ``DataError``.

A log that cannot be read (unknown format, truncated, corrupt, too large once decompressed), a
topic or field it does not have, or a time that goes backwards all raise :class:`LogError`; the
readers turn any other exception of the parsing libraries into one, so a caller catches one class.
"""

from __future__ import annotations

from collections.abc import Iterable

from unsteady_frames.core.errors import DataError


class LogError(DataError):
    """A flight log could not be read as asked.

    Attributes
    ----------
    part : str
        The file part the caller named (``"attitude_file"``), first in the message.
    topic : str or None
        The topic or message type concerned (``"vehicle_attitude"``, ``"XKQ"``, ``"/imu"``).
    record : int or None
        0-based index of the record within that topic, when one record is at fault.
    expected : str or None
        What was expected there ("a ULog, DataFlash, MAVLink telemetry or ROS bag file").
    available : tuple of str
        What the log has instead (its topics, or the topic's fields), sorted; empty when unknown.
    """

    def __init__(
        self,
        message: str,
        *,
        part: str,
        topic: str | None = None,
        record: int | None = None,
        expected: str | None = None,
        available: Iterable[str] = (),
    ) -> None:
        self.part = part
        self.topic = topic
        self.record = record
        self.expected = expected
        self.available = tuple(sorted(set(available)))
        where = [f"topic {topic!r}"] if topic is not None else []
        if record is not None:
            where.append(f"record {record}")
        text = f"{part}: {message}"
        if where:
            text += f" ({', '.join(where)})"
        if expected is not None:
            text += f"; expected {expected}"
        if self.available:
            text += f"; the log has {', '.join(self.available)}"
        super().__init__(text, entry=part)
