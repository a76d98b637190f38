"""Record or compare the service's answers byte for byte (a restructure's safety net).

Usage::

    python scripts/golden_answers.py record BASELINE.json   # before the change
    python scripts/golden_answers.py compare BASELINE.json  # after: lists what differs

    python scripts/golden_answers.py record-bodies FOLDER    # the bodies themselves
    python scripts/golden_answers.py compare-numbers FOLDER  # numbers equal to rounding

Each case is one request to the app (in process, lifespan run); its status,
content type and the SHA-256 of its body are recorded (request ids and
SVG element ids, which change on every run, are blanked first).  ``compare`` prints
every case that differs and exits 1 if any does.  The baseline is a
developer's file, kept outside the repository.

``compare-numbers`` is for a change allowed to move the last digits (the
compiled kernels of issue 12): a body that is not byte-identical passes when
its structure and text are the same and every number agrees to ``RTOL``
relative to the scale of the list holding it (JSON, CSV cells, Arrow
columns, SVG coordinates).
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

from unsteady_frames.service.api.app import create_app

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


def _answers(bodies: dict[str, bytes] | None = None) -> dict[str, dict[str, Any]]:
    """Each case's status, content type and body hash; the bodies too into ``bodies``."""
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
            if bodies is not None:
                bodies[name] = content
    return out


# ---------------------------------------------------------------------------
# Numbers equal to rounding: the kernels (issue 12) may change the last digits.

RTOL = 1e-9
"""Largest relative difference of a number accepted as rounding, against the scale of
the list it is in (a vector, a series)."""
ATOL = 1e-12
"""Numbers both below this (rounding-level error statistics, 0 vs 1e-17) are equal."""
_NUMBER = re.compile(rb"-?\d+\.?\d*(?:[eE][-+]?\d+)?")


def _leaves(value: Any, path: str, out: list[tuple[str, Any, float]], scale: float) -> None:
    """Every scalar of a JSON value with its path and the scale of the list holding it."""
    if isinstance(value, dict):
        for key in sorted(value):
            _leaves(value[key], f"{path}.{key}", out, 0.0)
    elif isinstance(value, list):
        numbers = [abs(v) for v in value if isinstance(v, int | float) and not isinstance(v, bool)]
        inner = max(numbers, default=0.0)
        for i, item in enumerate(value):
            _leaves(item, f"{path}[{i}]", out, max(scale, inner))
    else:
        out.append((path, value, scale))


def _numbers_differ(a: Any, b: Any, scale: float) -> float | None:
    """Return the relative difference of two numbers beyond rounding, else None."""
    if isinstance(a, bool) or isinstance(b, bool) or not isinstance(a, int | float):
        return None if a == b else float("inf")
    if not isinstance(b, int | float):
        return float("inf")
    gap = abs(a - b)
    if gap <= ATOL or gap <= RTOL * max(abs(a), abs(b), scale):
        return None
    return gap / max(abs(a), abs(b), scale)


def _noise_location(path: str, values: dict[str, Any]) -> bool:
    """Whether ``path`` is the time of a largest difference that is itself rounding.

    A comparison of the report whose ``max_rel`` is below ``RTOL`` compares two
    computations equal to rounding: where its largest difference falls is noise.
    """
    if not path.endswith(".at_time"):
        return False
    max_rel = values.get(path[: -len("at_time")] + "max_rel")
    return isinstance(max_rel, float) and max_rel <= RTOL


def _compare_json(old: Any, new: Any) -> tuple[float, list[str]]:
    """(largest relative difference within rounding, differences beyond it).

    The largest difference leaves out numbers (and lists) of magnitude below ``ATOL``.
    """
    first: list[tuple[str, Any, float]] = []
    second: list[tuple[str, Any, float]] = []
    _leaves(old, "", first, 0.0)
    _leaves(new, "", second, 0.0)
    if [p for p, _, _ in first] != [p for p, _, _ in second]:
        return 0.0, ["the structure differs"]
    largest, bad = 0.0, []
    after = {path: value for path, value, _ in second}
    for (path, a, scale), (_, b, _) in zip(first, second, strict=True):
        if _noise_location(path, after):
            continue
        beyond = _numbers_differ(a, b, scale)
        if beyond is not None:
            bad.append(f"{path}: {a!r} -> {b!r}")
        elif isinstance(a, float) and isinstance(b, float) and max(abs(a), abs(b), scale) > ATOL:
            largest = max(largest, abs(a - b) / max(abs(a), abs(b), scale))
    return largest, bad


def _parsed(content: bytes, content_type: str) -> Any:
    """Parse a body into a JSON-like value for the numeric comparison."""
    if "json" in content_type:
        return json.loads(content)
    if content_type.startswith("text/csv"):
        rows = content.decode().splitlines()
        return [[_cell(c) for c in row.split(",")] for row in rows]
    if "arrow" in content_type:
        import pyarrow as pa

        table = pa.ipc.open_stream(content).read_all()
        return {"schema": str(table.schema), "columns": table.to_pydict()}
    if content_type.startswith("image/svg"):
        return {
            "text": _NUMBER.sub(b"#", content).decode(),
            "numbers": [float(n) for n in _NUMBER.findall(content)],
        }
    return content.decode("latin-1")


def _cell(text: str) -> Any:
    try:
        return float(text)
    except ValueError:
        return text


def record_bodies(folder: Path) -> int:
    """Write every answer's body to ``folder`` (``NAME.body``) with its metadata."""
    bodies: dict[str, bytes] = {}
    answers = _answers(bodies)
    folder.mkdir(parents=True, exist_ok=True)
    for name, content in bodies.items():
        (folder / f"{name}.body").write_bytes(content)
    (folder / "answers.json").write_text(json.dumps(answers, indent=1, sort_keys=True) + "\n")
    print(f"recorded {len(bodies)} bodies in {folder}")
    return 0


def compare_numbers(folder: Path) -> int:
    """Compare the answers with recorded bodies: bytes, else numbers to rounding."""
    bodies: dict[str, bytes] = {}
    answers = _answers(bodies)
    baseline = json.loads((folder / "answers.json").read_text())
    failed = 0
    for name in sorted(set(baseline) | set(answers)):
        old, new = baseline.get(name), answers.get(name)
        if old is None or new is None:
            print(f"DIFFERS {name}: only in {'the answers' if old is None else 'the baseline'}")
            failed += 1
            continue
        if old == new:
            print(f"identical {name}")
            continue
        if (old["status"], old["content_type"]) != (new["status"], new["content_type"]):
            print(f"DIFFERS {name}: {old} -> {new}")
            failed += 1
            continue
        content_type = new["content_type"] or ""
        before = _parsed((folder / f"{name}.body").read_bytes(), content_type)
        largest, bad = _compare_json(before, _parsed(bodies[name], content_type))
        if bad:
            failed += 1
            print(f"DIFFERS {name}: {len(bad)} values beyond rounding, e.g. {bad[:3]}")
        else:
            print(f"rounding {name}: largest relative difference {largest:.1e}")
    print(f"{len(answers) - failed} of {len(answers)} answers equal to rounding (rtol {RTOL})")
    return 1 if failed else 0


def main(argv: list[str]) -> int:
    """Record (``record FILE``) or compare (``compare FILE``) the answers."""
    if len(argv) != 2 or argv[0] not in {"record", "compare", "record-bodies", "compare-numbers"}:
        print(__doc__)
        return 2
    mode, path = argv
    if mode == "record-bodies":
        return record_bodies(Path(path))
    if mode == "compare-numbers":
        return compare_numbers(Path(path))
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
