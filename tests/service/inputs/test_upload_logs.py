"""Flight logs through POST /v1/analyses/upload: ULog, tlog and ROS 2 bag parts, sources, limits."""

from __future__ import annotations

import json
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient
from numpy.typing import NDArray
from pymavlink.dialects.v20 import ardupilotmega as mavlink
from scipy.spatial.transform import Rotation

import service_checks
from log_writers import ros_messages, write_rosbag2, write_tlog, write_ulog
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.inputs.log_parts import TEMP_PREFIX
from unsteady_frames.service.ops.settings import Settings

US = np.arange(0, 6_000_001, 50_000, dtype=np.uint64)
"""Sample times in us: 0 to 6 s every 50 ms (121 samples)."""
T = US.astype(np.float64) / 1e6

_ANGLES = np.column_stack((0.3 * T, 0.05 * T, 0.1 * np.sin(T)))
Q = np.roll(Rotation.from_euler("ZYX", _ANGLES).as_quat(), 1, axis=1).astype(np.float32)
"""Body-to-ground quaternions, w x y z, as a log stores them (float32)."""

XYZ = np.column_stack((np.cos(T), np.sin(2 * T), np.cos(2 * T))).astype(np.float32)
"""The report's MAV components, as a log stores them (float32)."""

FORMATS = {"ulog": "ulog", "tlog": "tlog", "mcap": "rosbag2"}
AXES = {"ulog": "NED", "tlog": "NED", "mcap": "ENU"}
GRID = {"start": 0.5, "stop": 5.5, "samples": 30}
ATTITUDE_FRAME = {"kind": "attitude", "scalar_first": True}


def _table(t: NDArray[np.float64], values: NDArray) -> bytes:
    rows = [
        " ".join(repr(float(v)) for v in (time, *row)) for time, row in zip(t, values, strict=True)
    ]
    return ("\n".join(rows) + "\n").encode()


def _ulog(path: Path) -> bytes:
    topics = {
        "vehicle_attitude": {"timestamp": US, **{f"q[{i}]": Q[:, i] for i in range(4)}},
        "vehicle_local_position": {
            "timestamp": US,
            **dict(zip("xyz", XYZ.T, strict=True)),
            "xy_global": np.zeros(US.size, dtype=np.uint8),  # no reference: origin null
            **{name: np.zeros(US.size) for name in ("ref_lat", "ref_lon")},
            "ref_alt": np.zeros(US.size, dtype=np.float32),
        },
    }
    return write_ulog(path / "flight.ulg", topics).read_bytes()


def _tlog(path: Path) -> bytes:
    messages = [
        (
            float(t),
            mavlink.MAVLink_attitude_quaternion_message(
                round(t * 1000), *(float(v) for v in q), 0, 0, 0, [0, 0, 0, 0]
            ),
        )
        for t, q in zip(T, Q, strict=True)
    ]
    return write_tlog(path / "flight.tlog", messages).read_bytes()


def _mcap(path: Path) -> bytes:
    values = np.column_stack((XYZ, Q)).astype(np.float64)
    topics = {"/pose": ("geometry_msgs/msg/PoseStamped", ros_messages("pose", T, values))}
    folder = write_rosbag2(path / "bag", topics, "mcap")
    return next(folder.glob("*.mcap")).read_bytes()


def _numbers(value: Any) -> NDArray[np.float64]:
    """Every number of a JSON value, depth first (None as nan)."""
    if isinstance(value, dict):
        parts = [_numbers(value[key]) for key in sorted(value)]
    elif isinstance(value, list):
        parts = [_numbers(item) for item in value]
    elif isinstance(value, bool) or isinstance(value, str):
        return np.empty(0)
    else:
        return np.array([np.nan if value is None else float(value)])
    return np.concatenate(parts) if parts else np.empty(0)


def _close(got: Any, want: Any) -> bool:
    np.testing.assert_allclose(_numbers(got), _numbers(want), rtol=1e-6, atol=1e-9)
    return True


def _upload(client: TestClient, request: dict[str, Any], **files: bytes) -> Any:
    parts = {name: (name, data, "application/octet-stream") for name, data in files.items()}
    return client.post("/v1/analyses/upload", data={"request": json.dumps(request)}, files=parts)


def _leftovers() -> list[str]:
    prefixes = (TEMP_PREFIX, "unsteady-frames-log-")
    return [p.name for p in Path(tempfile.gettempdir()).iterdir() if p.name.startswith(prefixes)]


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    folder = tmp_path_factory.mktemp("logs")
    return {"ulog": _ulog(folder), "tlog": _tlog(folder), "mcap": _mcap(folder)}


@pytest.mark.parametrize("kind", ["ulog", "tlog", "mcap"])
def test_attitude_log_equals_the_same_quaternions_as_text(
    client: TestClient, logs: dict[str, bytes], kind: str
) -> None:
    before = _leftovers()
    request = {
        "mothership": {"position": list(REPORT_MOTHERSHIP)},
        "mav": {"position": list(REPORT_MAV)},
        "frame": ATTITUDE_FRAME,
        "time": GRID,
    }
    from_log = service_checks.ok(_upload(client, request, attitude_file=logs[kind]))
    text = _table(T, Q.astype(np.float64))
    from_text = service_checks.ok(_upload(client, request, attitude_file=text))
    log = from_log["consistency"]["frame"]["attitude"].pop("log")
    assert (log["format"], log["ground_axes"], log["unit"]) == (FORMATS[kind], AXES[kind], "1")
    assert "log" not in from_text["consistency"]["frame"]["attitude"]
    got, want = _numbers(from_log["mav"]), _numbers(from_text["mav"])
    assert got.size == want.size > 100
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-9, equal_nan=True)
    assert _leftovers() == before


