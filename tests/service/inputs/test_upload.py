"""POST /v1/analyses/upload: data files as multipart parts, errors with line and column."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest
from fastapi.testclient import TestClient
from numpy.polynomial import Polynomial

import service_checks
from service_checks import ok
from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.examples import (
    REPORT_MAV,
    REPORT_MOTHERSHIP,
    REPORT_TIME_START,
    REPORT_TIME_STOP,
)
from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.settings import Settings

URL = "/v1/analyses/upload"
MAV_DATA = Path(__file__).resolve().parents[3] / "examples" / "mav_data.txt"
NOISE_SIGMA = 0.01
"""The noise of examples/mav_data.txt (scripts/make_mav_data.py)."""

MOTHERSHIP = {"position": list(REPORT_MOTHERSHIP)}
MAV = {"position": list(REPORT_MAV)}


def table(t: np.ndarray, position: np.ndarray, separator: str = " ") -> bytes:
    """Rows ``t x1 x2 x3`` with every float in round-trip form (a file equal to the JSON)."""
    rows = np.column_stack([t, position])
    return "".join(separator.join(repr(float(v)) for v in row) + "\n" for row in rows).encode()


def report_mothership(t: np.ndarray) -> np.ndarray:
    return np.column_stack([t * np.cos(t), t * np.sin(2 * t), t])


def upload(
    client: TestClient,
    request: dict[str, Any] | str | None = None,
    headers: dict[str, str] | None = None,
    **files: bytes,
) -> httpx.Response:
    data = {} if request is None else {"request": request if isinstance(request, str)
                                       else json.dumps(request)}  # fmt: skip
    parts = {name: (f"{name}.txt", content, "text/plain") for name, content in files.items()}
    return client.post(URL, data=data, files=parts, headers=headers)


def problem(response: httpx.Response, status: int, slug: str) -> list[dict[str, Any]]:
    return service_checks.problem(response, status, slug, instance=URL)


@pytest.fixture(scope="module")
def mav_data() -> bytes:
    return MAV_DATA.read_bytes()


# ----------------------------------------------------------------------------
# the same numbers as inline JSON


def test_upload_and_inline_json_give_the_same_numbers(client: TestClient, mav_data: bytes) -> None:
    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 150)
    mothership_file = table(t, report_mothership(t), separator=",")
    fit = {"method": "spline"}
    uploaded = ok(
        upload(
            client,
            {"mav": {"fit": fit}},
            mav_file=mav_data,
            mothership_file=mothership_file,
        )
    )
    mav, mothership = read_columnar(mav_data), read_columnar(mothership_file)
    inline = {
        "mothership": {"samples": {"t": mothership.t.tolist(),
                                   "position": mothership.position.tolist()}},
        "mav": {"samples": {"t": mav.t.tolist(), "position": mav.position.tolist()}, "fit": fit},
    }  # fmt: skip
    response = client.post("/v1/analyses", json=inline)
    assert response.status_code == 200, response.text
    # Every series, the consistency report and the fit report, to the last bit.
    assert uploaded == response.json()
    assert list(uploaded["fit"]) == ["mothership", "mav"]
    assert uploaded["time"] == mav.t.tolist()  # no time given: the MAV data's times


def test_uploaded_mothership_equals_inline_samples(client: TestClient) -> None:
    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 80)
    position = report_mothership(t)
    request = {"mav": MAV, "mothership": {"fit": {"degree": [9, 14, 1]}}}
    uploaded = ok(upload(client, request, mothership_file=table(t, position, separator="\t")))
    samples = {"t": t.tolist(), "position": position.tolist()}
    inline = {"mav": MAV, "mothership": {"samples": samples, "fit": {"degree": [9, 14, 1]}}}
    assert uploaded == ok(client.post("/v1/analyses", json=inline))
    degrees = [c["degree"] for c in uploaded["fit"]["mothership"]["components"]]
    assert degrees == [9, 14, 1]


# ----------------------------------------------------------------------------
# examples/mav_data.txt with the report's degrees, "auto" and a spline


def _residual_rms(t: np.ndarray, y: np.ndarray, degree: int) -> float:
    return float(np.sqrt(np.mean((y - Polynomial.fit(t, y, degree)(t)) ** 2)))


def test_example_with_the_reports_degrees(client: TestClient, mav_data: bytes) -> None:
    request = {"mothership": MOTHERSHIP, "mav": {"fit": {"degree": [4, 7, 2]}}}
    components = ok(upload(client, request, mav_file=mav_data))["fit"]["mav"]["components"]
    samples = read_columnar(mav_data)
    assert [c["degree"] for c in components] == [4, 7, 2]
    for j, component in enumerate(components):
        assert component["method"] == "polynomial"
        assert component["selection"] is None
        rms = _residual_rms(samples.t, samples.position[:, j], component["degree"])
        assert component["rms_residual"] == pytest.approx(rms, rel=1e-12)
        assert 0 <= component["r_squared"] <= 1
    # A quadratic cannot follow cos 2t over two periods: the fit report says so.
    assert components[2]["r_squared"] < 0.2 < 0.99 < components[0]["r_squared"]


def test_example_with_automatic_degrees(client: TestClient, mav_data: bytes) -> None:
    request = {"mothership": MOTHERSHIP, "mav": {"fit": {"degree": "auto"}}}
    components = ok(upload(client, request, mav_file=mav_data))["fit"]["mav"]["components"]
    for component in components:
        assert component["selection"]["criterion"] == "AICc"
        assert component["degree"] == component["selection"]["chosen"]
        # A fit that follows the signal leaves the noise: rms about sigma (n = 60).
        assert 0.5 * NOISE_SIGMA < component["rms_residual"] < 1.5 * NOISE_SIGMA
        assert component["r_squared"] > 0.999


def test_example_without_a_fit_is_a_polynomial_of_automatic_degree(
    client: TestClient, mav_data: bytes
) -> None:
    automatic = {"mothership": MOTHERSHIP, "mav": {"fit": {"method": "polynomial",
                                                           "degree": "auto"}}}  # fmt: skip
    left_out = ok(upload(client, {"mothership": MOTHERSHIP}, mav_file=mav_data))
    assert left_out == ok(upload(client, automatic, mav_file=mav_data))


def test_example_with_a_spline(client: TestClient, mav_data: bytes) -> None:
    request = {"mothership": MOTHERSHIP, "mav": {"fit": {"method": "spline"}}}
    components = ok(upload(client, request, mav_file=mav_data))["fit"]["mav"]["components"]
    for component in components:
        assert (component["method"], component["degree"]) == ("spline", 5)
        assert 0.5 * NOISE_SIGMA < component["noise_sigma"] < 1.5 * NOISE_SIGMA
        assert 0.5 * NOISE_SIGMA < component["rms_residual"] < 1.5 * NOISE_SIGMA
        # GCV's noise estimate divides the residuals by n minus the effective parameters.
        dof = 60 - component["effective_parameters"]
        assert component["smoothing"] == pytest.approx(dof * component["noise_sigma"] ** 2)


def test_upload_answers_csv(client: TestClient, mav_data: bytes) -> None:
    request = {"mothership": MOTHERSHIP, "include": ["mav"]}
    response = upload(client, request, headers={"accept": "text/csv"}, mav_file=mav_data)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"].startswith("text/csv")
    assert len(response.text.strip().split("\r\n")) == 1 + 60


def test_both_files_need_no_request_field(client: TestClient, mav_data: bytes) -> None:
    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 100)
    data = ok(upload(client, mav_file=mav_data, mothership_file=table(t, report_mothership(t))))
    assert list(data["fit"]) == ["mothership", "mav"]


# ----------------------------------------------------------------------------
# bad files: each error names the file, the line and the column (the cell)

ROWS = b"0 1 0 1\n0.5 0.9 0.8 0.5\n1 0.5 0.9 -0.4\n1.5 0.1 0.1 -1\n2 -0.4 -0.8 -0.7\n"


@pytest.mark.parametrize(
    ("content", "line", "column", "fragment"),
    [
        (b"t x y z\n0 1 2 3\n1 2 abc 4\n2 1 1 1\n", 3, 3, "expected a number, got 'abc'"),
        (b"0 1 2 3\n1 2 3\n2 1 1 1\n", 2, 4, "expected 4 columns"),
        (b"0,1,2,3\n1,2,3,4,5\n", 2, 5, "got 5"),
        (b"0 1 2 3\n1 1 1 1\n1 2 2 2\n", 3, 1, "a duplicate time"),
        (b"0 1 2 3\n2 1 1 1\n1 2 2 2\n", 3, 1, "times decrease"),
        (b"0 1 2 3\n1 nan 1 1\n2 1 1 1\n", 2, 2, "expected a finite number, got 'nan'"),
        (b"0 1 2 3\n1 1 inf 1\n2 1 1 1\n", 2, 3, "expected a finite number, got 'inf'"),
        (b"0 1 2 3\n1 1 1 1e999\n", 2, 4, "too large for a float"),
        (b"0;1,5;2;3\n1;1;1;1\n", 1, 2, "decimal commas are not accepted"),
        (b"# T N B\n\n0 1 2 3\r\n1 2 3\r\n", 4, 4, "as in the first data row (line 3)"),
    ],
)
def test_bad_cell_or_row_is_named_by_line_and_column(
    client: TestClient, content: bytes, line: int, column: int, fragment: str
) -> None:
    response = upload(client, {"mothership": MOTHERSHIP}, mav_file=content)
    [error] = problem(response, 422, "invalid-data")
    assert (error["field"], error["line"], error["column"]) == ("mav_file", line, column)
    assert fragment in error["message"]
    assert response.json()["detail"] == (
        f"mav_file: {error['message']} (line {line}, column {column})"
    )


@pytest.mark.parametrize(
    ("content", "line", "fragment"),
    [
        (bytes(range(256)), 1, "expected text, got binary data (a NUL byte at byte offset 0)"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", 3, "binary data (a NUL byte at byte offset 8)"),
        ("0 1 2 3\n# café\n1 2 3 4\n".encode("latin-1"), 2, "got byte 0xe9 at byte offset 13"),
    ],
)
def test_binary_or_wrongly_encoded_file_is_named_by_line(
    client: TestClient, content: bytes, line: int, fragment: str
) -> None:
    response = upload(client, {"mothership": MOTHERSHIP}, mav_file=content)
    [error] = problem(response, 422, "invalid-data")
    assert (error["field"], error["line"]) == ("mav_file", line)
    assert "column" not in error  # a byte, not a cell: the message gives its offset
    assert fragment in error["message"]


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (b"", "got an empty file"),
        (b"# only a comment\n\n", "got only blank lines and comments"),
        (b"time;T;N;B\n", "got only a header"),
        (b"0 1 2 3\n", "got 1"),
        (b"\x01\x02\x03\x04 1 2 3\n" * 3, "control characters"),
    ],
)
def test_file_without_usable_rows_is_named(
    client: TestClient, content: bytes, fragment: str
) -> None:
    response = upload(client, {"mothership": MOTHERSHIP}, mav_file=content)
    [error] = problem(response, 422, "invalid-data")
    assert error["field"] == "mav_file"
    assert "line" not in error
    assert fragment in error["message"]


def test_fewer_points_than_degree_plus_one_names_the_components_column(
    client: TestClient,
) -> None:
    request = {"mothership": MOTHERSHIP, "mav": {"fit": {"degree": [4, 7, 2]}}}
    [error] = problem(upload(client, request, mav_file=ROWS), 422, "invalid-data")
    # Component 2 (N) is the file's column 3; the whole column is short, so no line.
    assert (error["field"], error["column"]) == ("mav_file", 3)
    assert "line" not in error
    assert error["message"] == "component 2 needs at least 8 points for degree 7, got 5"


def test_both_bad_files_are_reported_together(client: TestClient) -> None:
    response = upload(client, mav_file=b"0 1 2 3\n1 x 1 1\n", mothership_file=b"")
    errors = problem(response, 422, "invalid-data")
    assert [(e["field"], e.get("line")) for e in errors] == [
        ("mothership_file", None),
        ("mav_file", 2),
    ]


def test_file_over_the_size_limit_is_413_naming_it(client: TestClient) -> None:
    limit = Settings().max_upload_bytes
    content = b"0 1 2 3\n" * (limit // 8 + 1)
    [error] = problem(
        upload(client, {"mothership": MOTHERSHIP}, mav_file=content), 413, "file-too-large"
    )
    assert error["field"] == "mav_file"
    assert f"over {limit} bytes (the limit UNSTEADY_FRAMES_MAX_UPLOAD_BYTES)" in error["message"]


# ----------------------------------------------------------------------------
# the request field and the form


def test_malformed_request_json_names_its_line_and_column(
    client: TestClient, mav_data: bytes
) -> None:
    text = '{\n  "mothership": {"position": ["t", "t", "t",]}\n}'
    response = upload(client, text, mav_file=mav_data)
    [error] = problem(response, 400, "malformed-json")
    assert (error["field"], error["line"], error["column"]) == ("request", 2, 44)  # the comma
    assert response.json()["detail"].startswith("request: ")


def test_request_may_be_a_file_part(client: TestClient, mav_data: bytes) -> None:
    request = json.dumps({"mothership": MOTHERSHIP, "include": ["fit"]}).encode()
    parts = {
        "request": ("request.json", b"\xef\xbb\xbf" + request, "application/json"),
        "mav_file": ("mav_data.txt", mav_data, "text/plain"),
    }
    as_file = ok(client.post(URL, files=parts))
    assert as_file == ok(upload(client, {"mothership": MOTHERSHIP, "include": ["fit"]},
                                mav_file=mav_data))  # fmt: skip


def test_request_file_part_that_is_not_utf8_names_its_line(
    client: TestClient, mav_data: bytes
) -> None:
    request = '{"mothership":\n {"position": ["t", "t", "é"]}}'.encode("latin-1")
    parts = {"request": ("r.json", request), "mav_file": ("m.txt", mav_data)}
    [error] = problem(client.post(URL, files=parts), 400, "malformed-json")
    assert (error["field"], error["line"]) == ("request", 2)
    assert "got byte 0xe9" in error["message"]


@pytest.mark.parametrize(
    ("request_body", "field", "fragment"),
    [
        ([1, 2], "request", "Expected a JSON object; got an array"),
        ({"mothership": MOTHERSHIP, "mav": {"fit": {"method": "cubic"}}},
         "request.mav.fit.method", "'polynomial' or 'spline'"),
        ({"mothership": MOTHERSHIP, "mav": {"fit": {"degree": [4, 7]}}},
         "request.mav.fit.degree", "at least 3 items"),
        ({"mothership": MOTHERSHIP, "mav": {**MAV}}, "request.mav.position",
         "mav_file gives the MAV's data"),
        ({"mothership": MOTHERSHIP, "mav": {"samples": {"t": [0, 1]}}}, "request.mav.samples",
         "leave samples out"),
        ({"mav": {"fit": {}}}, "request.mothership", "or upload mothership_file"),
        ({"mothership": {**MOTHERSHIP, "fit": {}}}, "request.mothership.fit",
         "applies to samples"),
        ({"mothership": MOTHERSHIP, "mav": "spline"}, "request.mav",
         "Expected an object (the fit for mav_file); got a string"),
        ({"mothership": MOTHERSHIP, "colour": "red"}, "request.colour", "Extra inputs"),
    ],
)  # fmt: skip
def test_bad_request_field_is_named(
    client: TestClient, mav_data: bytes, request_body: Any, field: str, fragment: str
) -> None:
    [error] = problem(upload(client, request_body, mav_file=mav_data), 422, "validation-error")
    assert error["field"] == field
    assert fragment in error["message"]


def test_upload_without_a_file_is_rejected(client: TestClient) -> None:
    body = json.dumps({"mothership": MOTHERSHIP, "mav": MAV})
    response = client.post(URL, files={"request": (None, body)})  # multipart, no file part
    [error] = problem(response, 422, "validation-error")
    assert error["field"] == "body"
    assert "mav_file or mothership_file" in error["message"]


def test_unknown_and_repeated_form_fields_are_rejected(client: TestClient, mav_data: bytes) -> None:
    files = [
        ("mav_file", ("a.txt", mav_data, "text/plain")),
        ("mav_file", ("b.txt", mav_data, "text/plain")),
        ("mav-file", ("c.txt", mav_data, "text/plain")),
    ]
    response = client.post(
        URL, files=files, data={"request": json.dumps({"mothership": MOTHERSHIP})}
    )
    errors = problem(response, 422, "validation-error")
    assert [e["field"] for e in errors] == ["mav_file", "mav-file"]
    assert errors[0]["message"] == "Given 2 times; expected once"
    assert errors[1]["message"].startswith("Unknown form field; expected request, ")


def test_json_body_on_the_upload_route_is_415(client: TestClient) -> None:
    response = client.post(URL, json={"mothership": MOTHERSHIP, "mav": MAV})
    [error] = problem(response, 415, "unsupported-media-type")
    assert error["field"] == "header.content-type"
    assert "multipart/form-data" in error["message"]


def test_upload_is_documented(client: TestClient) -> None:
    document = client.get("/openapi.json").json()
    operation = document["paths"][URL]["post"]
    assert operation["operationId"] == "createAnalysisUpload"
    [media] = operation["requestBody"]["content"]
    assert media == "multipart/form-data"
    ref = operation["requestBody"]["content"][media]["schema"]["$ref"].split("/")[-1]
    assert set(document["components"]["schemas"][ref]["properties"]) == {
        "request", "mav_file", "mothership_file", "attitude_file"
    }  # fmt: skip
    for status in ("400", "413", "415", "422"):
        assert list(operation["responses"][status]["content"]) == ["application/problem+json"]


# ----------------------------------------------------------------------------
# limits set in code


@pytest.fixture(scope="module")
def small(wait_ready: Callable[[TestClient], None]) -> Iterator[TestClient]:
    """Small limits: JSON bodies 4000 bytes, files 6000 bytes, 100 rows."""
    settings = Settings(max_body_bytes=4000, max_upload_bytes=6000, max_data_rows=100)
    with TestClient(create_app(settings)) as test_client:
        wait_ready(test_client)
        yield test_client


def _file_of_about(size: int) -> bytes:
    rows = 2
    while True:
        t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, rows)
        content = table(t, np.column_stack([np.cos(t), np.sin(2 * t), np.cos(2 * t)]))
        if len(content) >= size:
            return content
        rows += 1


def test_upload_over_the_json_body_limit_but_within_the_file_limit_passes(
    small: TestClient,
) -> None:
    content = _file_of_about(4500)
    assert 4000 < len(content) <= 6000
    data = ok(upload(small, {"mothership": MOTHERSHIP, "include": ["fit"]}, mav_file=content))
    assert data["fit"]["mav"]["components"][0]["n_points"] == len(content.splitlines())


def test_file_over_a_limit_set_in_code_is_413_naming_it(small: TestClient) -> None:
    content = _file_of_about(6001)
    [error] = problem(
        upload(small, {"mothership": MOTHERSHIP}, mothership_file=content, mav_file=ROWS),
        413,
        "file-too-large",
    )
    assert error["field"] == "mothership_file"
    assert "over 6000 bytes" in error["message"]


def test_rows_over_a_limit_set_in_code_name_the_line(small: TestClient) -> None:
    content = b"".join(f"{i} 1 2 3\n".encode() for i in range(101))
    [error] = problem(upload(small, {"mothership": MOTHERSHIP}, mav_file=content), 422,
                      "invalid-data")  # fmt: skip
    assert (error["field"], error["line"]) == ("mav_file", 101)
    assert "at most 100 data rows" in error["message"]


def test_multipart_body_over_its_limit_is_413_before_parsing(small: TestClient) -> None:
    limit = Settings(max_body_bytes=4000, max_upload_bytes=6000).max_multipart_bytes
    response = upload(small, {"mothership": MOTHERSHIP}, mav_file=b"0 1 2 3\n" * (limit // 8))
    [error] = problem(response, 413, "body-too-large")
    assert error["field"] == "body"
    assert f"the limit of a multipart upload is {limit}" in error["message"]
