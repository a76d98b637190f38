"""Accept: text/csv: one row per sample, one column per scalar, the same numbers."""

from __future__ import annotations

import csv
import io
from typing import Any

import pytest
from fastapi.testclient import TestClient

from unsteady_frames.core.examples import REPORT_SAMPLES
from unsteady_frames.service.outputs.to_csv import column_names
from unsteady_frames.service.outputs.to_json import SERIES
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

CSV = {"accept": "text/csv"}


def rows(text: str) -> list[list[str]]:
    return list(csv.reader(io.StringIO(text)))


@pytest.fixture(scope="module")
def report_csv(client: TestClient) -> list[list[str]]:
    response = client.post("/v1/analyses", json=REPORT_EXAMPLE, headers=CSV)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "text/csv; charset=utf-8; header=present"
    assert "Accept" in response.headers["vary"].split(", ")
    assert response.text.endswith("\r\n")
    return rows(response.text)


@pytest.fixture(scope="module")
def report_json(client: TestClient) -> dict[str, Any]:
    return client.post("/v1/analyses", json=REPORT_EXAMPLE).json()


def test_header_names_every_scalar_with_its_frame(report_csv: list[list[str]]) -> None:
    header = report_csv[0]
    assert header[0] == "time"
    assert header == ["time"] + [name for series in SERIES for name in column_names(series)]
    assert len(header) == len(set(header))
    for name in ("mav.velocity.direct.x", "mav_relative.position.T", "frame_motion.rotation.B.z",
                 "frame_motion.euler_angles.psi", "mothership.frame.binormal.z"):  # fmt: skip
        assert name in header


def test_one_row_per_sample(report_csv: list[list[str]]) -> None:
    assert len(report_csv) == 1 + REPORT_SAMPLES
    assert {len(row) for row in report_csv} == {len(report_csv[0])}


@pytest.mark.parametrize(
    ("column", "path", "component"),
    [
        ("time", ("time",), None),
        ("mav.velocity.direct.x", ("mav", "velocity", "direct"), 0),
        ("mav.acceleration.transport.z", ("mav", "acceleration", "transport"), 2),
        ("mav_relative.frame.normal.N", ("mav_relative", "frame", "normal"), 1),
        ("mothership.torsion", ("mothership", "torsion"), None),
        ("frame_motion.angular_velocity.euler.y", ("frame_motion", "angular_velocity", "euler"), 1),
    ],
)
def test_values_equal_the_json_response(
    report_csv: list[list[str]],
    report_json: dict[str, Any],
    column: str,
    path: tuple[str, ...],
    component: int | None,
) -> None:
    index = report_csv[0].index(column)
    series: Any = report_json
    for key in path:
        series = series[key]
    for row, value in zip(report_csv[1:], series, strict=True):
        expected = value if component is None else value[component]
        assert float(row[index]) == expected  # shortest round-trip repr both ways


def test_rotation_columns_are_rows_of_g(
    report_csv: list[list[str]], report_json: dict[str, Any]
) -> None:
    header = report_csv[0]
    g = report_json["frame_motion"]["rotation"][7]
    assert float(report_csv[8][header.index("frame_motion.rotation.N.x")]) == g[1][0]
    assert float(report_csv[8][header.index("frame_motion.rotation.T.z")]) == g[0][2]


def test_include_applies_to_csv(client: TestClient) -> None:
    body = {**REPORT_EXAMPLE, "include": ["mothership"]}
    table = rows(client.post("/v1/analyses", json=body, headers=CSV).text)
    assert table[0][0] == "time"
    assert all(name.startswith("mothership.") for name in table[0][1:])
    assert len(table[0]) == 1 + 3 * 3 + 5 + 3 * 3


def test_consistency_alone_gives_the_time_column(client: TestClient) -> None:
    body = {**REPORT_EXAMPLE, "time": {"values": [0, 1]}, "include": ["consistency"]}
    text = client.post("/v1/analyses", json=body, headers=CSV).text
    assert text == "time\r\n0.0\r\n1.0\r\n"


def test_undefined_values_are_empty_cells(client: TestClient) -> None:
    body = {
        "mothership": {"position": ["t", "t**3", "0"]},
        "mav": {"position": ["1", "0", "0"]},
        "time": {"start": -1, "stop": 1, "samples": 5},
        "include": ["mothership"],
    }
    table = rows(client.post("/v1/analyses", json=body, headers=CSV).text)
    header, middle = table[0], table[3]  # t = 0: inflection, no normal
    assert middle[header.index("time")] == "0.0"
    assert middle[header.index("mothership.frame.normal.x")] == ""
    assert middle[header.index("mothership.torsion")] == ""
    assert middle[header.index("mothership.frame.tangent.x")] == "1.0"


@pytest.mark.parametrize(
    ("accept", "media_type"),
    [
        (None, "application/json"),
        ("*/*", "application/json"),
        ("text/*", "text/csv; charset=utf-8; header=present"),
        ("application/json;q=0.5, text/csv", "text/csv; charset=utf-8; header=present"),
        ("text/csv;q=0.2, application/*;q=0.3", "application/json"),
        ("text/html, */*;q=0.1", "application/json"),
    ],
)
def test_accept_header_chooses_the_format(
    client: TestClient, accept: str | None, media_type: str
) -> None:
    headers = {} if accept is None else {"accept": accept}
    body = {**REPORT_EXAMPLE, "time": {"values": [0, 1]}, "include": ["time"]}
    response = client.post("/v1/analyses", json=body, headers=headers)
    assert response.status_code == 200
    assert response.headers["content-type"] == media_type
