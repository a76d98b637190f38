"""Each format's reader recovers a known trajectory written with that format's own library.

Logs of a few kB are written into tmp_path by tests/log_writers.py; the truth comes back to the
rounding of the format (float32 fields, centidegrees, 1e-7 degrees, milliseconds).
"""

from __future__ import annotations

import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from log_writers import (
    mavlink,
    ros_messages,
    write_dataflash,
    write_rosbag1,
    write_rosbag2,
    write_tlog,
    write_ulog,
)
from unsteady_frames.core.logs import LogError, Source, read_log

T = np.arange(50) * 0.02
"""Times of every written series, s (50 Hz for 1 s)."""

ROLL, PITCH, YAW = 0.3 * np.sin(T), 0.2 * T, 1.5 * T - 0.7
"""3-2-1 angles of the truth, rad."""

FLOAT32 = 2e-7
"""Agreement of a float32 field with the float64 value it was written from (relative)."""


def _half(angle: NDArray[np.float64], axis: int) -> NDArray[np.float64]:
    q = np.zeros((angle.size, 4))
    q[:, 0] = np.cos(angle / 2)
    q[:, axis] = np.sin(angle / 2)
    return q


def _product(p: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Hamilton product of wxyz quaternions, row by row."""
    w1, x1, y1, z1 = p.T
    w2, x2, y2, z2 = q.T
    return np.column_stack(
        (
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        )
    )


TRUTH_Q = _product(_product(_half(YAW, 3), _half(PITCH, 2)), _half(ROLL, 1))
"""Body-to-ground wxyz quaternion of the 3-2-1 sequence, closed form: qz(yaw) qy(pitch) qx(roll)."""


def assert_same_rotation(q: NDArray[np.float64], truth: NDArray[np.float64], tol: float) -> None:
    """Quaternions equal up to sign, within ``tol`` per component."""
    sign = np.sign(np.sum(q * truth, axis=1))[:, None]
    np.testing.assert_allclose(q * sign, truth, atol=tol)


def flat_earth_ned(lat: NDArray, lon: NDArray, alt: NDArray) -> tuple[NDArray, float]:
    """North, east, down from the first sample, small-offset formula, and its own error bound (m).

    Meridian and prime-vertical radii of WGS-84 at the origin's latitude; the neglected terms are
    of the order of distance^2 / radius.
    """
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    phi = np.radians(lat[0])
    w = 1 - e2 * np.sin(phi) ** 2
    meridian, vertical = a * (1 - e2) / w**1.5, a / np.sqrt(w)
    north = np.radians(lat - lat[0]) * (meridian + alt[0])
    east = np.radians(lon - lon[0]) * (vertical + alt[0]) * np.cos(phi)
    down = -(alt - alt[0])
    distance = np.hypot(north, east)
    return np.column_stack((north, east, down)), float(np.max(distance) ** 2 / meridian * 2 + 1e-6)


LAT = 47.397742 + 1e-4 * T
LON = 8.545594 + 2e-4 * T**2
ALT = 488.0 + 3.0 * T


# --- PX4 ULog ---------------------------------------------------------------------------------


def _ulog_topics() -> dict[str, dict[str, NDArray]]:
    us = np.round(T * 1e6).astype(np.uint64)
    q = TRUTH_Q.astype(np.float32)
    xyz = np.column_stack((T, 2 * T, -(T**2))).astype(np.float32)
    ones = np.ones(T.size)
    return {
        "vehicle_attitude": {"timestamp": us, **{f"q[{i}]": q[:, i] for i in range(4)}},
        "vehicle_local_position": {
            "timestamp": us,
            "x": xyz[:, 0],
            "y": xyz[:, 1],
            "z": xyz[:, 2],
            "xy_global": np.ones(T.size, dtype=np.uint8),
            "ref_lat": 47.0 * ones,
            "ref_lon": 8.0 * ones,
            "ref_alt": (400.0 * ones).astype(np.float32),
        },
        "vehicle_global_position": {"timestamp": us, "lat": LAT, "lon": LON, "alt": ALT},
        "sensor_combined": {
            "timestamp": us,
            **{f"gyro_rad[{i}]": xyz[:, i] for i in range(3)},
            **{f"accelerometer_m_s2[{i}]": -xyz[:, i] for i in range(3)},
        },
    }


@pytest.fixture(scope="module")
def ulog(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_ulog(tmp_path_factory.mktemp("ulog") / "flight", _ulog_topics())


def test_ulog_attitude_is_the_written_quaternion_at_microsecond_times(ulog: Path) -> None:
    series = read_log(ulog, "attitude", part="attitude_file")
    assert (series.format, series.topic, series.instance) == ("ulog", "vehicle_attitude", 0)
    assert (series.ground_axes, series.body_axes, series.quaternion_order) == ("NED", "FRD", "wxyz")
    assert series.fields == ("q[0]", "q[1]", "q[2]", "q[3]")
    np.testing.assert_allclose(series.t, np.round(T * 1e6) * 1e-6, rtol=0, atol=1e-12)
    np.testing.assert_allclose(series.values, TRUTH_Q, atol=FLOAT32)
    assert series.duplicates_dropped == 0
    assert series.gaps.shape == (0, 2)


def test_ulog_local_position_carries_its_reference(ulog: Path) -> None:
    series = read_log(ulog, "position", part="mav_file")
    assert series.topic == "vehicle_local_position"
    assert series.unit == "m"
    assert series.origin == (47.0, 8.0, 400.0)
    np.testing.assert_allclose(series.values, np.column_stack((T, 2 * T, -(T**2))), atol=4e-7)


def test_ulog_global_position_becomes_ned_at_the_first_sample(ulog: Path) -> None:
    series = read_log(ulog, "position", Source(topic="vehicle_global_position"), part="mav_file")
    expected, bound = flat_earth_ned(LAT, LON, ALT)
    assert series.origin == (LAT[0], LON[0], ALT[0])
    np.testing.assert_allclose(series.values, expected, atol=bound)


def test_ulog_gyro_falls_back_to_sensor_combined(ulog: Path) -> None:
    rates = read_log(ulog, "angular_velocity", part="attitude_file")
    accel = read_log(ulog, "acceleration", part="attitude_file")
    assert rates.topic == accel.topic == "sensor_combined"
    assert (rates.unit, accel.unit, rates.body_axes) == ("rad/s", "m/s^2", "FRD")
    np.testing.assert_allclose(rates.values, -accel.values)


def test_ulog_missing_topic_and_field_list_what_the_log_has(ulog: Path) -> None:
    with pytest.raises(LogError, match="attitude_file: no such topic") as missing:
        read_log(ulog, "attitude", Source(topic="vehicle_odometry"), part="attitude_file")
    assert missing.value.topic == "vehicle_odometry"
    assert "vehicle_attitude" in missing.value.available
    source = Source(topic="vehicle_attitude", fields=("q[0]", "q[1]", "q[2]", "q[7]"))
    with pytest.raises(LogError, match="no field 'q\\[7\\]'") as field:
        read_log(ulog, "attitude", source, part="attitude_file")
    assert field.value.available[:2] == ("q[0]", "q[1]")


def test_ulog_other_instance_is_named(tmp_path: Path) -> None:
    path = write_ulog(tmp_path / "second", _ulog_topics(), multi_id=1)
    assert read_log(path, "attitude", Source(instance=1), part="p").instance == 1
    with pytest.raises(LogError, match="no attitude topic"):
        read_log(path, "attitude", part="p")


def test_ulog_window_keeps_the_records_inside(ulog: Path) -> None:
    series = read_log(ulog, "attitude", Source(start=0.199, stop=0.501), part="p")
    np.testing.assert_allclose(series.t, np.arange(10, 26) * 0.02, atol=1e-9)
    with pytest.raises(LogError, match=r"no record inside the window \[5.0, 6.0\]"):
        read_log(ulog, "attitude", Source(start=5.0, stop=6.0), part="p")


# --- ArduPilot DataFlash ----------------------------------------------------------------------


def _dataflash(path: Path) -> Path:
    us = np.round(T * 1e6)
    zero = np.zeros(T.size)
    centi = np.round(100 * np.degrees(np.column_stack((ROLL, PITCH, np.mod(YAW, 2 * np.pi)))))
    return write_dataflash(
        path,
        [
            ("XKQ", "QBffff", "TimeUS,C,Q1,Q2,Q3,Q4", np.column_stack((us, zero, TRUTH_Q))),
            (
                "ATT",
                "QccccCC",
                "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw",
                np.column_stack((us, zero, centi[:, 0], zero, centi[:, 1], zero, centi[:, 2])),
            ),
            (
                "POS",
                "QLLf",
                "TimeUS,Lat,Lng,Alt",
                np.column_stack((us, np.round(LAT * 1e7), np.round(LON * 1e7), ALT)),
            ),
            (
                "IMU",
                "QBffffff",
                "TimeUS,I,GyrX,GyrY,GyrZ,AccX,AccY,AccZ",
                np.vstack(
                    [
                        np.column_stack((us, zero + i, zero + i, 2 * T, zero, -T, zero, zero))
                        for i in (0, 1)
                    ]
                ),
            ),
        ],
    )


@pytest.fixture(scope="module")
def dataflash(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _dataflash(tmp_path_factory.mktemp("bin") / "00000042.dat")


def test_dataflash_quaternion_and_euler_angles_agree_with_the_closed_form(dataflash: Path) -> None:
    quaternion = read_log(dataflash, "attitude", part="attitude_file")
    assert (quaternion.format, quaternion.topic, quaternion.instance) == ("dataflash", "XKQ", 0)
    np.testing.assert_allclose(quaternion.t, np.round(T * 1e6) * 1e-6, atol=1e-12)
    assert_same_rotation(quaternion.values, TRUTH_Q, FLOAT32)
    euler = read_log(dataflash, "attitude", Source(topic="ATT"), part="attitude_file")
    assert euler.fields == ("Roll", "Pitch", "Yaw")
    # centidegree rounding: 0.005 deg = 8.7e-5 rad per angle, at most that per component
    assert_same_rotation(euler.values, TRUTH_Q, 1.5e-4)


def test_dataflash_geodetic_position_and_imu_instances(dataflash: Path) -> None:
    position = read_log(dataflash, "position", part="mav_file")
    assert position.topic == "POS"
    assert position.origin is not None
    expected, bound = flat_earth_ned(np.round(LAT * 1e7) * 1e-7, np.round(LON * 1e7) * 1e-7, ALT)
    np.testing.assert_allclose(position.values, expected, atol=bound + 1e-3)
    second = read_log(dataflash, "angular_velocity", Source(instance=1), part="mav_file")
    assert second.instance == 1
    assert second.t.size == T.size
    np.testing.assert_allclose(second.values[:, 0], 1.0)
    accel = read_log(dataflash, "acceleration", part="mav_file")
    np.testing.assert_allclose(accel.values, np.column_stack((-T, 0 * T, 0 * T)), atol=FLOAT32)


def test_dataflash_missing_message_lists_the_messages(dataflash: Path) -> None:
    with pytest.raises(LogError, match="no such topic") as caught:
        read_log(dataflash, "position", Source(topic="XKF1"), part="mav_file")
    assert {"ATT", "IMU", "POS", "XKQ"} <= set(caught.value.available)


# --- MAVLink telemetry ------------------------------------------------------------------------


def _tlog(path: Path, system_shift: bool = False) -> Path:
    ms = np.round(T * 1e3).astype(int)
    messages: list[tuple[float, object]] = []
    for k, time in enumerate(ms):
        received = 1.7e9 + T[k] + 0.003
        messages += [
            (received, mavlink.MAVLink_attitude_message(time, ROLL[k], PITCH[k], YAW[k], 0, 0, 0)),
            (
                received,
                mavlink.MAVLink_attitude_quaternion_message(
                    time, *TRUTH_Q[k], 0, 0, 0, [0, 0, 0, 0]
                ),
            ),
            (
                received,
                mavlink.MAVLink_global_position_int_message(
                    time,
                    round(LAT[k] * 1e7),
                    round(LON[k] * 1e7),
                    round(ALT[k] * 1e3),
                    0,
                    0,
                    0,
                    0,
                    0,
                ),
            ),
            (
                received,
                mavlink.MAVLink_raw_imu_message(
                    time * 1000, 0, 0, -1000, 1000, 2000, -3000, 0, 0, 0
                ),
            ),
        ]
    return write_tlog(path, messages)


@pytest.fixture(scope="module")
def tlog(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _tlog(tmp_path_factory.mktemp("tlog") / "telemetry")


def test_tlog_uses_the_vehicle_clock_and_both_attitudes(tlog: Path) -> None:
    quaternion = read_log(tlog, "attitude", part="attitude_file")
    assert (quaternion.format, quaternion.topic, quaternion.instance) == (
        "tlog",
        "ATTITUDE_QUATERNION",
        1,
    )
    np.testing.assert_allclose(quaternion.t, np.round(T * 1e3) * 1e-3, atol=1e-12)
    assert_same_rotation(quaternion.values, TRUTH_Q, FLOAT32)
    euler = read_log(tlog, "attitude", Source(topic="ATTITUDE"), part="attitude_file")
    assert_same_rotation(euler.values, TRUTH_Q, 4 * FLOAT32)


def test_tlog_position_and_imu_scaling(tlog: Path) -> None:
    position = read_log(tlog, "position", part="mav_file")
    expected, bound = flat_earth_ned(
        np.round(LAT * 1e7) * 1e-7, np.round(LON * 1e7) * 1e-7, np.round(ALT * 1e3) * 1e-3
    )
    np.testing.assert_allclose(position.values, expected, atol=bound + 1e-3)
    rates = read_log(tlog, "angular_velocity", part="attitude_file")
    assert rates.topic == "RAW_IMU"
    np.testing.assert_allclose(rates.values, np.tile([1.0, 2.0, -3.0], (T.size, 1)))
    np.testing.assert_allclose(rates.t, np.round(T * 1e3) * 1e-3, atol=1e-12)
    accel = read_log(tlog, "acceleration", part="attitude_file")
    np.testing.assert_allclose(accel.values[0], [0.0, 0.0, -9.80665])


def test_tlog_unknown_system_and_message_are_named(tlog: Path) -> None:
    with pytest.raises(LogError, match="no ATTITUDE_QUATERNION from system 7") as system:
        read_log(tlog, "attitude", Source(instance=7), part="p")
    assert system.value.available == ("system 1",)
    with pytest.raises(LogError, match="no such message") as message:
        read_log(tlog, "attitude", Source(topic="VFR_HUD"), part="p")
    assert "RAW_IMU" in message.value.available


# --- ROS bags ---------------------------------------------------------------------------------

POSE = "geometry_msgs/msg/PoseStamped"
STAMPS = 1.7e9 + T
ROS_VALUES = np.column_stack((T, 2 * T, 3 * T, TRUTH_Q, 0.1 + 0 * T, 0.2 + 0 * T, 0.3 + 0 * T))
ROS_TOPICS = {
    "/pose": (POSE, ros_messages("pose", STAMPS, ROS_VALUES)),
    "/imu": ("sensor_msgs/msg/Imu", ros_messages("imu", STAMPS, ROS_VALUES)),
    "/tf": ("tf2_msgs/msg/TFMessage", ros_messages("tf", STAMPS, ROS_VALUES)),
}
STAMP_RESOLUTION = 5e-7
"""Float64 resolution of s since 1970 today (2.4e-7 s), with margin."""


def _check_ros(series_path: Path, expected_format: str) -> None:
    attitude = read_log(series_path, "attitude", part="attitude_file")
    assert (attitude.format, attitude.topic, attitude.fields) == (
        expected_format,
        "/pose",
        ("pose.orientation",),
    )
    assert (attitude.ground_axes, attitude.body_axes) == ("ENU", "FLU")
    np.testing.assert_allclose(attitude.t, STAMPS, rtol=0, atol=STAMP_RESOLUTION)
    np.testing.assert_allclose(attitude.values, TRUTH_Q, atol=1e-15)
    position = read_log(series_path, "position", part="mav_file")
    np.testing.assert_allclose(position.values, ROS_VALUES[:, :3], atol=1e-15)


def test_rosbag1_pose_imu_and_tf(tmp_path: Path) -> None:
    bag = write_rosbag1(tmp_path / "flight", ROS_TOPICS)
    _check_ros(bag, "rosbag1")
    rates = read_log(bag, "angular_velocity", part="p")
    assert rates.topic == "/imu"
    np.testing.assert_allclose(rates.values, np.tile([0.1, 0.2, 0.3], (T.size, 1)))
    tf = read_log(bag, "attitude", Source(topic="/tf", child_frame="base_link"), part="p")
    np.testing.assert_allclose(tf.values, TRUTH_Q, atol=1e-15)
    with pytest.raises(LogError, match="child_frame") as frame:
        read_log(bag, "attitude", Source(topic="/tf"), part="p")
    assert frame.value.available == ("base_link", "camera")
    with pytest.raises(LogError, match="holds no angular_velocity"):
        read_log(bag, "angular_velocity", Source(topic="/pose"), part="p")


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_rosbag2_folder_zip_and_single_storage_file(tmp_path: Path, storage: str) -> None:
    folder = write_rosbag2(tmp_path / "bag", {"/pose": ROS_TOPICS["/pose"]}, storage)
    _check_ros(folder, "rosbag2")
    archive = tmp_path / "upload"
    with zipfile.ZipFile(archive, "w") as bundle:
        for member in folder.iterdir():
            bundle.write(member, f"bag/{member.name}")
    _check_ros(archive, "rosbag2")
    single = tmp_path / "upload-storage"
    shutil.copy(next(p for p in folder.iterdir() if p.suffix in (".mcap", ".db3")), single)
    _check_ros(single, "rosbag2")


def test_ros_fields_do_not_apply(tmp_path: Path) -> None:
    bag = write_rosbag1(tmp_path / "flight", {"/pose": ROS_TOPICS["/pose"]})
    with pytest.raises(LogError, match="do not apply to ROS topics"):
        read_log(bag, "position", Source(fields=("x", "y", "z")), part="p")
    with pytest.raises(LogError, match="no angular_velocity topic") as caught:
        read_log(bag, "angular_velocity", part="p")
    assert caught.value.available == (f"/pose ({POSE})",)


def test_ros_messages_without_stamps_take_the_bag_time(tmp_path: Path) -> None:
    unstamped = ros_messages("pose", np.zeros(T.size), ROS_VALUES)
    recorded = [(int(1.7e18 + k * 2e7), message) for k, (_, message) in enumerate(unstamped)]
    bag = write_rosbag1(tmp_path / "flight", {"/pose": (POSE, recorded)})
    series = read_log(bag, "attitude", part="p")
    np.testing.assert_allclose(series.t, STAMPS, rtol=0, atol=STAMP_RESOLUTION)


def test_dataflash_skipped_bytes_are_a_warning(tmp_path: Path, dataflash: Path) -> None:
    data = dataflash.read_bytes()
    formats_end = 4 * 89
    damaged = tmp_path / "damaged"
    damaged.write_bytes(data[:formats_end] + b"\x00\x01\x02garbage" + data[formats_end:])
    series = read_log(damaged, "attitude", part="attitude_file")
    assert series.t.size == T.size
    assert series.warnings == (
        "attitude_file: the DataFlash log has corrupt bytes or records, which pymavlink skipped",
    )
    assert read_log(dataflash, "attitude", part="attitude_file").warnings == ()


def test_ulog_gps_position_in_integer_units(tmp_path: Path) -> None:
    gps = {
        "timestamp": np.round(T * 1e6).astype(np.uint64),
        "lat": np.round(LAT * 1e7).astype(np.int32),
        "lon": np.round(LON * 1e7).astype(np.int32),
        "alt_ellipsoid": np.round(ALT * 1e3).astype(np.int32),
    }
    path = write_ulog(tmp_path / "gps", {"vehicle_gps_position": gps})
    series = read_log(path, "position", part="mav_file")
    assert series.fields == ("lat", "lon", "alt_ellipsoid")
    expected, bound = flat_earth_ned(
        gps["lat"] * 1e-7, gps["lon"] * 1e-7, gps["alt_ellipsoid"] * 1e-3
    )
    np.testing.assert_allclose(series.values, expected, atol=bound)


def test_local_positions_of_the_ekf_and_of_mavlink(tmp_path: Path) -> None:
    ned = np.column_stack((T, -2 * T, 0.5 * T))
    rows = np.column_stack((np.round(T * 1e6), np.zeros(T.size), ned))
    dataflash = write_dataflash(tmp_path / "ekf", [("XKF1", "QBfff", "TimeUS,C,PN,PE,PD", rows)])
    ekf = read_log(dataflash, "position", part="mav_file")
    assert (ekf.topic, ekf.instance, ekf.origin) == ("XKF1", 0, None)
    np.testing.assert_allclose(ekf.values, ned, atol=FLOAT32)
    messages = [
        (1.7e9 + k, mavlink.MAVLink_local_position_ned_message(round(t * 1e3), *p, 0, 0, 0))
        for k, (t, p) in enumerate(zip(T, ned, strict=True))
    ]
    local = read_log(write_tlog(tmp_path / "local", messages), "position", part="mav_file")
    assert (local.topic, local.ground_axes) == ("LOCAL_POSITION_NED", "NED")
    np.testing.assert_allclose(local.values, ned, atol=FLOAT32)
