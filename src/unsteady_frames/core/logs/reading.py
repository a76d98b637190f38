"""Read one series from a log file: recognise, read, apply the time rules and the window.

:func:`read_log` is the one entry point.  Whatever a parsing library raises on a broken file
becomes a :class:`~unsteady_frames.core.logs.errors.LogError` here, so a caller catches one class.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from unsteady_frames.core.logs.dataflash import read_dataflash
from unsteady_frames.core.logs.errors import LogError
from unsteady_frames.core.logs.formats import FORMAT_NAMES, MAX_LOG_BYTES, LogFormat, opened_log
from unsteady_frames.core.logs.geodetic import to_local
from unsteady_frames.core.logs.model import (
    QUANTITIES,
    UNITS,
    LogSeries,
    Quantity,
    RawSeries,
    Source,
)
from unsteady_frames.core.logs.rosbag import read_rosbag
from unsteady_frames.core.logs.timeline import check_times, window_mask
from unsteady_frames.core.logs.tlog import read_tlog
from unsteady_frames.core.logs.ulog import read_ulog

_READERS: dict[LogFormat, Callable[..., RawSeries]] = {
    "ulog": read_ulog,
    "dataflash": read_dataflash,
    "tlog": read_tlog,
    "rosbag1": read_rosbag,
    "rosbag2": read_rosbag,
}


def read_log(
    path: Path,
    quantity: Quantity,
    source: Source | None = None,
    *,
    part: str,
    max_bytes: int = MAX_LOG_BYTES,
) -> LogSeries:
    """Read one quantity from a flight log, its format recognised from its content.

    Parameters
    ----------
    path : Path
        The log: a file (possibly gzip or zstd compressed, or a zip of a ROS 2 bag folder) or a
        ROS 2 bag folder.
    quantity : {"attitude", "position", "angular_velocity", "acceleration"}
        What to read.
    source : Source or None
        Topic, instance, fields, window; ``None`` takes every default.
    part : str
        The name the caller gives the file (``"attitude_file"``), first in every error.
    max_bytes : int
        Limit of the file's size, compressed and decompressed.

    Returns
    -------
    LogSeries
        Strictly increasing times (s), values, and their conventions.

    Raises
    ------
    LogError
        Whatever goes wrong: unknown format, broken or truncated file, missing topic or field,
        time going backwards, nothing inside the window.
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity must be one of {QUANTITIES}, got {quantity!r}")
    source = source or Source()
    if path.is_dir():
        return _read_opened("rosbag2", path, quantity, source, part)
    with opened_log(path, part=part, max_bytes=max_bytes) as opened:
        return _read_opened(opened.format, opened.path, quantity, source, part)


def _read_opened(
    log_format: LogFormat, path: Path, quantity: Quantity, source: Source, part: str
) -> LogSeries:
    try:
        raw = _READERS[log_format](path, quantity, source, part=part)
    except LogError:
        raise
    except Exception as exc:
        raise LogError(
            f"the {FORMAT_NAMES[log_format]} cannot be read ({type(exc).__name__}: {exc})",
            part=part,
            topic=source.topic,
            expected=f"a complete {FORMAT_NAMES[log_format]}",
        ) from exc
    return _finish(raw, quantity, log_format, source, part)


def _finish(
    raw: RawSeries, quantity: Quantity, log_format: LogFormat, source: Source, part: str
) -> LogSeries:
    """Apply the time rules, the window and the geodetic conversion to a reader's series."""
    if raw.t.size == 0:
        raise LogError("the topic has no record", part=part, topic=raw.topic)
    timeline = check_times(raw.t, part=part, topic=raw.topic)
    t, values = raw.t[timeline.keep], raw.values[timeline.keep]
    inside = window_mask(t, source.start, source.stop)
    if not np.any(inside):
        raise LogError(
            f"no record inside the window [{source.start}, {source.stop}] s",
            part=part,
            topic=raw.topic,
            expected=f"a window within [{float(t[0])!r}, {float(t[-1])!r}] s",
        )
    t, values = t[inside], values[inside]
    finite = np.all(np.isfinite(values), axis=1)
    if not np.all(finite):
        first = int(np.flatnonzero(~finite)[0])
        raise LogError(
            f"a value at t={float(t[first])!r} s is not finite",
            part=part,
            topic=raw.topic,
            record=int(np.flatnonzero(timeline.keep)[inside][first]),
            expected="finite values: a window (source.start, source.stop) that leaves it out",
        )
    origin = raw.origin
    if raw.geodetic:
        values, origin = to_local(values, raw.ground_axes, source.origin)
    gaps = timeline.gaps[
        window_mask(timeline.gaps[:, 1], source.start, None)
        & window_mask(timeline.gaps[:, 0], None, source.stop)
    ]
    warnings = [f"{part}: {warning}" for warning in raw.warnings]
    if timeline.duplicates:
        warnings.append(
            f"{part}: {timeline.duplicates} records of {raw.topic} repeated the previous "
            "record's time and were dropped"
        )
    if gaps.size:
        spans = ", ".join(f"[{start:.6f}, {stop:.6f}]" for start, stop in gaps[:5])
        more = f" and {len(gaps) - 5} more" if len(gaps) > 5 else ""
        warnings.append(f"{part}: {raw.topic} has {len(gaps)} gaps (s): {spans}{more}")
    return LogSeries(
        quantity=quantity,
        format=log_format,
        t=t,
        values=values,
        ground_axes=raw.ground_axes,
        body_axes=raw.body_axes,
        unit=UNITS[quantity],
        topic=raw.topic,
        instance=raw.instance,
        fields=raw.fields,
        origin=origin,
        duplicates_dropped=timeline.duplicates,
        gaps=gaps,
        warnings=tuple(warnings),
    )
