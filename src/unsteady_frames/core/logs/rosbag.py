"""ROS 1 and ROS 2 bags, read with rosbags' ``AnyReader``.

REP 103 frames: ENU (ground) and FLU (body).  ROS quaternions are x, y, z, w; they become w, x, y,
z here, once.  The time of a record is its ``header.stamp`` (ROS time, s and ns), the time of the
measurement; where every stamp of the series is zero, the time the bag recorded the message.
A bag without embedded message definitions (older ROS 2 ``.db3``) is read with the standard
definitions of rosbags' latest type store.

===================  ==========================================================================
quantity             message types, preferred first (the first topic of the first type is read)
===================  ==========================================================================
attitude             PoseStamped, Odometry, Imu (``orientation``), TFMessage (``child_frame``)
position             PoseStamped, Odometry, TFMessage (``child_frame``)
angular_velocity     Imu (``angular_velocity``)
acceleration         Imu (``linear_acceleration``)
===================  ==========================================================================
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from operator import attrgetter
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.interfaces import Connection
from rosbags.typesys import Stores, get_typestore

from unsteady_frames.core.logs.columns import stream_table
from unsteady_frames.core.logs.errors import LogError
from unsteady_frames.core.logs.model import Quantity, RawSeries, Source

POSE = "geometry_msgs/msg/PoseStamped"
ODOMETRY = "nav_msgs/msg/Odometry"
IMU = "sensor_msgs/msg/Imu"
TF = "tf2_msgs/msg/TFMessage"

TYPES: dict[Quantity, tuple[str, ...]] = {
    "attitude": (POSE, ODOMETRY, IMU, TF),
    "position": (POSE, ODOMETRY, TF),
    "angular_velocity": (IMU,),
    "acceleration": (IMU,),
}
"""The message types each quantity is read from, preferred first."""

_Part = Callable[[Any], Any]
_PARTS: dict[tuple[Quantity, str], tuple[_Part, tuple[str, ...]]] = {
    ("attitude", POSE): (lambda m: m.pose.orientation, ("pose.orientation",)),
    ("attitude", ODOMETRY): (lambda m: m.pose.pose.orientation, ("pose.pose.orientation",)),
    ("attitude", IMU): (lambda m: m.orientation, ("orientation",)),
    ("attitude", TF): (lambda m: m.transform.rotation, ("transform.rotation",)),
    ("position", POSE): (lambda m: m.pose.position, ("pose.position",)),
    ("position", ODOMETRY): (lambda m: m.pose.pose.position, ("pose.pose.position",)),
    ("position", TF): (lambda m: m.transform.translation, ("transform.translation",)),
    ("angular_velocity", IMU): (lambda m: m.angular_velocity, ("angular_velocity",)),
    ("acceleration", IMU): (lambda m: m.linear_acceleration, ("linear_acceleration",)),
}
"""(quantity, type) -> the message's part that holds the values, and that part's name."""

_COMPONENTS: dict[Quantity, tuple[str, ...]] = {
    "attitude": ("w", "x", "y", "z"),
    "position": ("x", "y", "z"),
    "angular_velocity": ("x", "y", "z"),
    "acceleration": ("x", "y", "z"),
}
"""The part's components, in the order of the values (quaternions scalar first)."""


def read_rosbag(path: Path, quantity: Quantity, source: Source, *, part: str) -> RawSeries:
    """Read ``quantity`` from the ROS 1 or ROS 2 bag at ``path`` (a name its storage needs).

    ``source.topic`` is a ROS topic and ``source.child_frame`` the frame followed in a
    ``TFMessage``; ``fields`` and ``instance`` do not apply.  ``part`` names the file in errors.
    Times are in s of ROS time, values in ENU and FLU.
    """
    if source.fields is not None or source.instance is not None:
        raise LogError(
            "source.fields and source.instance do not apply to ROS topics",
            part=part,
            topic=source.topic,
            expected="a topic (and child_frame for tf2_msgs/TFMessage)",
        )
    with AnyReader([path], default_typestore=get_typestore(Stores.LATEST)) as reader:
        connection = _connection(reader.connections, quantity, source.topic, part)
        pick, name = _PARTS[(quantity, connection.msgtype)]
        components = attrgetter(*_COMPONENTS[quantity])
        table = stream_table(
            _records(reader, connection, source.child_frame, part),
            lambda record: (*record[:3], *components(pick(record[3]))),
            3 + len(_COMPONENTS[quantity]),
        )
    stamped = np.any(table[:, :2])
    t = table[:, 0] + table[:, 1] * 1e-9 if stamped else table[:, 2] * 1e-9
    return RawSeries(
        t=t,
        values=table[:, 3:],
        topic=connection.topic,
        instance=None,
        fields=name,
        ground_axes="ENU",
        body_axes="FLU",
    )


def _connection(
    connections: list[Connection], quantity: Quantity, topic: str | None, part: str
) -> Connection:
    accepted = TYPES[quantity]
    listed = (f"{c.topic} ({c.msgtype})" for c in connections)
    if topic is not None:
        named = [c for c in connections if c.topic == topic]
        if not named:
            raise LogError("no such topic in the bag", part=part, topic=topic, available=listed)
        if named[0].msgtype not in accepted:
            raise LogError(
                f"{named[0].msgtype} holds no {quantity}",
                part=part,
                topic=topic,
                expected=" or ".join(accepted),
            )
        return named[0]
    for message_type in accepted:
        typed = sorted((c for c in connections if c.msgtype == message_type), key=lambda c: c.topic)
        if typed:
            return typed[0]
    raise LogError(
        f"no {quantity} topic in the bag",
        part=part,
        expected=" or ".join(accepted),
        available=listed,
    )


def _records(
    reader: AnyReader, connection: Connection, child_frame: str | None, part: str
) -> Iterator[tuple[int, int, int, Any]]:
    """Yield (stamp s, stamp ns, bag time in ns, the message or the named transform)."""
    frames: set[str] = set()
    for _, time, raw in reader.messages(connections=[connection]):
        message: Any = reader.deserialize(raw, connection.msgtype)
        if connection.msgtype != TF:
            yield message.header.stamp.sec, message.header.stamp.nanosec, time, message
            continue
        for transform in message.transforms:
            frames.add(transform.child_frame_id)
            if transform.child_frame_id == child_frame:
                stamp = transform.header.stamp
                yield stamp.sec, stamp.nanosec, time, transform
    if connection.msgtype == TF and child_frame not in frames:
        raise LogError(
            "name the transform's child frame in source.child_frame"
            if child_frame is None
            else f"no transform to child frame {child_frame!r}",
            part=part,
            topic=connection.topic,
            available=frames,
        )
