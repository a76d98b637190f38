"""UNSTEADY_FRAMES_LOG_FORMAT=json: one JSON object per line, the request id on each.

Checked on the console script's real output.
"""

from __future__ import annotations

import json
import logging
import tempfile
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi.testclient import TestClient

from live_server import serve
from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.log_format import REQUEST_ID, RequestIdFilter, log_config
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE


def serve_and_log(env_extra: dict[str, str], calls: list[tuple[str, str, Any]]) -> list[str]:
    """Run the console script, make ``calls`` (method, path, json), stop it; its log lines."""
    with tempfile.TemporaryDirectory() as scratch:
        log = Path(scratch) / "server.log"
        with serve(env_extra, log_path=log) as (base, _):
            with httpx.Client(base_url=base, timeout=30.0) as client:
                for number, (method, path, body) in enumerate(calls):
                    headers = {"x-request-id": f"trace-{number}"}
                    client.request(method, path, json=body, headers=headers)
        return log.read_text().splitlines()


@pytest.mark.live
def test_json_lines_carry_the_request_id_access_log_included() -> None:
    calls = [
        ("POST", "/v1/analyses", REPORT_EXAMPLE),
        ("POST", "/v1/analyses", {"mav": {"position": ["sinn(t)", "0", "0"]}}),
    ]
    lines = serve_and_log({"UNSTEADY_FRAMES_LOG_FORMAT": "json"}, calls)
    records = [json.loads(line) for line in lines]  # every line is one JSON object
    assert records
    for record in records:
        assert {"time", "level", "logger", "message", "request_id"} <= set(record)
    access = {r["request_id"]: r for r in records if r["logger"] == "uvicorn.access"}
    assert access["trace-0"]["status"] == 200
    assert access["trace-0"]["method"] == "POST"
    assert access["trace-0"]["path"] == "/v1/analyses"
    assert access["trace-1"]["status"] == 422
    startup = [r for r in records if r["logger"] == "uvicorn.error"]
    assert startup
    assert all(r["request_id"] is None for r in startup)
    assert not any("color_message" in r for r in records)


@pytest.mark.live
def test_text_is_the_default() -> None:
    lines = serve_and_log({}, [("GET", "/healthz", None)])
    assert any('"GET /healthz HTTP/1.1" 200' in line for line in lines)
    assert not any(line.startswith("{") for line in lines)


def test_the_filter_reads_the_request_in_context() -> None:
    record = logging.LogRecord("unsteady_frames", logging.INFO, __file__, 1, "hi", None, None)
    token = REQUEST_ID.set("abc")
    try:
        assert RequestIdFilter().filter(record)
    finally:
        REQUEST_ID.reset(token)
    assert record.request_id == "abc"


def test_json_configuration_formats_both_uvicorn_streams() -> None:
    config = log_config("info", "json")
    for name in ("default", "access"):
        assert config["formatters"][name]["()"].endswith("JsonLineFormatter")
    assert all(handler["filters"] == ["request_id"] for handler in config["handlers"].values())
    assert log_config("info")["formatters"]["access"]["()"] == "uvicorn.logging.AccessFormatter"


def test_the_traceback_line_of_a_crash_names_the_request() -> None:
    app = create_app()

    @app.get("/crash")
    def crash() -> None:
        raise RuntimeError("boom")

    records: list[logging.LogRecord] = []
    handler = logging.Handler()
    handler.emit = records.append  # type: ignore[method-assign]
    handler.addFilter(RequestIdFilter())
    logger = logging.getLogger("unsteady_frames")
    logger.addHandler(handler)
    try:
        with TestClient(app, raise_server_exceptions=False) as client:
            response = client.get("/crash", headers={"x-request-id": "crash-7"})
    finally:
        logger.removeHandler(handler)
    assert response.status_code == 500
    assert records
    assert all(r.request_id == "crash-7" for r in records)
    assert any(r.exc_info is not None for r in records)