@pytest.mark.parametrize("kind", ["ulog", "mcap"])
def test_mav_position_log_equals_the_same_positions_as_text(
    client: TestClient, logs: dict[str, bytes], kind: str
) -> None:
    request = {"mothership": {"position": list(REPORT_MOTHERSHIP)}, "time": GRID}
    from_log = service_checks.ok(_upload(client, request, mav_file=logs[kind]))
    from_text = service_checks.ok(_upload(client, request, mav_file=_table(T, XYZ)))
    log = from_log["fit"]["mav"].pop("log")
    assert (log["format"], log["ground_axes"], log["unit"]) == (FORMATS[kind], AXES[kind], "m")
    assert log["topic"] == {"ulog": "vehicle_local_position", "mcap": "/pose"}[kind]
    assert "log" not in from_text["fit"]["mav"]
    assert _close(from_log["fit"], from_text["fit"])
    got, want = _numbers(from_log["mav"]), _numbers(from_text["mav"])
    assert got.size == want.size > 100
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-9, equal_nan=True)


def test_a_window_in_sources_is_applied(client: TestClient, logs: dict[str, bytes]) -> None:
    request = {
        "mothership": {"position": list(REPORT_MOTHERSHIP)},
        "time": GRID,
        "sources": {"mav_file": {"topic": "vehicle_local_position", "start": 0.425, "stop": 5.575}},
    }
    from_log = service_checks.ok(_upload(client, request, mav_file=logs["ulog"]))
    inside = (T >= 0.425) & (T <= 5.575)
    text = _table(T[inside], XYZ[inside])
    plain = {key: value for key, value in request.items() if key != "sources"}
    from_text = service_checks.ok(_upload(client, plain, mav_file=text))
    np.testing.assert_allclose(
        _numbers(from_log["mav"]), _numbers(from_text["mav"]), rtol=1e-6, atol=1e-9, equal_nan=True
    )


def test_a_wrong_topic_is_422_naming_it_and_the_logs_topics(
    client: TestClient, logs: dict[str, bytes]
) -> None:
    request = {
        "mothership": {"position": list(REPORT_MOTHERSHIP)},
        "mav": {"position": list(REPORT_MAV)},
        "frame": "attitude",
        "sources": {"attitude_file": {"topic": "vehicle_attitude_groundtruth"}},
    }
    response = _upload(client, request, attitude_file=logs["ulog"])
    [error] = service_checks.problem(response, 422, "invalid-data")
    assert error["field"] == "attitude_file"
    assert "vehicle_attitude_groundtruth" in error["message"]
    assert "vehicle_attitude" in error["message"].split("the log has")[1]
    assert "vehicle_local_position" in error["message"]


def test_a_truncated_log_is_422_naming_the_part(client: TestClient, logs: dict[str, bytes]) -> None:
    request = {"mothership": {"position": list(REPORT_MOTHERSHIP)}}
    response = _upload(client, request, mav_file=logs["ulog"][:300])
    [error] = service_checks.problem(response, 422, "invalid-data")
    assert error["field"] == "mav_file"


def test_sources_are_validated_and_need_a_log_part(
    client: TestClient, logs: dict[str, bytes]
) -> None:
    request = {
        "mothership": {"position": list(REPORT_MOTHERSHIP)},
        "sources": {"mav_file": {"start": 3, "stop": 1}},
    }
    response = _upload(client, request, mav_file=logs["ulog"])
    [error] = service_checks.problem(response, 422, "validation-error")
    assert error["field"].startswith("request.sources.mav_file")
    request["sources"] = {"mav_file": {"topic": "vehicle_local_position"}}
    response = _upload(client, request, mav_file=_table(T, XYZ))
    [error] = service_checks.problem(response, 422, "validation-error")
    assert error["field"] == "request.sources.mav_file"


@pytest.fixture(scope="module")
def small_logs(wait_ready: Callable[[TestClient], None]) -> Iterator[TestClient]:
    """Yield an app whose logs are limited to 3000 bytes, data files to 6000."""
    settings = Settings(max_upload_bytes=6000, max_log_bytes=3000)
    with TestClient(create_app(settings)) as test_client:
        wait_ready(test_client)
        yield test_client


def test_a_log_over_the_log_limit_is_413_naming_the_part(
    small_logs: TestClient, logs: dict[str, bytes]
) -> None:
    assert len(logs["ulog"]) > 3000
    request = {"mothership": {"position": list(REPORT_MOTHERSHIP)}}
    response = _upload(small_logs, request, mav_file=logs["ulog"])
    [error] = service_checks.problem(response, 413, "file-too-large")
    assert error["field"] == "mav_file"
    assert "UNSTEADY_FRAMES_MAX_LOG_BYTES" in error["message"]


def test_a_log_over_the_data_file_limit_is_read(
    wait_ready: Callable[[TestClient], None], logs: dict[str, bytes]
) -> None:
    settings = Settings(max_upload_bytes=2000)
    assert len(logs["ulog"]) > 2000
    with TestClient(create_app(settings)) as client:
        wait_ready(client)
        request = {"mothership": {"position": list(REPORT_MOTHERSHIP)}, "time": GRID}
        service_checks.ok(_upload(client, request, mav_file=logs["ulog"]))
