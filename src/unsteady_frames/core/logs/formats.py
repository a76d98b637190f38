"""Recognise a log's format from its first bytes, and lay it out as its reading library wants.

The extension is never looked at.  The signatures:

============  ==============================================  ======================
format        first bytes                                     read with
============  ==============================================  ======================
``ulog``      ``ULog`` 0x01 0x12 0x35                         pyulog
``dataflash`` 0xA3 0x95 (ArduPilot ``.bin``)                  pymavlink DFReader
``tlog``      an 8-byte timestamp, then 0xFE or 0xFD          pymavlink
``rosbag1``   ``#ROSBAG V2.0``                                rosbags AnyReader
``rosbag2``   an MCAP (0x89 ``MCAP0``) or SQLite 3 file, or   rosbags AnyReader
              a zip of a bag folder (``metadata.yaml`` and
              its ``.mcap`` or ``.db3`` files)
============  ==============================================  ======================

A gzip (0x1F 0x8B) or zstd (0x28 0xB5 0x2F 0xFD) file is decompressed first, into a temporary
file and never past ``max_bytes``; what it holds is then recognised the same way.  pymavlink and
the ROS bag readers choose their parser by file name, so :func:`opened_log` links the file under
the name they expect inside a temporary folder, which it removes on exit.
"""

from __future__ import annotations

import tempfile
import zipfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Literal

import pyarrow as pa

from unsteady_frames.core.logs.errors import LogError

LogFormat = Literal["ulog", "dataflash", "tlog", "rosbag1", "rosbag2"]

MAX_LOG_BYTES = 64 * 1024 * 1024
"""Default limit of a log's size, compressed or decompressed (64 MiB)."""

FORMAT_NAMES: dict[LogFormat, str] = {
    "ulog": "PX4 ULog",
    "dataflash": "ArduPilot DataFlash log",
    "tlog": "MAVLink telemetry log",
    "rosbag1": "ROS 1 bag",
    "rosbag2": "ROS 2 bag",
}
"""Each format as messages name it."""

EXPECTED = "a PX4 ULog, ArduPilot DataFlash, MAVLink telemetry log or ROS 1 or ROS 2 bag"
"""What a file part must hold, as error messages say it."""

_ULOG = b"ULog\x01\x12\x35"
_DATAFLASH = b"\xa3\x95"
_ROSBAG1 = b"#ROSBAG V2.0"
_MCAP = b"\x89MCAP0\r\n"
_SQLITE = b"SQLite format 3\x00"
_ZIP = b"PK\x03\x04"
_GZIP = b"\x1f\x8b"
_ZSTD = b"\x28\xb5\x2f\xfd"
_MAVLINK_STARTS = (0xFE, 0xFD)
_CHUNK = 1 << 20


@dataclass(frozen=True)
class OpenedLog:
    """A log ready for its library: the format and the path to give it (a file or a folder)."""

    format: LogFormat
    path: Path


def recognise(head: bytes) -> LogFormat | Literal["gzip", "zstd", "zip"] | None:
    """Return the format (or container) that a file's first 16 bytes announce, ``None`` if none."""
    if head.startswith(_ULOG):
        return "ulog"
    if head.startswith(_ROSBAG1):
        return "rosbag1"
    if head.startswith((_MCAP, _SQLITE)):
        return "rosbag2"
    if head.startswith(_GZIP):
        return "gzip"
    if head.startswith(_ZSTD):
        return "zstd"
    if head.startswith(_ZIP):
        return "zip"
    if head.startswith(_DATAFLASH):
        return "dataflash"
    if len(head) > 8 and head[8] in _MAVLINK_STARTS:
        return "tlog"
    return None


@contextmanager
def opened_log(path: Path, *, part: str, max_bytes: int = MAX_LOG_BYTES) -> Iterator[OpenedLog]:
    """Recognise the log at ``path`` and yield it laid out for its reader.

    Parameters
    ----------
    path : Path
        The log file (an upload streamed to a temporary file).
    part : str
        The file part, named in errors.
    max_bytes : int
        Limit of the file's size, and of what a compressed file or zip holds.

    Yields
    ------
    OpenedLog
        The format and the path its library reads.

    Raises
    ------
    LogError
        The file is too large, of no known format, or a broken archive.
    """
    size = path.stat().st_size
    if size > max_bytes:
        raise LogError(f"the log has {size} bytes, over the limit of {max_bytes}", part=part)
    with tempfile.TemporaryDirectory(prefix="unsteady-frames-log-") as folder:
        yield _lay_out(path, Path(folder), part=part, max_bytes=max_bytes, inflated=False)


