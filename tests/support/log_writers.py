"""Small flight logs written with each format's own library, from known series (for the tests).

Each writer takes times in s and the values of one or more topics and writes a log of a few kB:
ULog with pyulog's ``ULog.write_ulog``, DataFlash with records packed by pymavlink's ``DFFormat``,
telemetry logs with pymavlink's MAVLink packer, ROS bags with rosbags' writers.
"""

from __future__ import annotations

import struct
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from pymavlink import DFReader
from pymavlink.dialects.v20 import ardupilotmega as mavlink
from pyulog import ULog
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore

Columns = Mapping[str, NDArray[np.float64]]

_ULOG_TYPES = {
    np.dtype(np.uint64): "uint64_t",
    np.dtype(np.float32): "float",
    np.dtype(np.float64): "double",
    np.dtype(np.uint8): "uint8_t",
    np.dtype(np.int32): "int32_t",
}


def write_ulog(path: Path, topics: Mapping[str, Mapping[str, NDArray]], multi_id: int = 0) -> Path:
    """Write a ULog whose topics hold the given columns (``timestamp`` in us, uint64, first)."""
    log = ULog(None)
    log._start_timestamp = 0
    for msg_id, (name, columns) in enumerate(topics.items()):
        fields = ";".join(f"{_ULOG_TYPES[v.dtype]} {k}" for k, v in columns.items()) + ";"
        text = f"{name}:{fields}".encode()
        log._message_formats[name] = ULog.MessageFormat(text, None)
        added = ULog._MessageAddLogged(
            struct.pack("<BH", multi_id, msg_id) + name.encode(), None, log._message_formats
        )
        table = np.empty(len(columns["timestamp"]), dtype=added.dtype)
        for key, values in columns.items():
            table[key] = values
        added.buffer = bytearray(table.tobytes())
        log._data_list.append(ULog.Data(added))
    log.write_ulog(str(path))
    return path


FMT = DFReader.DFFormat(0x80, "FMT", 89, "BBnNZ", "Type,Length,Name,Format,Columns")


_NUMPY_OF_STRUCT = {
    "Q": "<u8",
    "B": "u1",
    "h": "<i2",
    "H": "<u2",
    "i": "<i4",
    "I": "<u4",
    "f": "<f4",
    "d": "<f8",
}


def write_dataflash(path: Path, messages: Sequence[tuple[str, str, str, NDArray]]) -> Path:
    """Write a DataFlash log: each message is (name, format, columns, rows in record order).

    Rows hold the values as stored (centidegrees for ``c`` fields, 1e-7 degrees for ``L``).  The
    FMT records come first, then each message's records as one block (DataFlash allows any order
    of types; within a type, times increase).
    """
    blocks = []
    for type_id, (name, fmt, columns, rows) in enumerate(messages, start=0x81):
        dfformat = DFReader.DFFormat(type_id, name, 0, fmt, columns)
        length = struct.calcsize(dfformat.msg_struct) + 3
        blocks.insert(
            0,
            b"\xa3\x95\x80"
            + struct.pack(
                FMT.msg_struct, type_id, length, name.encode(), fmt.encode(), columns.encode()
            ),
        )
        dtype = [("head", "V2"), ("type", "u1")] + [
            (f"f{k}", _NUMPY_OF_STRUCT[char]) for k, char in enumerate(dfformat.msg_struct[1:])
        ]
        table = np.zeros(len(rows), dtype=dtype)
        table["head"] = np.void(b"\xa3\x95")
        table["type"] = type_id
        for k in range(len(dfformat.msg_struct) - 1):
            table[f"f{k}"] = rows[:, k]
        blocks.append(table.tobytes())
    path.write_bytes(b"".join(blocks))
    return path


def write_tlog(path: Path, messages: Sequence[tuple[float, object]]) -> Path:
    """Write a telemetry log: (ground-station receive time in s, MAVLink message) in order."""
    packer = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    chunks = [
        struct.pack(">Q", int(time * 1e6)) + message.pack(packer) for time, message in messages
    ]
    path.write_bytes(b"".join(chunks))
    return path


TYPESTORE = get_typestore(Stores.ROS2_HUMBLE)


def ros_messages(kind: str, t: NDArray, values: NDArray) -> list[tuple[int, object]]:
    """Return (ns, message) of a PoseStamped, Odometry or Imu series (values: xyz, wxyz)."""
    types = TYPESTORE.types
    Time, Header = types["builtin_interfaces/msg/Time"], types["std_msgs/msg/Header"]
    Point, Quaternion = types["geometry_msgs/msg/Point"], types["geometry_msgs/msg/Quaternion"]
    Vector3 = types["geometry_msgs/msg/Vector3"]
    out = []
    for time, row in zip(t, values, strict=True):
        ns = round(time * 1e9)
        header = Header(stamp=Time(sec=ns // 10**9, nanosec=ns % 10**9), frame_id="map")
        position, w, x, y, z = Point(x=row[0], y=row[1], z=row[2]), *row[3:7]
        orientation = Quaternion(x=x, y=y, z=z, w=w)
        if kind == "pose":
            pose = types["geometry_msgs/msg/Pose"](position=position, orientation=orientation)
            out.append((ns, types["geometry_msgs/msg/PoseStamped"](header=header, pose=pose)))
        elif kind == "imu":
            covariances = {
                f"{name}_covariance": np.zeros(9)
                for name in ("orientation", "angular_velocity", "linear_acceleration")
            }
            imu = types["sensor_msgs/msg/Imu"](
                header=header,
                orientation=orientation,
                angular_velocity=Vector3(x=row[7], y=row[8], z=row[9]),
                linear_acceleration=Vector3(x=row[0], y=row[1], z=row[2]),
                **covariances,
            )
            out.append((ns, imu))
        else:
            transform = types["geometry_msgs/msg/Transform"](
                translation=Vector3(x=row[0], y=row[1], z=row[2]), rotation=orientation
            )
            stamped = types["geometry_msgs/msg/TransformStamped"](
                header=header, child_frame_id="base_link", transform=transform
            )
            other = types["geometry_msgs/msg/TransformStamped"](
                header=header, child_frame_id="camera", transform=transform
            )
            out.append((ns, types["tf2_msgs/msg/TFMessage"](transforms=[other, stamped])))
    return out


def write_rosbag1(path: Path, topics: Mapping[str, tuple[str, list[tuple[int, object]]]]) -> Path:
    """Write a ROS 1 bag: topic -> (message type, [(ns, message)])."""
    with Writer1(path) as writer:
        for topic, (msgtype, messages) in topics.items():
            connection = writer.add_connection(topic, msgtype, typestore=TYPESTORE)
            for ns, message in messages:
                writer.write(connection, ns, TYPESTORE.serialize_ros1(message, msgtype))
    return path


def write_rosbag2(
    path: Path, topics: Mapping[str, tuple[str, list[tuple[int, object]]]], storage: str
) -> Path:
    """Write a ROS 2 bag folder (``storage`` "mcap" or "sqlite3"): topic -> (type, messages)."""
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer2(path, version=8, storage_plugin=plugin) as writer:
        for topic, (msgtype, messages) in topics.items():
            connection = writer.add_connection(topic, msgtype, typestore=TYPESTORE)
            for ns, message in messages:
                writer.write(connection, ns, TYPESTORE.serialize_cdr(message, msgtype))
    return path
