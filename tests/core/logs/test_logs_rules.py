"""What every log goes through: recognition by content, decompression, time rules, the source.

The logs come from tests/log_writers.py; the rules are those of core/logs/formats.py,
core/logs/timeline.py and core/logs/model.py.
"""

from __future__ import annotations

import gzip
import zipfile
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest

from log_writers import mavlink, write_tlog, write_ulog
from tests.core.logs.test_logs_readers import TRUTH_Q, _ulog_topics
from unsteady_frames.core.logs import LogError, Source, read_log
from unsteady_frames.core.logs.formats import recognise
from unsteady_frames.core.logs.geodetic import to_local
from unsteady_frames.core.logs.timeline import check_times


@pytest.fixture(scope="module")
def ulog_bytes(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    return write_ulog(tmp_path_factory.mktemp("rules") / "flight", _ulog_topics()).read_bytes()


@pytest.mark.parametrize(
    ("head", "kind"),
    [
        (b"ULog\x01\x12\x35\x01", "ulog"),
        (b"\xa3\x95\x80\x80Y", "dataflash"),
        (b"\x00\x05\xf1\x2b\x3c\x4d\x5e\x6f\xfe\x1c", "tlog"),
        (b"\x00\x05\xf1\x2b\x3c\x4d\x5e\x6f\xfd\x1c", "tlog"),
        (b"#ROSBAG V2.0\n", "rosbag1"),
        (b"\x89MCAP0\r\n", "rosbag2"),
        (b"SQLite format 3\x00", "rosbag2"),
        (b"PK\x03\x04", "zip"),
        (b"\x1f\x8b\x08", "gzip"),
        (b"\x28\xb5\x2f\xfd", "zstd"),
        (b"time,x,y,z\n0,1,2,3\n", None),
        (b"", None),
    ],
)
def test_the_format_is_recognised_from_the_first_bytes(head: bytes, kind: str | None) -> None:
    assert recognise(head) == kind


def test_the_name_does_not_matter_and_text_is_refused(tmp_path: Path, ulog_bytes: bytes) -> None:
    disguised = tmp_path / "positions.csv"
    disguised.write_bytes(ulog_bytes)
    assert read_log(disguised, "attitude", part="attitude_file").format == "ulog"
    text = tmp_path / "flight.ulg"
    text.write_text("t,x,y,z\n0,1,2,3\n")
    with pytest.raises(LogError, match="attitude_file: not a flight log: no known signature"):
        read_log(text, "attitude", part="attitude_file")


@pytest.mark.parametrize("codec", ["gzip", "zstd"])
def test_compressed_logs_read_the_same_within_the_limit(
    tmp_path: Path, ulog_bytes: bytes, codec: str
) -> None:
    packed = tmp_path / "flight.packed"
    with pa.output_stream(str(packed), compression=codec) as stream:
        stream.write(ulog_bytes)
    series = read_log(packed, "attitude", part="p")
    np.testing.assert_allclose(series.values, TRUTH_Q, atol=2e-7)
    limit = packed.stat().st_size + 1
    assert limit < len(ulog_bytes)
    with pytest.raises(LogError, match=f"the {codec} file holds over {limit} bytes"):
        read_log(packed, "attitude", part="p", max_bytes=limit)


def test_limits_and_broken_containers(tmp_path: Path, ulog_bytes: bytes) -> None:
    big = tmp_path / "big"
    big.write_bytes(ulog_bytes)
    with pytest.raises(LogError, match=f"the log has {len(ulog_bytes)} bytes, over the limit"):
        read_log(big, "attitude", part="p", max_bytes=100)
    twice = tmp_path / "twice"
    twice.write_bytes(gzip.compress(gzip.compress(ulog_bytes)))
    with pytest.raises(LogError, match="a compressed file inside a compressed file"):
        read_log(twice, "attitude", part="p")
    broken = tmp_path / "broken"
    broken.write_bytes(gzip.compress(ulog_bytes)[:200])
    with pytest.raises(LogError, match="the gzip file is broken"):
        read_log(broken, "attitude", part="p")


def test_a_zip_must_hold_one_bag_folder_inside_itself(tmp_path: Path) -> None:
    escaping = tmp_path / "escaping"
    with zipfile.ZipFile(escaping, "w") as bundle:
        bundle.writestr("../metadata.yaml", "rosbag2_bagfile_information: {}")
    with pytest.raises(LogError, match="a member outside its folder"):
        read_log(escaping, "attitude", part="p")
    bare = tmp_path / "bare"
    with zipfile.ZipFile(bare, "w") as bundle:
        bundle.writestr("bag/data_0.mcap", b"\x89MCAP0\r\n")
    with pytest.raises(LogError, match=r"the zip has 0 metadata\.yaml files") as caught:
        read_log(bare, "attitude", part="p")
    assert caught.value.available == ("bag/data_0.mcap",)


def test_duplicate_times_are_dropped_and_counted(tmp_path: Path) -> None:
    topics = _ulog_topics()
    attitude = topics["vehicle_attitude"]
    attitude["timestamp"] = attitude["timestamp"].copy()
    attitude["timestamp"][[5, 6, 30]] = attitude["timestamp"][[4, 4, 29]]
    series = read_log(write_ulog(tmp_path / "dup", topics), "attitude", part="attitude_file")
    assert series.duplicates_dropped == 3
    assert series.t.size == 47
    assert np.all(np.diff(series.t) > 0)
    assert "attitude_file: 3 records of vehicle_attitude repeated" in series.warnings[0]


def test_a_time_going_backwards_names_the_record_and_topic(tmp_path: Path) -> None:
    milliseconds = np.arange(30) * 20
    milliseconds[18] = milliseconds[3]
    messages = [
        (1.7e9 + k, mavlink.MAVLink_attitude_quaternion_message(int(ms), 1, 0, 0, 0, 0, 0, 0))
        for k, ms in enumerate(milliseconds)
    ]
    with pytest.raises(LogError, match=r"time goes backwards, from 0\.34 s to 0\.06 s") as caught:
        read_log(write_tlog(tmp_path / "back", messages), "attitude", part="attitude_file")
    assert (caught.value.topic, caught.value.record) == ("ATTITUDE_QUATERNION", 18)
    assert str(caught.value).startswith("attitude_file: ")


def test_gaps_beyond_five_median_steps_are_intervals() -> None:
    steady = np.arange(10) * 0.125
    five = np.concatenate((steady, steady[-1] + 0.625 + steady))
    assert check_times(five, part="p", topic="a").gaps.shape == (0, 2)
    longer = np.concatenate((steady, steady[-1] + 0.75 + steady, [3.75]))
    np.testing.assert_allclose(
        check_times(longer, part="p", topic="a").gaps, [[1.125, 1.875], [3.0, 3.75]]
    )


def test_gaps_are_reported_within_the_window(tmp_path: Path) -> None:
    topics = _ulog_topics()
    attitude = topics["vehicle_attitude"]
    keep = np.r_[0:20, 30:50]
    topics["vehicle_attitude"] = {name: values[keep] for name, values in attitude.items()}
    path = write_ulog(tmp_path / "gap", topics)
    series = read_log(path, "attitude", part="p")
    np.testing.assert_allclose(series.gaps, [[0.38, 0.6]])
    assert "vehicle_attitude has 1 gaps (s): [0.380000, 0.600000]" in series.warnings[0]
    assert read_log(path, "attitude", Source(start=0.7), part="p").gaps.shape == (0, 2)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"topic": " "}, "source.topic must not be empty"),
        ({"instance": -1}, "source.instance must be 0 to 255"),
        ({"fields": ("x", "y")}, "source.fields must name 3 or 4 fields"),
        ({"fields": ("x", "x", "z")}, "must not repeat a name"),
        ({"start": float("nan")}, "source.start must be finite"),
        ({"start": 2.0, "stop": 1.0}, "must be before source.stop"),
        ({"origin": (91.0, 0.0, 0.0)}, "latitude or longitude out of range"),
    ],
)
def test_the_source_is_checked_before_any_file_is_read(
    arguments: dict[str, object], message: str
) -> None:
    with pytest.raises(ValueError, match=message):
        Source(**arguments)  # type: ignore[arg-type]


