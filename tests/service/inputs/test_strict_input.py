"""Strict input: every parse failure is a problem, numbers are numbers, digits are ASCII.

Issue 8's last two rows (a ``request`` part of ``[`` x 100 000 was a 500;
``"time": {"values": [false, true]}`` was a 200) and the rules around them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from fastapi.routing import APIRoute
from fastapi.testclient import TestClient

from service_checks import ok, problem
from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.errors import DataError
from unsteady_frames.service.inputs.json_body import StrictJsonRoute
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

JSON = {"content-type": "application/json"}
MAV_DATA = (Path(__file__).resolve().parents[3] / "examples" / "mav_data.txt").read_bytes()
MOTHERSHIP = REPORT_EXAMPLE["mothership"]

UNPARSABLE: dict[str, tuple[bytes, str]] = {
    "deep arrays": (b"[" * 100_000, "nested deeper than 1024"),
    "deep objects": (b'{"a":' * 5_000, "nested deeper than 1024"),
    "invalid UTF-8": (b'{"mav": "\xff"}', "invalid UTF-8: byte 0xff at byte offset 9"),
    "5 000-digit integer": (b'{"mav": ' + b"7" * 5_000 + b"}", "out of the range of a double"),
    "NaN": (b'{"mav": NaN}', "unexpected character"),
    "truncated": (b'{"mav": ', "unexpected end"),
}


FOUR_SAMPLES = {"t": [0, 1, 2, 3], "position": [[0, 0, 0], [1, 0, 0], [2, 1, 0], [3, 0, 1]]}


def with_body(**changes: Any) -> dict[str, Any]:
    return {**REPORT_EXAMPLE, **changes}


def upload(client: TestClient, request: bytes | str, as_file: bool = False) -> Any:
    files: dict[str, Any] = {"mav_file": ("mav.txt", MAV_DATA, "text/plain")}
    if as_file:
        files["request"] = ("request.json", request, "application/json")
        return client.post("/v1/analyses/upload", files=files)
    return client.post("/v1/analyses/upload", files=files, data={"request": request})


# ----------------------------------------------------------------------------
# every parse failure is 400 malformed-json, wherever the JSON is


@pytest.mark.parametrize("path", ["/v1/analyses", "/v1/figures/comparison"])
@pytest.mark.parametrize("case", UNPARSABLE)
def test_unparsable_body_is_malformed_json(client: TestClient, path: str, case: str) -> None:
    content, fragment = UNPARSABLE[case]
    [error] = problem(client.post(path, content=content, headers=JSON), 400, "malformed-json")
    assert error["field"] == "body"
    assert fragment in error["message"]
    assert error["line"] == 1
    assert error["column"] >= 1


def test_deep_nesting_names_the_level_where_it_stops(client: TestClient) -> None:
    response = client.post("/v1/analyses", content=b"[" * 100_000, headers=JSON)
    [error] = problem(response, 400, "malformed-json")
    assert error["column"] == 1026  # the 1025th bracket is one too many


@pytest.mark.parametrize("as_file", [False, True], ids=["text field", "file part"])
def test_request_part_of_100000_brackets_is_malformed_json(
    client: TestClient, as_file: bool
) -> None:
    # Issue 8: this was a 500 (RecursionError from json.loads).
    response = upload(client, "[" * 100_000, as_file=as_file)
    [error] = problem(response, 400, "malformed-json", instance="/v1/analyses/upload")
    assert (error["field"], error["line"], error["column"]) == ("request", 1, 1026)


@pytest.mark.parametrize("case", ["deep objects", "5 000-digit integer", "NaN"])
def test_unparsable_request_field_is_malformed_json(client: TestClient, case: str) -> None:
    content, fragment = UNPARSABLE[case]
    [error] = problem(upload(client, content.decode()), 400, "malformed-json")
    assert error["field"] == "request"
    assert fragment in error["message"]


def test_unparsable_request_field_of_a_figure_upload_is_malformed_json(
    client: TestClient,
) -> None:
    files = {"mav_file": ("mav.txt", MAV_DATA, "text/plain")}
    response = client.post("/v1/figures/fit/upload", files=files, data={"request": "[" * 100_000})
    [error] = problem(response, 400, "malformed-json")
    assert error["field"] == "request"


def _api_routes(routes: list[Any]) -> list[APIRoute]:
    """Every APIRoute, inside included routers too (FastAPI keeps them nested)."""
    found: list[APIRoute] = []
    for route in routes:
        if isinstance(route, APIRoute):
            found.append(route)
        elif hasattr(route, "original_router"):
            found += _api_routes(route.original_router.routes)
    return found


def test_every_route_with_a_json_body_parses_strictly(client: TestClient) -> None:
    """A new router must use StrictJsonRoute, or its bodies parse with Python's json."""
    app: Any = client.app
    with_body = [route for route in _api_routes(app.routes) if route.body_field is not None]
    assert len(with_body) >= 4
    lax = [route.path for route in with_body if not isinstance(route, StrictJsonRoute)]
    assert lax == []


