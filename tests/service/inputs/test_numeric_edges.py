"""Numeric edge data (extremes, subnormals, repeated values) is a DataError or a 422, never a 500.

The fits and the data reader are fuzzed through core (only :class:`DataError`
may come out) and through ``POST /v1/analyses/upload`` (only 200 or 422, and
the service answers afterwards).
"""

from __future__ import annotations

import json
import re

import httpx
import numpy as np
import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.errors import DataError
from unsteady_frames.core.examples import REPORT_MOTHERSHIP
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.fitting.spline import fit_spline
from unsteady_frames.core.samples import Samples
from unsteady_frames.service.errors.catalogue import INVALID_DATA, NON_FINITE_RESULT

EDGES = [
    0.0,
    5e-324,
    1e-320,
    2.2250738585072014e-308,
    1e-300,
    1e-150,
    1e-30,
    1.0,
    1.7e9,
    1e100,
    1e150,
    1e300,
    1e308,
    1.7976931348623157e308,
]
"""Magnitudes at the edges of a double: zero, subnormals, the smallest normal, huge ones."""

edge = st.sampled_from(EDGES + [-v for v in EDGES])
number = st.one_of(edge, st.floats(allow_nan=False, allow_infinity=False))
step = st.sampled_from([5e-324, 1e-320, 1e-300, 1e-150, 1e-31, 1e-20, 1e-3, 1.0, 1e99, 1e150])


@st.composite
def samples(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """Draw times from an edge start by edge steps, positions of edge values (often repeated)."""
    n = draw(st.integers(6, 24))
    start = draw(number)
    steps = draw(st.lists(step, min_size=n - 1, max_size=n - 1))
    t = start + np.concatenate([[0.0], np.cumsum(steps)])
    row = draw(st.lists(number, min_size=3, max_size=3))
    if draw(st.booleans()):  # every row the same: repeated values
        position = np.tile(row, (n, 1))
    else:
        position = np.array(draw(st.lists(st.lists(number, min_size=3, max_size=3),
                                           min_size=n, max_size=n)))  # fmt: skip
    return t, position


def table(t: np.ndarray, position: np.ndarray) -> bytes:
    rows = np.column_stack([t, position])
    return "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in rows).encode()


FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))


@FUZZ
@given(data=samples(), method=st.sampled_from(["polynomial", "spline"]))
def test_the_reader_and_the_fits_raise_only_data_errors(
    data: tuple[np.ndarray, np.ndarray], method: str
) -> None:
    t, position = data
    with np.errstate(all="ignore"):
        text = table(t, position)
    try:
        read = read_columnar(text)
        fit = (fit_polynomial if method == "polynomial" else fit_spline)(read)
    except DataError:
        return
    assert fit.samples.n == len(t)


CELLS = [
    "1e309",
    "-1e309",
    "1e-400",
    "4.9e-324",
    "2.4e-324",
    "1.7976931348623157e308",
    "1.7976931348623159e308",
    "0",
    "-0",
    "1e+308",
    ".5",
    "5.",
    "1_0",
    "0x10",
    "nan",
    "inf",
    "1e",
    "--1",
    "9" * 400,
    "0." + "0" * 400 + "1",
]
"""Cells at and past the edges of a double, and near-numbers a reader might take."""

cell = st.one_of(st.sampled_from(CELLS), number.map(repr), number.map(lambda v: f"{v:.17g}"))


@FUZZ
@given(
    rows=st.lists(st.lists(cell, min_size=4, max_size=4), min_size=2, max_size=12),
    separator=st.sampled_from([" ", ",", "\t", ";"]),
)
def test_the_reader_takes_edge_cells_or_raises_a_data_error(
    rows: list[list[str]], separator: str
) -> None:
    text = "\n".join(separator.join(row) for row in rows)
    try:
        read = read_columnar(text)
    except DataError:
        return
    assert np.all(np.isfinite(read.position))
    assert np.all(np.diff(read.t) > 0)


@pytest.mark.parametrize("method", ["polynomial", "spline"])
@pytest.mark.parametrize(
    ("rows", "names"),
    [
        ([f"{i} 1e308 -1e308 1e308" for i in range(30)], "component 1 has values up to 1e+308"),
        ([f"{i}e-320 {i} {2 * i} {i * i}" for i in range(1, 30)], "only 1e-320 apart"),
        ([f"{i}e300 {i} 0 1" for i in range(1, 30)], "times reach 2.9e+301"),
    ],
)
def test_the_issues_cases_are_data_errors_naming_what_to_rescale(
    rows: list[str], names: str, method: str
) -> None:
    read = read_columnar("\n".join(rows))
    with pytest.raises(DataError, match=re.escape(names)):
        (fit_polynomial if method == "polynomial" else fit_spline)(read)


def test_repeated_values_fit() -> None:
    t = np.arange(10.0)
    fit = fit_polynomial(Samples(t, np.ones((10, 3))))
    assert fit.samples.n == 10


UPLOAD = "/v1/analyses/upload"
MOTHERSHIP = {"position": list(REPORT_MOTHERSHIP)}


def upload(client: TestClient, data: bytes, method: str) -> httpx.Response:
    request = {"mothership": MOTHERSHIP, "mav": {"fit": {"method": method}}}
    return client.post(
        UPLOAD,
        data={"request": json.dumps(request)},
        files={"mav_file": ("mav.txt", data, "text/plain")},
    )


@pytest.mark.parametrize("method", ["polynomial", "spline"])
@pytest.mark.parametrize(
    "rows",
    [
        [f"{i} 1e308 -1e308 1e308" for i in range(30)],
        [f"{i}e-320 {i} {2 * i} {i * i}" for i in range(1, 30)],
    ],
)
def test_the_issues_uploads_are_422_invalid_data_naming_the_file(
    client: TestClient, rows: list[str], method: str
) -> None:
    response = upload(client, "\n".join(rows).encode(), method)
    assert response.status_code == 422, response.text
    problem = response.json()
    assert problem["type"] == INVALID_DATA.type
    assert [error["field"] for error in problem["errors"]] == ["mav_file"]
    assert client.get("/healthz").status_code == 200


def test_inline_samples_out_of_a_fits_range_are_422_naming_them(client: TestClient) -> None:
    t = list(range(30))
    body = {
        "mothership": MOTHERSHIP,
        "mav": {"samples": {"t": t, "position": [[1e308, -1e308, 1e308]] * 30}},
    }
    response = client.post("/v1/analyses", json=body)
    assert response.status_code == 422, response.text
    problem = response.json()
    assert problem["type"] == INVALID_DATA.type
    assert [error["field"] for error in problem["errors"]] == ["mav.samples"]
    assert client.get("/healthz").status_code == 200


@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck))
@given(data=samples(), method=st.sampled_from(["polynomial", "spline"]))
def test_uploads_of_edge_data_are_never_a_500(
    client: TestClient, data: tuple[np.ndarray, np.ndarray], method: str
) -> None:
    t, position = data
    with np.errstate(all="ignore"):
        text = table(t, position)
    response = upload(client, text, method)
    assert response.status_code in (200, 422), response.text
    if response.status_code == 422:
        assert response.json()["type"] in (INVALID_DATA.type, NON_FINITE_RESULT.type), response.text
    assert client.get("/healthz").status_code == 200
