"""The frame field over HTTP: JSON, the upload form's attitude_file, problems, the figure."""

from __future__ import annotations

import json

import numpy as np
import pytest
from fastapi.testclient import TestClient

import service_checks
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

LEVEL = {
    "mothership": {"position": ["50*t", "0", "100"]},
    "mav": {"position": ["20*cos(t/2)", "20*sin(t/2)", "0"]},
    "time": {"start": 0, "stop": 10, "samples": 41},
}
"""Straight and level at 50 length/time, the MAV circling at 20 in forward-left-up axes."""

REPORT = {"mothership": REPORT_EXAMPLE["mothership"], "mav": REPORT_EXAMPLE["mav"]}
"""The report's bodies on the default time grid."""

QUATERNIONS = {
    "t": [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
    "q": [[0.0, 0.0, float(np.sin(x / 4)), float(np.cos(x / 4))] for x in range(8)],
}
"""A yaw at 0.5 rad/time about GS z, sampled once a time unit."""


def _post(client: TestClient, body: dict) -> dict:
    return service_checks.ok(client.post("/v1/analyses", json=body))


def test_straight_and_level_flight_in_the_flight_path_frame(client: TestClient) -> None:
    no_frame = client.post("/v1/analyses", json=LEVEL)
    service_checks.problem(no_frame, 422, "no-usable-sample")
    body = _post(client, {**LEVEL, "frame": "flight_path"})
    t = np.array(body["time"])
    velocity = np.array(body["mav"]["velocity"]["direct"])
    expected = np.stack([50 - 10 * np.sin(t / 2), 10 * np.cos(t / 2), 0 * t], -1)
    assert np.abs(velocity - expected).max() < 1e-12
    report = body["consistency"]
    assert report["consistent"] is True
    assert report["frame"]["kind"] == "flight_path"
    assert report["frame"]["direct_method"] == "jets"


def test_left_out_frame_adds_nothing_to_the_answer(client: TestClient) -> None:
    assert "frame" not in _post(client, REPORT)["consistency"]
    assert _post(client, {**REPORT, "frame": "frenet"}) == _post(client, REPORT)


@pytest.mark.parametrize(
    "frame",
    [
        {"kind": "bishop", "initial_normal": [0, 0, 1]},
        {"kind": "attitude", "quaternions": QUATERNIONS},
        {
            "kind": "attitude",
            "euler_321": {"t": QUATERNIONS["t"], "angles": [[x / 2, 0, 0] for x in range(8)]},
        },
    ],
)
def test_bishop_and_attitude_answer_with_their_comparison(client: TestClient, frame) -> None:
    body = _post(client, {**REPORT, "frame": frame, "time": {"start": 0, "stop": 6, "samples": 50}})
    report = body["consistency"]
    assert report["consistent"] is True
    assert report["frame"]["kind"] == frame["kind"]
    assert report["frame"]["direct_method"].endswith("stencil")
    assert report["acceleration"]["tolerance"] > 1e-9


@pytest.mark.parametrize(
    ("frame", "field", "slug"),
    [
        ({"kind": "flight_path", "up": [0, 0, 0]}, "frame.up", "invalid-frame"),
        ({"kind": "bishop", "initial_normal": [1, 0, 0]}, "frame.initial_normal", "invalid-frame"),
        ({"kind": "attitude"}, "frame", "invalid-frame"),
        (
            {"kind": "attitude", "quaternions": {**QUATERNIONS, "q": [[0, 0, 0, 2]] * 8}},
            "frame.quaternions.q[0]",
            "invalid-data",
        ),
        ({"kind": "helix"}, "frame", "validation-error"),
    ],
)
def test_unusable_frames_are_problems_naming_the_field(
    client: TestClient, frame, field: str, slug: str
) -> None:
    body = {**LEVEL, "frame": frame}  # R' = (50, 0, 0): an initial normal along x is refused
    errors = service_checks.problem(client.post("/v1/analyses", json=body), 422, slug)
    assert [e["field"] for e in errors] == [field]


def _attitude_file() -> bytes:
    rows = ["t qx qy qz qw"] + [
        " ".join(repr(v) for v in (t, *q))
        for t, q in zip(QUATERNIONS["t"], QUATERNIONS["q"], strict=True)
    ]
    return ("\n".join(rows) + "\n").encode()


def test_uploaded_attitude_file_equals_inline_quaternions(client: TestClient) -> None:
    request = {**REPORT, "frame": "attitude", "time": {"start": 0, "stop": 6, "samples": 30}}
    response = client.post(
        "/v1/analyses/upload",
        data={"request": json.dumps(request)},
        files={"attitude_file": ("attitude.txt", _attitude_file(), "text/plain")},
    )
    uploaded = service_checks.ok(response)
    inline = _post(client, {**request, "frame": {"kind": "attitude", "quaternions": QUATERNIONS}})
    assert uploaded["mav"] == inline["mav"]


def test_a_bad_attitude_file_row_is_named_by_line_and_column(client: TestClient) -> None:
    data = _attitude_file().replace(b"\n2.0 ", b"\n2.0 x", 1)
    request = {**REPORT, "frame": "attitude"}
    response = client.post(
        "/v1/analyses/upload",
        data={"request": json.dumps(request)},
        files={"attitude_file": ("attitude.txt", data, "text/plain")},
    )
    [error] = service_checks.problem(response, 422, "invalid-data")
    assert error["field"] == "attitude_file"
    assert (error["line"], error["column"]) == (4, 2)


def test_frames_figure_draws_the_chosen_frame(client: TestClient) -> None:
    body = {**REPORT, "frame": "bishop", "time": {"start": 0, "stop": 6, "samples": 30}}
    response = client.post("/v1/figures/frames?format=svg&width=500&height=300", json=body)
    assert response.status_code == 200, response.text
    assert b"Bishop (rotation-minimising) frame" in response.content
