"""Figures: valid PNG and SVG of the asked size, thread safety, and the HTTP routes.

Most renders are small (400 x 300) to keep the module fast; one case draws
the full 1200 x 800 the docs use.
"""

from __future__ import annotations

import io
import json
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
from fastapi.testclient import TestClient
from matplotlib.figure import Figure

from report_core import core_report
from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.service.outputs.figures import comparison, kinematics, style
from unsteady_frames.service.outputs.figures.fit import FitInput
from unsteady_frames.service.outputs.figures.options import FIGURE_NAMES
from unsteady_frames.service.outputs.figures.render import render_figure
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

ROOT = Path(__file__).resolve().parents[3]
MAV_DATA = ROOT / "examples" / "mav_data.txt"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PROBLEM = "application/problem+json"
SMALL = {"width": 400, "height": 300}
ANALYSIS_FIGURES = [name for name in FIGURE_NAMES if name != "fit"]


@pytest.fixture(scope="module")
def report() -> AnalysisResult:
    return core_report()


@pytest.fixture(scope="module")
def fitted() -> FittedTrajectory:
    return fit_polynomial(read_columnar(MAV_DATA.read_bytes()))


@pytest.fixture(scope="module")
def degenerate() -> AnalysisResult:
    """Analyse a planar mothership with an inflection at t = 0: its frame is undefined there."""
    times = np.linspace(-2.0, 2.0, 41)
    return analyze(
        compile_trajectory(("t", "t**3", "0")),
        compile_trajectory(("cos(t)", "sin(t)", "0.5")),
        times,
    )


def render(name: str, report: AnalysisResult, fitted: FittedTrajectory, **options: object) -> bytes:
    fit = FitInput(fitted) if name == "fit" else None
    return render_figure(name, report, fit=fit, **options)  # type: ignore[arg-type]


def png_size(data: bytes) -> tuple[int, int]:
    """Width and height from the IHDR chunk, after checking signature and CRC."""
    assert data[:8] == PNG_SIGNATURE
    length, kind = struct.unpack(">I4s", data[8:16])
    assert kind == b"IHDR"
    assert length == 13
    body = data[16 : 16 + length]
    (crc,) = struct.unpack(">I", data[16 + length : 20 + length])
    assert zlib.crc32(kind + body) == crc
    width, height = struct.unpack(">II", body[:8])
    return width, height


def assert_png(data: bytes, width: int, height: int) -> None:
    assert png_size(data) == (width, height)
    pixels = matplotlib.image.imread(io.BytesIO(data), format="png")  # decodes every row
    assert pixels.shape[:2] == (height, width)
    assert float(pixels.std()) > 0.01, "a blank image"


def assert_svg(data: bytes, width: int, height: int) -> None:
    root = ET.fromstring(data)
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert root.get("width") == f"{width}px"
    assert root.get("height") == f"{height}px"
    view_box = [float(v) for v in (root.get("viewBox") or "").split()]
    assert len(view_box) == 4
    assert view_box[2] / view_box[3] == pytest.approx(width / height, 1e-3)


# ----------------------------------------------------------------------------
# rendering, without HTTP


@pytest.mark.parametrize("name", FIGURE_NAMES)
def test_each_figure_renders_as_png_of_the_asked_size(
    name: str, report: AnalysisResult, fitted: FittedTrajectory
) -> None:
    assert_png(render(name, report, fitted, **SMALL), **SMALL)


@pytest.mark.parametrize("name", FIGURE_NAMES)
def test_each_figure_renders_as_svg_of_the_asked_size(
    name: str, report: AnalysisResult, fitted: FittedTrajectory
) -> None:
    assert_svg(render(name, report, fitted, fmt="svg", **SMALL), **SMALL)


def test_full_size_comparison_is_1200_by_800_and_small_enough_for_the_docs(
    report: AnalysisResult, fitted: FittedTrajectory
) -> None:
    image = render("comparison", report, fitted)
    assert_png(image, 1200, 800)
    assert len(image) < 250_000


@pytest.mark.parametrize(("width", "height"), [(200, 150), (201, 151), (1234, 567), (200, 3000)])
def test_odd_and_extreme_sizes_keep_every_pixel(
    width: int, height: int, report: AnalysisResult, fitted: FittedTrajectory
) -> None:
    # 201 / 100 * 100 is 200.99999999999997: a naive figure size loses a pixel.
    assert png_size(render("kinematics", report, fitted, width=width, height=height)) == (
        width,
        height,
    )


