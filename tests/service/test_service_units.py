"""Pieces of the service on their own: negotiation, settings, CLI, encoding."""

from __future__ import annotations

import dataclasses
import os

import numpy as np
import orjson
import pytest

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.series_store import NonFinite, SeriesStore
from unsteady_frames.service.cli.main import parse_args, server_options
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.ops.log_format import log_config
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.negotiation import choose_media_type
from unsteady_frames.service.outputs.to_json import analysis_json
from unsteady_frames.service.schemas.validation import field_path


@pytest.mark.parametrize(
    ("accept", "chosen"),
    [
        (None, "application/json"),
        ("", "application/json"),
        ("application/json", "application/json"),
        ("TEXT/CSV", "text/csv"),
        ("text/csv, application/json", "application/json"),  # tie: the server's preference
        ("application/json;q=0.9, text/csv;q=1", "text/csv"),
        ("*/*;q=0.5, text/csv;q=0", "application/json"),
        ("text/csv;q=0, application/json;q=0", None),
        ("application/json;q=oops, text/csv", "text/csv"),
        ("image/*", None),
    ],
)
def test_accept_negotiation(accept: str | None, chosen: str | None) -> None:
    assert choose_media_type(accept) == chosen


def test_settings_come_from_prefixed_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("UNSTEADY_FRAMES_MAX_SAMPLES", "123")
    monkeypatch.setenv("UNSTEADY_FRAMES_PORT", "9001")
    monkeypatch.setenv("UNSTEADY_FRAMES_LOG_LEVEL", "warning")
    settings = Settings()
    assert (settings.max_samples, settings.port, settings.log_level) == (123, 9001, "warning")


def test_settings_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in [k for k in os.environ if k.startswith("UNSTEADY_FRAMES_")]:
        monkeypatch.delenv(name)
    settings = Settings()
    assert settings.max_samples == 100_000
    assert settings.max_expression_length == 1000
    assert settings.max_body_bytes == 2_000_000
    assert (settings.host, settings.port, settings.workers) == ("127.0.0.1", 8000, 1)


def test_bad_setting_is_rejected(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("UNSTEADY_FRAMES_WORKERS", "0")
    with pytest.raises(ValueError, match="workers"):
        Settings()


def test_cli_flags_override_settings() -> None:
    settings = Settings(host="0.0.0.0", port=8080, workers=3)
    defaults = parse_args([], settings)
    assert (defaults.host, defaults.port, defaults.workers) == ("0.0.0.0", 8080, 3)
    args = parse_args(["--host", "127.0.0.1", "--port", "0", "--workers", "2"], settings)
    assert (args.host, args.port, args.workers) == ("127.0.0.1", 0, 2)


def test_cli_rejects_a_bad_port() -> None:
    with pytest.raises(SystemExit):
        parse_args(["--port", "70000"], Settings())


def test_server_options_configure_the_service_logger() -> None:
    options = server_options(Settings(log_level="debug"), "127.0.0.1", 8000, 1)
    assert options["log_config"]["loggers"]["unsteady_frames"]["level"] == 10
    assert log_config("info")["loggers"]["uvicorn"]["level"] == "INFO"


@pytest.mark.parametrize(
    ("loc", "path"),
    [
        (("body", "mav", "position", 1), "mav.position[1]"),
        (("body", "time", "TimeRange", "samples"), "time.samples"),
        (("body",), "body"),
        (("body", "parameters", "a-b", "[key]"), "parameters.a-b (key)"),
        (("header", "accept"), "header.accept"),
    ],
)
def test_field_paths(loc: tuple[str | int, ...], path: str) -> None:
    assert field_path(loc, frozenset({"TimeRange"})) == path


def _helix() -> AnalysisResult:
    mothership = compile_trajectory(["3*cos(t)", "3*sin(t)", "4*t"])
    return analyze(mothership, compile_trajectory(["0", "1", "0"]), np.linspace(0.0, 1.0, 4))


def test_a_non_finite_value_never_reaches_the_encoder() -> None:
    result = _helix()
    arrays = {name: values.copy() for name, values in result.series.arrays.items()}
    arrays["mav.velocity.direct"][2, 1] = np.inf
    store = SeriesStore(result.series.size)
    store.write(0, arrays, result.series.masks)
    found = store.find_non_finite()  # the core records the non-finite sample
    assert found == {"mav.velocity.direct": NonFinite(first=2, count=1)}
    broken = dataclasses.replace(result, series=store)
    with pytest.raises(ApiProblem) as raised:
        analysis_json(broken)
    assert raised.value.kind.slug == "non-finite-result"
    assert raised.value.errors[0].field == "mav.velocity.direct"
    assert "sample 2" in raised.value.errors[0].message


def test_masked_samples_are_null_whatever_their_data() -> None:
    patched = _helix()
    assert patched.series.data("mothership.speed")[1] != 0.0
    patched.series.masks["mothership.finite"][1] = False  # the mask decides, not the data
    document = orjson.loads(analysis_json(patched, ["mothership"]))
    assert document["mothership"]["speed"][1] is None
    assert document["mothership"]["speed"][0] == pytest.approx(5.0, rel=1e-13)


def test_infinite_relative_error_is_written_as_null() -> None:
    result = _helix()
    consistency = dataclasses.replace(
        result.consistency,
        velocity=dataclasses.replace(result.consistency.velocity, max_rel=float("inf")),
    )
    document = orjson.loads(analysis_json(dataclasses.replace(result, consistency=consistency)))
    assert document["consistency"]["velocity"]["max_rel"] is None