def _head(path: Path) -> bytes:
    with path.open("rb") as stream:
        return stream.read(16)


def _lay_out(path: Path, folder: Path, *, part: str, max_bytes: int, inflated: bool) -> OpenedLog:
    kind = recognise(_head(path))
    if kind in ("gzip", "zstd") and not inflated:
        inner = folder / "inflated"
        _decompress(path, inner, kind, part=part, max_bytes=max_bytes)
        return _lay_out(inner, folder, part=part, max_bytes=max_bytes, inflated=True)
    if kind == "zip":
        return OpenedLog("rosbag2", _extract_bag_folder(path, folder / "bag", part, max_bytes))
    if kind == "rosbag1":
        return OpenedLog("rosbag1", _linked(path, folder / "log.bag"))
    if kind == "rosbag2":
        suffix = ".mcap" if _head(path).startswith(_MCAP) else ".db3"
        return OpenedLog("rosbag2", _linked(path, folder / f"log{suffix}"))
    if kind == "dataflash":
        return OpenedLog("dataflash", _linked(path, folder / "log.bin"))
    if kind == "tlog":
        return OpenedLog("tlog", _linked(path, folder / "log.tlog"))
    if kind == "ulog":
        return OpenedLog("ulog", path)
    found = "a compressed file inside a compressed file" if kind else "no known signature"
    raise LogError(f"not a flight log: {found}", part=part, expected=EXPECTED)


def _linked(target: Path, link: Path) -> Path:
    link.symlink_to(target.resolve())
    return link


def _decompress(source: Path, target: Path, codec: str, *, part: str, max_bytes: int) -> None:
    written = 0
    try:
        with pa.input_stream(str(source), compression=codec) as stream, target.open("wb") as out:
            while chunk := stream.read(_CHUNK):
                written += len(chunk)
                if written > max_bytes:
                    raise LogError(
                        f"the {codec} file holds over {max_bytes} bytes, the limit", part=part
                    )
                out.write(chunk)
    except (OSError, pa.ArrowException) as exc:
        raise LogError(f"the {codec} file is broken: {exc}", part=part) from exc


def _extract_bag_folder(archive: Path, folder: Path, part: str, max_bytes: int) -> Path:
    """Extract a zipped ROS 2 bag folder, refusing unsafe names and more than ``max_bytes``."""
    expected = "a zip of one ROS 2 bag folder (metadata.yaml and its .mcap or .db3 files)"
    try:
        with zipfile.ZipFile(archive) as bundle:
            members = [info for info in bundle.infolist() if not info.is_dir()]
            names = [PurePosixPath(info.filename) for info in members]
            if any(name.is_absolute() or ".." in name.parts for name in names):
                raise LogError("the zip has a member outside its folder", part=part)
            if sum(info.file_size for info in members) > max_bytes:
                raise LogError(f"the zip holds over {max_bytes} bytes, the limit", part=part)
            metadata = [name for name in names if name.name == "metadata.yaml"]
            if len(metadata) != 1:
                raise LogError(
                    f"the zip has {len(metadata)} metadata.yaml files",
                    part=part,
                    expected=expected,
                    available=(str(name) for name in names),
                )
            budget = max_bytes
            for info, name in zip(members, names, strict=True):
                budget -= _extract_member(bundle, info, folder / name, budget, part)
    except LogError:
        raise
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as exc:
        raise LogError(f"the zip is broken: {exc}", part=part, expected=expected) from exc
    return folder / metadata[0].parent


def _extract_member(
    bundle: zipfile.ZipFile, info: zipfile.ZipInfo, target: Path, budget: int, part: str
) -> int:
    """Extract one member, never writing more than ``budget`` bytes; return the bytes written."""
    target.parent.mkdir(parents=True, exist_ok=True)
    written = 0
    with bundle.open(info) as stream, target.open("wb") as out:
        while chunk := stream.read(_CHUNK):
            written += len(chunk)
            if written > budget:
                raise LogError("the zip holds more bytes than the limit", part=part)
            out.write(chunk)
    return written