def test_same_input_gives_the_same_png_bytes(
    report: AnalysisResult, fitted: FittedTrajectory
) -> None:
    # No timestamp or software version in the PNG (SVG ids are salted at random).
    first = render("trajectory", report, fitted, **SMALL)
    assert render("trajectory", report, fitted, **SMALL) == first


@pytest.mark.slow
def test_concurrent_renders_from_eight_threads_all_succeed_and_match_serial_ones(
    report: AnalysisResult, fitted: FittedTrajectory
) -> None:
    # Every figure as PNG, three as SVG: eight jobs for eight threads at once.
    jobs = [(name, "png") for name in FIGURE_NAMES] + [
        (name, "svg") for name in ("frames", "comparison", "fit")
    ]
    size = {"width": 300, "height": 200}
    serial = {
        job: render(job[0], report, fitted, fmt="png", **size) for job in jobs if job[1] == "png"
    }
    with ThreadPoolExecutor(max_workers=8) as pool:
        results = list(
            pool.map(lambda job: render(job[0], report, fitted, fmt=job[1], **size), jobs)
        )
    for job, image in zip(jobs, results, strict=True):
        if job[1] == "png":
            assert_png(image, **size)
            assert image == serial[job], f"{job} differs when drawn concurrently"
        else:
            assert_svg(image, **size)


