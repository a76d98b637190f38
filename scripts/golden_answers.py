"""Record or compare the service's answers byte for byte (a restructure's safety net).

Usage::

    python scripts/golden_answers.py record BASELINE.json   # before the change
    python scripts/golden_answers.py compare BASELINE.json  # after: lists what differs

Each case is one request to the app (in process, lifespan run); its status,
content type and the SHA-256 of its body are recorded (request ids and
SVG element ids, which change on every run, are blanked first).  ``compare`` prints
every case that differs and exits 1 if any does.  The baseline is a
developer's file, kept outside the repository.
"""

from __future__ import annotations

import hashlib
import json
import re
import sys
import time
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

from service.app import create_app

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"


def _load(name: str) -> dict[str, Any]:
    return dict(json.loads((EXAMPLES / "requests" / name).read_text()))


def _cases() -> list[tuple[str, str, str, dict[str, Any]]]:
    """(name, method, path, httpx keyword arguments) of every recorded request."""
    report = _load("report.json")
    helix = _load("helix.json")
    dense = _load("report_dense.json")
    data = (EXAMPLES / "mav_data.txt").read_bytes()
    fit_request = (EXAMPLES / "mav_fit_request.json").read_text()
    spline_request = json.dumps(
        {
            "mothership": {"position": ["t*cos(t)", "t*sin(2*t)", "t"]},
            "mav": {"fit": {"method": "spline"}},
            "include": ["mav", "consistency", "fit"],
        }
    )
    straight = {
        "mothership": {"position": ["t", "2*t", "0.5*t"]},
        "mav": {"position": ["0", "1", "0"]},
        "time": {"start": 0, "stop": 1, "samples": 5},
    }
    inflection = {
        "mothership": {"position": ["t", "t**3", "0"]},
        "mav": {"position": ["cos(t)", "sin(t)", "t"]},
        "time": {"start": -1, "stop": 1, "samples": 41},
    }
    bad_expression = {
        "mothership": {"position": ["cos(t", "sin(t)", "t"]},
        "mav": {"position": ["0", "1", "0"]},
    }
    cases: list[tuple[str, str, str, dict[str, Any]]] = [
        ("example", "GET", "/v1/examples/report", {}),
        ("report", "POST", "/v1/analyses", {"json": report}),
        ("helix", "POST", "/v1/analyses", {"json": helix}),
        ("dense", "POST", "/v1/analyses", {"json": dense}),
        ("inflection", "POST", "/v1/analyses", {"json": inflection}),
        ("straight", "POST", "/v1/analyses", {"json": straight}),
        ("bad_expression", "POST", "/v1/analyses", {"json": bad_expression}),
        ("empty", "POST", "/v1/analyses", {"json": {}}),
        (
            "report_csv",
            "POST",
            "/v1/analyses",
            {"json": report, "headers": {"Accept": "text/csv"}},
        ),
        (
            "report_arrow",
            "POST",
            "/v1/analyses",
            {"json": report, "headers": {"Accept": "application/vnd.apache.arrow.stream"}},
        ),
        (
            "report_include",
            "POST",
            "/v1/analyses",
            {"json": {**report, "include": ["mothership", "consistency"]}},
        ),
        (
            "report_uncertainty",
            "POST",
            "/v1/analyses/upload",
            {
                "files": {"mav_file": ("mav.txt", data, "text/plain")},
                "data": {
                    "request": json.dumps(
                        {
                            "mothership": {"position": ["t*cos(t)", "t*sin(2*t)", "t"]},
                            "include": ["mav", "uncertainty", "fit"],
                        }
                    )
                },
            },
        ),
        (
            "upload_polynomial",
            "POST",
            "/v1/analyses/upload",
            {
                "files": {"mav_file": ("mav.txt", data, "text/plain")},
                "data": {"request": fit_request},
            },
        ),
        (
            "upload_spline",
            "POST",
            "/v1/analyses/upload",
            {
                "files": {"mav_file": ("mav.txt", data, "text/plain")},
                "data": {"request": spline_request},
            },
        ),
        (
            "upload_bad_row",
            "POST",
            "/v1/analyses/upload",
            {
                "files": {"mav_file": ("mav.txt", b"0 1 2 3\n1 2 x 4\n", "text/plain")},
                "data": {"request": fit_request},
            },
        ),
        ("errata", "POST", "/v1/errata", {"json": report}),
        ("figure_svg", "POST", "/v1/figures/comparison?format=svg", {"json": report}),
        ("openapi", "GET", "/openapi.json", {}),
    ]
    return cases


def _answers() -> dict[str, dict[str, Any]]:
    out: dict[str, dict[str, Any]] = {}
    with TestClient(create_app(), raise_server_exceptions=False) as client:
        deadline = time.monotonic() + 60
        while client.get("/readyz").status_code != 200 and time.monotonic() < deadline:
            time.sleep(0.05)
        for name, method, path, kwargs in _cases():
            response = client.request(method, path, **kwargs)
            content = response.content
            if response.headers.get("content-type") == "application/problem+json":
                content = re.sub(rb'"request_id":"[0-9a-f]+"', b'"request_id":""', content)
            if response.headers.get("content-type", "").startswith("image/svg"):
                content = re.sub(rb'(id|href|clip-path)="[^"]*"', b"", content)
            out[name] = {
                "status": response.status_code,
                "content_type": response.headers.get("content-type"),
                "sha256": hashlib.sha256(content).hexdigest(),
                "bytes": len(content),
            }
    return out


def main(argv: list[str]) -> int:
    """Record (``record FILE``) or compare (``compare FILE``) the answers."""
    if len(argv) != 2 or argv[0] not in {"record", "compare"}:
        print(__doc__)
        return 2
    mode, path = argv
    answers = _answers()
    if mode == "record":
        Path(path).write_text(json.dumps(answers, indent=1, sort_keys=True) + "\n")
        print(f"recorded {len(answers)} answers in {path}")
        return 0
    baseline = json.loads(Path(path).read_text())
    differ = [
        name
        for name in sorted(set(baseline) | set(answers))
        if baseline.get(name) != answers.get(name)
    ]
    for name in differ:
        print(f"DIFFERS {name}: {baseline.get(name)} -> {answers.get(name)}")
    print(f"{len(answers) - len(differ)} of {len(answers)} answers identical")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