def test_local_axes_and_a_stated_origin() -> None:
    geodetic = np.array([[47.0, 8.0, 500.0], [47.001, 8.002, 510.0]])
    ned, origin = to_local(geodetic, "NED")
    enu, _ = to_local(geodetic, "ENU")
    assert origin == (47.0, 8.0, 500.0)
    np.testing.assert_allclose(ned[:, [1, 0]], enu[:, :2], atol=1e-9)
    np.testing.assert_allclose(ned[:, 2], -enu[:, 2], atol=1e-9)
    np.testing.assert_allclose(ned[0], 0.0, atol=1e-9)
    lifted, stated = to_local(geodetic, "ENU", (47.0, 8.0, 400.0))
    assert stated == (47.0, 8.0, 400.0)
    np.testing.assert_allclose(lifted[0], [0.0, 0.0, 100.0], atol=1e-6)


def test_a_value_not_finite_names_its_record_in_the_log(tmp_path: Path) -> None:
    topics = _ulog_topics()
    attitude = topics["vehicle_attitude"]
    attitude["timestamp"] = attitude["timestamp"].copy()
    attitude["timestamp"][5] = attitude["timestamp"][4]
    attitude["q[2]"] = attitude["q[2]"].copy()
    attitude["q[2]"][12] = np.nan
    path = write_ulog(tmp_path / "nan", topics)
    with pytest.raises(LogError, match=r"a value at t=0\.24 s is not finite") as caught:
        read_log(path, "attitude", part="attitude_file")
    assert caught.value.record == 12
    assert read_log(path, "attitude", Source(start=0.25), part="p").t.size == 37
