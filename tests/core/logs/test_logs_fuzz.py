"""Truncated and bit-flipped logs give a LogError or a valid series, never another error or a hang.

Each format's small log (tests/log_writers.py) is cut at a random point or has random bits
flipped; hypothesis draws a bounded number of cases per format.  A read that outlasts
``HANG_SECONDS`` fails the test.
"""

from __future__ import annotations

import gzip
import shutil
import signal
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from log_writers import write_rosbag1, write_rosbag2
from tests.core.logs.test_logs_readers import (
    ROS_TOPICS,
    _dataflash,
    _tlog,
    _ulog_topics,
    write_ulog,
)
from unsteady_frames.core.logs import LogError, LogSeries, read_log
from unsteady_frames.core.logs.model import QUANTITIES, WIDTHS

HANG_SECONDS = 20
"""Longest a read of a log of a few kB may take on a loaded machine before it counts as a hang."""


def _rosbag2_storage(folder: Path, storage: str) -> bytes:
    bag = write_rosbag2(folder / "bag", {"/pose": ROS_TOPICS["/pose"]}, storage)
    return next(p for p in bag.iterdir() if p.suffix in (".mcap", ".db3")).read_bytes()


WRITERS: dict[str, Callable[[Path], bytes]] = {
    "ulog": lambda folder: write_ulog(folder / "log", _ulog_topics()).read_bytes(),
    "ulog.gz": lambda folder: gzip.compress(
        write_ulog(folder / "log", _ulog_topics()).read_bytes()
    ),
    "dataflash": lambda folder: _dataflash(folder / "log").read_bytes(),
    "tlog": lambda folder: _tlog(folder / "log").read_bytes(),
    "rosbag1": lambda folder: write_rosbag1(folder / "log", ROS_TOPICS).read_bytes(),
    "mcap": lambda folder: _rosbag2_storage(folder, "mcap"),
    "sqlite3": lambda folder: _rosbag2_storage(folder, "sqlite3"),
}


@pytest.fixture(scope="module")
def originals() -> Iterator[dict[str, bytes]]:
    folder = Path(tempfile.mkdtemp(prefix="logs-fuzz-"))
    try:
        yield {name: write(folder / name) for name, write in _made(folder).items()}
    finally:
        shutil.rmtree(folder)


def _made(folder: Path) -> dict[str, Callable[[Path], bytes]]:
    for name in WRITERS:
        (folder / name).mkdir()
    return WRITERS


@contextmanager
def _no_hang() -> Iterator[None]:
    def _hang(signum: int, frame: FrameType | None) -> None:
        raise AssertionError(f"the read took over {HANG_SECONDS} s")

    previous = signal.signal(signal.SIGALRM, _hang)
    signal.alarm(HANG_SECONDS)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def _read_damaged(data: bytes, quantity: str) -> None:
    with tempfile.TemporaryDirectory(prefix="logs-fuzz-case-") as folder:
        path = Path(folder) / "upload"
        path.write_bytes(data)
        with _no_hang():
            try:
                series = read_log(path, quantity, part="attitude_file")  # type: ignore[arg-type]
            except LogError as error:
                failure: LogError | None = error
            else:
                failure = None
    if failure is None:
        _assert_valid(series)
    else:
        assert str(failure).startswith("attitude_file: ")


def _assert_valid(series: LogSeries) -> None:
    assert series.t.ndim == 1
    assert series.t.size >= 1
    assert np.all(np.diff(series.t) > 0)
    assert series.values.shape == (series.t.size, WIDTHS[series.quantity])
    assert np.all(np.isfinite(series.values))


FUZZ = settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


@pytest.mark.parametrize("name", list(WRITERS))
@FUZZ
@given(cut=st.floats(0.0, 1.0, exclude_max=True), quantity=st.sampled_from(QUANTITIES))
def test_a_truncated_log(originals: dict[str, bytes], name: str, cut: float, quantity: str) -> None:
    data = originals[name]
    _read_damaged(data[: int(cut * len(data))], quantity)


@pytest.mark.parametrize("name", list(WRITERS))
@FUZZ
@given(
    flips=st.lists(st.tuples(st.floats(0.0, 1.0, exclude_max=True), st.integers(0, 7)), max_size=8),
    quantity=st.sampled_from(QUANTITIES),
)
def test_a_bit_flipped_log(
    originals: dict[str, bytes], name: str, flips: list[tuple[float, int]], quantity: str
) -> None:
    data = bytearray(originals[name])
    for where, bit in flips:
        data[int(where * len(data))] ^= 1 << bit
    _read_damaged(bytes(data), quantity)
