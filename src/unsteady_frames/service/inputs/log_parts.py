"""Upload parts that hold a flight log: recognised, read with core's readers, then removed.

A file part whose first bytes are a log's signature (PX4 ULog, ArduPilot DataFlash, MAVLink
telemetry, ROS 1 or ROS 2 bag, or a gzip or zstd of one; see
:mod:`unsteady_frames.core.logs.formats`) is a log; any other part is a data file, read as
before.  :func:`read_log_part` writes the part's bytes to a temporary file in the worker that
parses the upload, reads one series with :func:`~unsteady_frames.core.logs.read_log` and removes
the file, so that nothing is left on disk.  A :class:`~unsteady_frames.core.logs.LogError` (a
``DataError``) names the part, the topic or record and what the log has.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from unsteady_frames.core.logs import LogSeries, Quantity, read_log
from unsteady_frames.core.logs.formats import recognise
from unsteady_frames.service.schemas.log_sources import LogSourceInput

TEMP_PREFIX = "unsteady-frames-upload-"
"""Prefix of the temporary folder an uploaded log is written to while it is read."""


def is_log(data: bytes) -> bool:
    """Return whether a part's first 16 bytes are a flight log's (or a compressed file's)."""
    return recognise(data[:16]) is not None


def read_log_part(
    data: bytes, part: str, quantity: Quantity, source: LogSourceInput | None, *, max_bytes: int
) -> LogSeries:
    """Read one series of an uploaded log from a temporary file, removed on return.

    Parameters
    ----------
    data : bytes
        The part's content.
    part : str
        Its form field (``"attitude_file"``), first in every error.
    quantity : {"attitude", "position"}
        Quaternions ``wxyz`` (body to ground) or positions in m (ground axes).
    source : LogSourceInput or None
        The part's selection from the request's ``sources`` (mapped onto core's ``Source``);
        ``None`` takes the defaults.
    max_bytes : int
        The log limit (``UNSTEADY_FRAMES_MAX_LOG_BYTES``), compressed and decompressed.

    Raises
    ------
    LogError
        Whatever the log does not allow (topic, truncation, non-finite record, size).
    """
    with tempfile.TemporaryDirectory(prefix=TEMP_PREFIX) as folder:
        path = Path(folder) / "log"
        path.write_bytes(data)
        selection = None if source is None else source.to_source()
        return read_log(path, quantity, selection, part=part, max_bytes=max_bytes)


def describe(series: LogSeries) -> dict[str, Any]:
    """Return a series' origin and conventions as the ``fit`` report's ``log`` says them."""
    names = ("format", "topic", "instance", "ground_axes", "body_axes", "unit")
    described: dict[str, Any] = {name: getattr(series, name) for name in names}
    described["fields"] = list(series.fields)
    described["origin"] = None if series.origin is None else [float(v) for v in series.origin]
    described["duplicates_dropped"] = series.duplicates_dropped
    return described
