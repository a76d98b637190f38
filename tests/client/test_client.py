"""The Python client against the real app on a real socket (uvicorn on a free loopback port)."""

from __future__ import annotations

import asyncio
import csv
import io
import shutil
import subprocess
import sys
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from report_core import core_report, report_times
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP, REPORT_SAMPLES
from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.cli.background import background_server
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE
from unsteady_frames_client import AsyncClient, Client, ProblemError, RetryPolicy
from unsteady_frames_client.results import series_array
from unsteady_frames_client.retry import retry_after_seconds

ROOT = Path(__file__).resolve().parents[2]
MAV_DATA = ROOT / "examples" / "mav_data.txt"
INFLECTION = {
    # R = (t, t^3, 0) has an inflection at t = 0: no normal, binormal, torsion there.
    "mothership": ["t", "t**3", "0"],
    "mav": ["1", "0", "0"],
    "time": {"start": -1, "stop": 1, "samples": 5},
}


@pytest.fixture(scope="module")
def base_url() -> Iterator[str]:
    with background_server() as url:
        yield url


@pytest.fixture(scope="module")
def api(base_url: str) -> Iterator[Client]:
    with Client(base_url, timeout=30.0) as client:
        client.wait_ready()
        yield client


@pytest.fixture(scope="module")
def report(api: Client) -> Any:
    return api.analyze(**api.report_example())


@pytest.mark.live
def test_health_ready_and_the_report_example(api: Client) -> None:
    assert api.health() == {"status": "ok"}
    assert api.ready() is True
    assert api.report_example() == REPORT_EXAMPLE


@pytest.mark.live
def test_series_are_the_cores_numbers_under_the_jsons_names(report: Any) -> None:
    times, core = report_times(), core_report()
    np.testing.assert_array_equal(report.time, times)
    np.testing.assert_array_equal(report.mav.position, core.mav.position)
    np.testing.assert_array_equal(report["mav.velocity.direct"], core.mav.velocity.direct)
    np.testing.assert_array_equal(
        report.mav.acceleration.transport, core.mav.acceleration.transport
    )
    np.testing.assert_array_equal(report.mothership.curvature, core.mothership.curvature)
    assert report.frame_motion.rotation.shape == (REPORT_SAMPLES, 3, 3)
    assert report.mav_relative.frame.tangent.shape == (REPORT_SAMPLES, 3)
    # Every list of the JSON's series groups is a series, under its dotted path.
    raw = report.raw
    assert len(report.series["mothership.frame.normal"]) == REPORT_SAMPLES
    for name, values in report.series.items():
        node: Any = raw
        for key in name.split("."):
            node = node[key]
        np.testing.assert_array_equal(values.filled(np.nan), np.array(node, dtype=float))
    assert report.consistent is True
    assert report.consistency["velocity"]["max_rel"] < 1e-12
    assert report.fit is None


@pytest.mark.live
def test_null_is_masked_with_nan_underneath(api: Client) -> None:
    analysis = api.analyze(**INFLECTION)
    middle = 2  # t = 0
    normal = analysis.mothership.frame.normal
    assert normal.mask[middle].all()
    assert not normal.mask[np.arange(5) != middle].any()
    assert np.isnan(normal.data[middle]).all()
    torsion = analysis.mothership.torsion
    assert np.ma.is_masked(torsion[middle])
    assert np.isnan(np.asarray(torsion)[middle])
    rotation = analysis.frame_motion.rotation
    assert rotation.mask[middle].all()
    assert rotation.shape == (5, 3, 3)
    assert analysis.raw["mothership"]["torsion"][middle] is None
    assert {"reason": "zero_curvature", "body": "mothership", "samples": 1}.items() <= next(
        item for item in analysis.degenerate if item["reason"] == "zero_curvature"
    ).items()


def test_series_array_shapes_and_all_null() -> None:
    assert series_array([None, None]).mask.all()
    assert series_array([None], "mav_relative.frame.tangent").shape == (1, 3)
    assert series_array([None], "mav.speed.direct").shape == (1,)
    assert series_array([None], "frame_motion.rotation").shape == (1, 3, 3)
    vectors = series_array([[1, 2, 3], None])
    assert vectors.shape == (2, 3)
    assert vectors.mask.tolist() == [[False] * 3, [True] * 3]