def test_largest_exact_numbers_still_parse(client: TestClient) -> None:
    # 1.7e308 is a double; a 20-digit integer is read as the nearest double.
    body = json.dumps(with_body(parameters={"a": 1.7e308, "b": 12345678901234567890}))
    body = body.replace("1.2345678901234567e+19", "12345678901234567890")
    ok(client.post("/v1/analyses", content=body.encode(), headers=JSON))


# ----------------------------------------------------------------------------
# booleans are not numbers, numeric strings are not numbers


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"time": {"values": [False, True]}}, "time.values[0]"),
        ({"time": {"start": False, "stop": 1, "samples": 5}}, "time.start"),
        ({"time": {"start": 0, "stop": True, "samples": 5}}, "time.stop"),
        ({"time": {"start": 0, "stop": 1, "samples": True}}, "time.samples"),
        ({"time": {"start": 0, "stop": 1, "samples": 5.0}}, "time.samples"),
        ({"time": {"start": "0", "stop": 1, "samples": 5}}, "time.start"),
        ({"parameters": {"a": True}}, "parameters.a"),
        (
            {
                "mav": {
                    "samples": {"t": [0, 1, 2], "position": [[0, 0, 0], [1, True, 0], [2, 0, 0]]},
                }
            },
            "mav.samples.position[1][1]",
        ),
        ({"mav": {"samples": {"t": [0, True], "position": [[0, 0, 0], [1, 0, 0]]}}},
         "mav.samples.t[1]"),
        (
            {
                "mav": {
                    "samples": FOUR_SAMPLES,
                    "fit": {"method": "polynomial", "degree": True},
                }
            },
            "mav.fit.degree",
        ),
        (
            {
                "mav": {
                    "samples": FOUR_SAMPLES,
                    "fit": {"method": "spline", "smoothing": False},
                }
            },
            "mav.fit.smoothing",
        ),
    ],
)  # fmt: skip
def test_booleans_and_strings_are_not_numbers(
    client: TestClient, changes: dict[str, Any], field: str
) -> None:
    errors = problem(client.post("/v1/analyses", json=with_body(**changes)), 422,
                     "validation-error")  # fmt: skip
    assert field in {error["field"] for error in errors}


def test_booleans_are_not_numbers_in_the_upload_request_field(client: TestClient) -> None:
    request = json.dumps({"mothership": MOTHERSHIP, "time": {"values": [False, True]}})
    errors = problem(upload(client, request), 422, "validation-error")
    assert "request.time.values[0]" in {error["field"] for error in errors}


def test_integers_are_numbers(client: TestClient) -> None:
    data = ok(client.post("/v1/analyses", json=with_body(time={"start": 0, "stop": 2,
                                                                "samples": 3})))  # fmt: skip
    assert data["time"] == [0.0, 1.0, 2.0]


# ----------------------------------------------------------------------------
# overflow on the grid is non-finite-result


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ("mothership", "mothership.position"),
        ("mav", "mav.position"),
    ],
)
def test_overflow_on_the_whole_grid_is_non_finite_result(
    client: TestClient, body: str, field: str
) -> None:
    position = ["exp(1000)*t", "t", "t**2"] if body == "mothership" else ["exp(1000)", "0", "0"]
    response = client.post("/v1/analyses", json=with_body(**{body: {"position": position}}))
    errors = problem(response, 422, "non-finite-result")
    assert [error["field"] for error in errors] == [field]
    assert "overflow" in response.json()["detail"]