def test_pyplot_is_never_imported() -> None:
    code = (
        "import sys; import unsteady_frames.service.outputs.figures; "
        "import unsteady_frames.service.api.routes.figures; "
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_undefined_samples_are_gaps_not_zeros(degenerate: AnalysisResult) -> None:
    fig = Figure()
    comparison.draw(fig, degenerate)
    speed = degenerate.mav.speed.transport
    undefined = np.ma.getmaskarray(speed)
    assert undefined.sum() == 1  # the inflection at t = 0
    speed_panel = fig.axes[0]
    transport_line = speed_panel.get_lines()[0]
    assert np.array_equal(np.ma.getmaskarray(transport_line.get_ydata()), undefined)
    # ... and the sample is shaded and named in the legend.
    assert speed_panel.patches
    legend = speed_panel.get_legend()
    assert legend is not None
    assert "frame undefined" in [text.get_text() for text in legend.get_texts()]


def test_a_degenerate_analysis_renders_every_figure(degenerate: AnalysisResult) -> None:
    for name in ANALYSIS_FIGURES:
        assert_png(render_figure(name, degenerate, width=300, height=200), 300, 200)


def test_kinematics_shades_where_the_frame_is_undefined(degenerate: AnalysisResult) -> None:
    fig = Figure()
    kinematics.draw(fig, degenerate)
    mothership_panels, relative_panels = fig.axes[:3], fig.axes[3:]
    assert all(ax.patches for ax in mothership_panels)
    assert not any(ax.patches for ax in relative_panels)  # Euler singularities are not shaded


def test_log_axis_floor_sits_below_every_nonzero_difference() -> None:
    exact = np.ma.masked_array([0.0, 3e-16, 0.0, 2e-15])
    other = np.ma.masked_array([1e-14, 0.0, 5e-16, 0.0])
    floor = comparison.zero_floor([exact, other], scale=10.0)
    assert 0 < floor < 3e-16 / 5
    assert comparison.zero_floor([np.ma.masked_array([0.0, 0.0])], scale=10.0) == pytest.approx(
        1e-16
    )


def test_decade_labels_use_superscripts_not_mathtext() -> None:
    assert style._decade_label(1e-15, 0) == "10⁻¹⁵"
    assert style._decade_label(3e-15, 0) == ""


def test_fit_figure_can_show_both_bodies(fitted: FittedTrajectory) -> None:
    image = render_figure(
        "fit", None, fit=[FitInput(fitted, "mothership"), FitInput(fitted, "mav")], **SMALL
    )
    assert_png(image, **SMALL)


# ----------------------------------------------------------------------------
# through the app


def post(client: TestClient, path: str, body: object = REPORT_EXAMPLE):  # type: ignore[no-untyped-def]
    return client.post(path, json=body)


@pytest.mark.parametrize(("fmt", "media"), [("png", "image/png"), ("svg", "image/svg+xml")])
def test_route_answers_the_image_with_its_media_type(
    client: TestClient, fmt: str, media: str
) -> None:
    response = post(client, f"/v1/figures/frames?format={fmt}&width=400&height=300")
    assert response.status_code == 200, response.text
    assert response.headers["content-type"].startswith(media)
    assert response.headers["content-disposition"] == f'inline; filename="frames.{fmt}"'
    if fmt == "png":
        assert_png(response.content, 400, 300)
    else:
        assert_svg(response.content, 400, 300)


def test_route_defaults_to_png_at_1200_by_800(client: TestClient) -> None:
    response = post(client, "/v1/figures/trajectory")
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "image/png"
    assert png_size(response.content) == (1200, 800)


def assert_problem(response, status: int, field: str, text: str) -> None:  # type: ignore[no-untyped-def]
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == PROBLEM
    problem = response.json()
    assert problem["status"] == status
    assert any(e["field"] == field and text in e["message"] for e in problem["errors"]), problem


def test_route_rejects_an_unknown_name_listing_the_figures(client: TestClient) -> None:
    response = post(client, "/v1/figures/orbit")
    assert_problem(response, 422, "path.name", "'frames', 'kinematics', 'trajectory'")


@pytest.mark.parametrize(
    ("query", "field", "text"),
    [
        ("format=gif", "query.format", "'png' or 'svg'"),
        ("width=199", "query.width", "greater than or equal to 200"),
        ("width=4001", "query.width", "less than or equal to 4000"),
        ("height=149", "query.height", "greater than or equal to 150"),
        ("height=3001", "query.height", "less than or equal to 3000"),
        ("width=wide", "query.width", "valid integer"),
    ],
)
def test_route_rejects_bad_format_and_sizes(
    client: TestClient, query: str, field: str, text: str
) -> None:
    assert_problem(post(client, f"/v1/figures/frames?{query}"), 422, field, text)


def test_route_fit_without_data_is_a_clear_422(client: TestClient) -> None:
    response = post(client, "/v1/figures/fit")
    assert_problem(response, 422, "path.name", "needs data input")
    assert response.json()["type"].endswith("/figure-needs-data")
    assert "/v1/figures/fit/upload" in response.json()["detail"]


def test_route_reports_a_bad_expression_as_the_analysis_does(client: TestClient) -> None:
    body = {**REPORT_EXAMPLE, "mav": {"position": ["cos(t)", "sinn(t)", "0"]}}
    assert_problem(post(client, "/v1/figures/kinematics", body), 422, "mav.position[1]", "sinn")


# ----------------------------------------------------------------------------
# data input: inline samples and the upload variant

MAV_DATA = Path(__file__).resolve().parents[3] / "examples" / "mav_data.txt"


def upload_figure(client: TestClient, name: str, request: dict, query: str = ""):  # type: ignore[no-untyped-def,type-arg]
    files = {"mav_file": ("mav_data.txt", MAV_DATA.read_bytes(), "text/plain")}
    data = {"request": json.dumps(request)}
    return client.post(f"/v1/figures/{name}/upload?{query}", data=data, files=files)


@pytest.mark.parametrize("name", FIGURE_NAMES)
def test_upload_variant_draws_every_figure_of_the_example_data(
    client: TestClient, name: str
) -> None:
    request = {"mothership": REPORT_EXAMPLE["mothership"], "mav": {"fit": {"degree": [4, 7, 2]}}}
    response = upload_figure(client, name, request, "width=400&height=300")
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "image/png"
    assert_png(response.content, 400, 300)


def test_upload_variant_reports_bad_data_with_its_line(client: TestClient) -> None:
    files = {"mav_file": ("bad.txt", b"0 1 2 3\n1 1 x 3\n2 1 2 3\n", "text/plain")}
    data = {"request": json.dumps({"mothership": REPORT_EXAMPLE["mothership"]})}
    response = client.post("/v1/figures/fit/upload", data=data, files=files)
    assert response.status_code == 422, response.text
    assert response.headers["content-type"] == PROBLEM
    errors = response.json()["errors"]
    assert errors[0]["field"] == "mav_file", errors
    assert errors[0]["line"] == 2, errors


def test_fit_figure_of_inline_samples_is_drawn(client: TestClient) -> None:
    t = np.linspace(0.0, 2.0 * np.pi, 40)
    position = np.column_stack([np.cos(t), np.sin(2 * t), np.cos(2 * t)])
    body = {
        "mothership": REPORT_EXAMPLE["mothership"],
        "mav": {"samples": {"t": t.tolist(), "position": position.tolist()}},
    }
    response = post(client, "/v1/figures/fit?format=svg&width=600&height=400", body)
    assert response.status_code == 200, response.text
    assert_svg(response.content, 600, 400)