@pytest.mark.live
def test_to_pandas_wide_is_the_csv_answer_and_tidy_has_one_row_per_value(api: Client) -> None:
    analysis = api.analyze(**INFLECTION)
    rows = list(csv.reader(io.StringIO(api.analyze_csv(**INFLECTION))))
    wide = analysis.to_pandas(wide=True)
    assert list(wide.columns) == rows[0]
    expected = np.array([[float(cell) if cell else np.nan for cell in row] for row in rows[1:]])
    np.testing.assert_array_equal(wide.to_numpy(), expected)
    tidy = analysis.to_pandas()
    assert list(tidy.columns) == ["time", "series", "component", "value"]
    assert len(tidy) == 5 * (len(rows[0]) - 1)
    torsion = tidy[(tidy.series == "mothership.torsion")]
    assert torsion.component.tolist() == [""] * 5
    assert np.isnan(torsion.value.iloc[2])
    entry = tidy[(tidy.series == "frame_motion.rotation") & (tidy.component == "B.z")]
    np.testing.assert_array_equal(entry.value, wide["frame_motion.rotation.B.z"])
    relative = set(tidy[tidy.series == "mav_relative.position"].component)
    assert relative == {"T", "N", "B"}


@pytest.mark.live
def test_a_problem_is_one_exception_with_type_status_detail_and_errors(api: Client) -> None:
    with pytest.raises(ProblemError) as caught:
        api.analyze(mothership=["t*cos(t)", "sinn(t)", "t"], mav=["1", "0", "0"])
    problem = caught.value
    assert problem.type == "https://unsteady-frames.dev/problems/invalid-expression"
    assert problem.slug == "invalid-expression"
    assert problem.status == 422
    assert "sinn" in problem.detail
    assert problem.request_id
    assert problem.errors[0].field == "mothership.position[1]"
    assert problem.errors[0].column == 1
    with pytest.raises(ProblemError) as unknown:
        api.figure("nope", **INFLECTION)
    assert unknown.value.status == 422
    assert unknown.value.errors[0].field.startswith("path")


@pytest.mark.live
def test_upload_gives_the_fit_and_its_warnings(api: Client) -> None:
    example = api.report_example()
    analysis = api.analyze_upload(
        mav_file=MAV_DATA,
        mothership=example["mothership"],
        mav={"fit": {"degree": [2, 2, 2]}},
    )
    assert analysis.fit is not None
    components = analysis.fit["mav"]["components"]
    assert [item["degree"] for item in components] == [2, 2, 2]
    assert any("degree" in warning or "R^2" in warning for warning in analysis.warnings)
    # The same bytes as a file object give the same numbers.
    with MAV_DATA.open("rb") as stream:
        again = api.analyze_upload(
            mav_file=stream, mothership=example["mothership"], mav={"fit": {"degree": [2, 2, 2]}}
        )
    np.testing.assert_array_equal(again.mav.position, analysis.mav.position)


@pytest.mark.live
def test_figures_png_svg_and_the_fit_of_an_upload(api: Client) -> None:
    example = api.report_example()
    png = api.figure("comparison", **example)
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    svg = api.figure("frames", **example, format="svg", width=400, height=300)
    assert b"<svg" in svg[:500]
    fit = api.figure("fit", mav_file=MAV_DATA, mothership=example["mothership"])
    assert fit.startswith(b"\x89PNG")


@pytest.mark.live
def test_numpy_times_are_sent_as_values(api: Client) -> None:
    times = np.array([0.0, 0.5, 1.25, 2.0])
    analysis = api.analyze(
        mothership=REPORT_MOTHERSHIP, mav=REPORT_MAV, time=times, include=["mav"]
    )
    np.testing.assert_array_equal(analysis.time, times)
    assert set(analysis.raw) == {"time", "mav"}
    with pytest.raises(AttributeError):
        _ = analysis.mothership


class Refusing:
    """The real app behind a front that refuses the first ``refuse`` requests with 503."""

    def __init__(self, refuse: int, retry_after: str) -> None:
        self.app = create_app()
        self.refuse = refuse
        self.retry_after = retry_after
        self.seen: list[tuple[str, int]] = []

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] == "http":
            client = scope.get("client") or ("", 0)
            self.seen.append((scope["path"], client[1]))
            if self.refuse > 0:
                self.refuse -= 1
                body = b'{"type":"about:blank","title":"Busy","status":503,"detail":"busy"}'
                await send(
                    {
                        "type": "http.response.start",
                        "status": 503,
                        "headers": [
                            (b"content-type", b"application/problem+json"),
                            (b"retry-after", self.retry_after.encode()),
                        ],
                    }
                )
                await send({"type": "http.response.body", "body": body})
                return
        await self.app(scope, receive, send)


