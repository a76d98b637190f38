"""Accept: application/vnd.apache.arrow.stream: the CSV's columns, read back with pyarrow."""

from __future__ import annotations

from typing import Any

import numpy as np
import pyarrow as pa
import pytest
from fastapi.testclient import TestClient

from unsteady_frames.core.examples import REPORT_SAMPLES
from unsteady_frames.service.outputs.to_csv import column_names
from unsteady_frames.service.outputs.to_json import SERIES
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

ARROW = "application/vnd.apache.arrow.stream"

CIRCLE = {
    # Planar: B is parallel to k at every sample, so phi, psi and the Euler rates are null.
    "mothership": {"position": ["3*cos(t)", "3*sin(t)", "0"]},
    "mav": {"position": ["0", "1", "0"]},
    "time": {"start": 0, "stop": 6, "samples": 40},
}


def read_arrow(body: bytes) -> pa.Table:
    return pa.ipc.open_stream(body).read_all()


def json_columns(document: dict[str, Any]) -> dict[str, np.ndarray]:
    """Every scalar series of a JSON answer as float columns named as in the CSV (NaN: null)."""
    count = len(document["time"])
    columns = {"time": np.asarray(document["time"], dtype=float)}
    for series in SERIES:
        node: Any = document
        for key in series.path:
            node = node.get(key) if isinstance(node, dict) else None
        if node is None:
            continue
        width = max(len(series.labels), 1)
        table = np.full((count, width), np.nan)
        for row, value in enumerate(node):
            if value is not None:
                flat = np.ravel(np.asarray(value, dtype=object))
                table[row] = [np.nan if item is None else item for item in flat]
        for index, name in enumerate(column_names(series)):
            columns[name] = table[:, index]
    return columns


def assert_same(arrow: pa.Table, document: dict[str, Any]) -> None:
    expected = json_columns(document)
    assert arrow.column_names == list(expected)
    for name, values in expected.items():
        column = arrow.column(name)
        assert column.type == pa.float64(), name
        got = column.to_numpy(zero_copy_only=False)  # nulls come out as NaN
        np.testing.assert_array_equal(got, values, err_msg=name)
        assert column.null_count == int(np.isnan(values).sum()), name


@pytest.mark.parametrize("body", [REPORT_EXAMPLE, CIRCLE], ids=["report", "circle"])
def test_arrow_stream_holds_the_json_numbers_exactly(
    client: TestClient, body: dict[str, Any]
) -> None:
    response = client.post("/v1/analyses", json=body, headers={"accept": ARROW})
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == ARROW
    assert "Accept" in response.headers["vary"].split(", ")
    document = client.post("/v1/analyses", json=body).json()
    assert_same(read_arrow(response.content), document)


def test_undefined_values_are_nulls_not_nan(client: TestClient) -> None:
    response = client.post("/v1/analyses", json=CIRCLE, headers={"accept": ARROW})
    table = read_arrow(response.content)
    phi = table.column("frame_motion.euler_angles.phi")
    assert phi.null_count == CIRCLE["time"]["samples"]  # type: ignore[index]
    assert table.column("mav.position.x").null_count == 0


def test_columns_are_the_csv_columns_and_include_applies(client: TestClient) -> None:
    body = {**REPORT_EXAMPLE, "include": ["mav"]}
    arrow = client.post("/v1/analyses", json=body, headers={"accept": ARROW})
    csv = client.post("/v1/analyses", json=body, headers={"accept": "text/csv"})
    table = read_arrow(arrow.content)
    assert table.column_names == csv.text.split("\r\n")[0].split(",")
    assert table.num_rows == REPORT_SAMPLES
    assert not any(name.startswith("mothership.") for name in table.column_names)


def test_json_stays_the_default_and_q_values_choose(client: TestClient) -> None:
    preferred = f"application/json;q=0.5, {ARROW}"
    assert (
        client.post("/v1/analyses", json=REPORT_EXAMPLE, headers={"accept": preferred}).headers[
            "content-type"
        ]
        == ARROW
    )
    default = client.post("/v1/analyses", json=REPORT_EXAMPLE, headers={"accept": "*/*"})
    assert default.headers["content-type"].startswith("application/json")


def test_not_acceptable_names_arrow(client: TestClient) -> None:
    response = client.post("/v1/analyses", json=REPORT_EXAMPLE, headers={"accept": "text/html"})
    assert response.status_code == 406
    assert ARROW in response.json()["detail"]