def test_an_overflow_inside_the_transform_is_non_finite_result(client: TestClient) -> None:
    """Finite R and rbar near 1e308 whose sum r = R + Q rbar is not: refused by name."""
    body = with_body(
        mothership={"position": ["exp(709) + cos(t)", "sin(t)", "t"]},
        mav={"position": ["2*exp(709)", "0", "0"]},
    )
    errors = problem(client.post("/v1/analyses", json=body), 422, "non-finite-result")
    assert "mav.position" in [error["field"] for error in errors]


def test_a_straight_line_is_still_no_usable_sample(client: TestClient) -> None:
    response = client.post("/v1/analyses", json=with_body(mothership={"position": ["t", "t", "t"]}))
    problem(response, 422, "no-usable-sample")


def test_overflow_on_part_of_the_grid_is_reported_not_refused(client: TestClient) -> None:
    body = with_body(
        mothership={"position": ["exp(t)*cos(t)", "exp(t)*sin(t)", "t"]},
        time={"values": [0, 0.5, 1, 1.5, 2, 800]},  # exp(800) overflows
        include=["consistency"],
    )
    data = ok(client.post("/v1/analyses", json=body))
    reasons = {(item["reason"], item["body"]) for item in data["consistency"]["degenerate"]}
    assert ("not_finite", "mothership") in reasons
    assert data["consistency"]["velocity"]["samples"] == 5


# ----------------------------------------------------------------------------
# data files: ASCII digits only


@pytest.mark.parametrize(
    ("text", "line", "column", "digit"),
    [
        ("0 0 0 0\n1 \uff11 0 0\n2 0 0 0\n", 2, 2, "U+FF11"),  # fullwidth 1
        ("0 0 0 0\n1 0 0 0\n2 0 0 \u0662.5\n", 3, 4, "U+0662"),  # Arabic-Indic 2
        ("\uff10 0 0 0\n1 0 0 0\n2 0 0 0\n", 1, 1, "U+FF10"),  # not taken for a header
        ("t a b c\n0 0 0 0\n\u0967 0 0 0\n", 3, 1, "U+0967"),  # Devanagari 1
    ],
)
def test_data_files_accept_ascii_digits_only(text: str, line: int, column: int, digit: str) -> None:
    with pytest.raises(DataError) as raised:
        read_columnar(text.encode())
    assert (raised.value.line, raised.value.column) == (line, column)
    assert "ASCII digits" in raised.value.message
    assert digit in raised.value.message


def test_uploaded_file_with_fullwidth_digits_names_line_and_column(client: TestClient) -> None:
    rows = MAV_DATA.decode().splitlines()
    index = next(i for i, row in enumerate(rows) if row and row[0].isdigit())
    rows[index] = rows[index].replace("0", "\uff10", 1)
    files = {"mav_file": ("mav.txt", "\n".join(rows).encode(), "text/plain")}
    request = json.dumps({"mothership": MOTHERSHIP})
    response = client.post("/v1/analyses/upload", files=files, data={"request": request})
    [error] = problem(response, 422, "invalid-data")
    assert (error["field"], error["line"]) == ("mav_file", index + 1)
    assert "ASCII digits" in error["message"]


def test_a_syntax_error_names_its_line_and_column(client: TestClient) -> None:
    content = b'{\n  "mothership": {"position": ["t", "t", "t"]},\n  "mav": tru\n}'
    response = client.post("/v1/analyses", content=content, headers=JSON)
    [error] = problem(response, 400, "malformed-json")
    assert (error["field"], error["line"]) == ("body", 3)
    assert content.splitlines()[2][error["column"] - 1 :].startswith(b"tru")
    assert response.json()["detail"].startswith("body: ")


def test_invalid_utf8_after_a_newline_names_its_line(client: TestClient) -> None:
    content = b'{"mav":\n  "\xc3("}'
    [error] = problem(client.post("/v1/analyses", content=content, headers=JSON), 400,
                      "malformed-json")  # fmt: skip
    assert (error["line"], error["column"]) == (2, 4)
    assert "byte 0xc3 at byte offset 11" in error["message"]