@pytest.mark.live
def test_503_with_retry_after_is_retried_and_connections_are_pooled() -> None:
    front = Refusing(refuse=2, retry_after="0")
    with background_server(app=front) as url:
        with Client(url, retry=RetryPolicy(retries=3, backoff=0.01)) as api:
            analysis = api.analyze(**REPORT_EXAMPLE, include=["consistency"])
            assert analysis.consistent
            api.health()
    assert [path for path, _ in front.seen] == ["/v1/analyses"] * 3 + ["/healthz"]
    assert len({port for _, port in front.seen}) == 1  # one kept-alive connection


@pytest.mark.live
def test_retries_are_bounded() -> None:
    front = Refusing(refuse=10, retry_after="0")
    with background_server(app=front) as url:
        with Client(url, retry=RetryPolicy(retries=2, backoff=0.01)) as api:
            with pytest.raises(ProblemError) as caught:
                api.health()
            assert caught.value.status == 503
            assert caught.value.headers["retry-after"] == "0"
    assert len(front.seen) == 3
    # A wait longer than max_wait is not waited for.
    front = Refusing(refuse=1, retry_after="3600")
    with background_server(app=front) as url:
        with Client(url, retry=RetryPolicy(max_wait=5.0)) as api, pytest.raises(ProblemError):
            api.health()
    assert len(front.seen) == 1


def test_retry_after_as_seconds_or_http_date() -> None:
    assert retry_after_seconds("7") == 7.0
    assert retry_after_seconds("Wed, 21 Oct 2015 07:28:10 GMT", now=1445412480.0) == 10.0
    assert retry_after_seconds("Wed, 21 Oct 2015 07:28:00 GMT", now=1445412490.0) == 0.0
    assert retry_after_seconds("soon") is None
    assert retry_after_seconds(None) is None


@pytest.mark.live
def test_async_client_runs_calls_concurrently(base_url: str, report: Any) -> None:
    async def run() -> list[Any]:
        async with AsyncClient(base_url, timeout=30.0) as api:
            await api.wait_ready()
            example = await api.report_example()
            assert (await api.health())["status"] == "ok"
            return list(
                await asyncio.gather(
                    api.analyze(**example),
                    api.analyze_upload(mav_file=MAV_DATA, mothership=example["mothership"]),
                    api.figure("kinematics", **example, format="svg"),
                )
            )

    analysis, upload, svg = asyncio.run(run())
    np.testing.assert_array_equal(analysis.mav.velocity.direct, report.mav.velocity.direct)
    assert upload.fit is not None
    assert b"<svg" in svg[:500]


def test_connection_errors_are_httpx_transport_errors() -> None:
    with Client("http://127.0.0.1:9", timeout=2.0) as api, pytest.raises(httpx.TransportError):
        api.health()


def test_the_client_imports_neither_core_nor_service() -> None:
    code = (
        "import sys, unsteady_frames_client; "
        "bad = sorted(m for m in sys.modules if m.split('.')[0] == 'unsteady_frames'); "
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd="/")


@pytest.mark.slow
def test_the_client_builds_as_its_own_wheel(tmp_path: Path) -> None:
    source = tmp_path / "client"
    shutil.copytree(
        ROOT / "client", source, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__")
    )
    wheels = tmp_path / "wheels"
    command = [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps"]
    subprocess.run([*command, "--wheel-dir", str(wheels), str(source)], check=True)
    (wheel,) = wheels.glob("unsteady_frames_client-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    packages = {name.split("/")[0] for name in names if not name.endswith(".dist-info/")}
    assert {p for p in packages if not p.endswith(".dist-info")} == {"unsteady_frames_client"}
    assert "unsteady_frames_client/py.typed" in names
    metadata = next(name for name in names if name.endswith("METADATA"))
    requires = [
        line for line in zipfile.ZipFile(wheel).read(metadata).decode().splitlines()
        if line.startswith("Requires-Dist:") and "extra ==" not in line
    ]  # fmt: skip
    assert sorted(line.split()[1].split(">")[0] for line in requires) == ["httpx", "numpy"]
