"""Call a live server through the client openapi-python-client generated.

Run by ``scripts/ci_generated_client.sh`` in the generator's environment::

    python scripts/generated_client_check.py http://127.0.0.1:8000 examples/mav_data.txt

Uses only the generated package ``unsteady_frames_openapi_client`` and the standard
library.  Checks, each through the typed client unless said otherwise: the
report's example as a typed request and a typed JSON answer; an upload of a
data file (``UploadForm``); an invalid expression as a typed ``Problem``;
CSV through the client's own httpx client (the generator cannot type it);
PNG and SVG figures as the bytes of the raw response.  Exits 1 on the first
failure.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from unsteady_frames_openapi_client import Client
from unsteady_frames_openapi_client.api.analyses import create_analysis, create_analysis_upload
from unsteady_frames_openapi_client.api.examples import get_report_example
from unsteady_frames_openapi_client.api.figures import create_figure
from unsteady_frames_openapi_client.api.health import get_readiness
from unsteady_frames_openapi_client.models import (
    AnalysisRequest,
    AnalysisResponse,
    CreateFigureFormat,
    CreateFigureName,
    Problem,
    UploadForm,
)
from unsteady_frames_openapi_client.types import File

PROBLEMS = "https://unsteady-frames.dev/problems/"
REPORT_MOTHERSHIP = ["t*cos(t)", "t*sin(2*t)", "t"]


def check(condition: bool, what: str) -> None:
    """Exit with ``what`` unless ``condition`` holds; print it when it does."""
    if not condition:
        raise SystemExit(f"generated client check failed: {what}")
    print(f"ok: {what}")


def close(a: list[float], b: list[float], tolerance: float = 1e-9) -> bool:
    """Tell whether ``a`` and ``b`` agree element-wise within ``tolerance``."""
    pairs = zip(a, b, strict=True)
    return all(math.isclose(x, y, rel_tol=tolerance, abs_tol=tolerance) for x, y in pairs)


def json_analysis(client: Client) -> AnalysisRequest:
    """Check readiness and a typed JSON analysis; return the report's example."""
    ready = get_readiness.sync(client=client)
    check(ready is not None and ready.status == "ready", "GET /readyz is typed Readiness")
    report = get_report_example.sync(client=client)
    check(isinstance(report, AnalysisRequest), "the report example is a typed AnalysisRequest")
    assert isinstance(report, AnalysisRequest)
    result = create_analysis.sync(client=client, body=report)
    check(
        isinstance(result, AnalysisResponse), "POST /v1/analyses answers a typed AnalysisResponse"
    )
    assert isinstance(result, AnalysisResponse)
    check(len(result.time) == 100, "100 samples")
    step = 2 * math.pi / 99
    check(close(result.time, [i * step for i in range(100)]), "the report's grid, 0 to 2 pi")
    consistency = result.consistency
    check(consistency is not None and consistency.consistent, "the consistency report passes")
    transport = result.mav.velocity.transport  # type: ignore[union-attr]
    direct = result.mav.velocity.direct  # type: ignore[union-attr]
    check(
        all(close(t, d) for t, d in zip(transport, direct, strict=True) if t and d),
        "transport and direct v agree sample by sample",
    )
    # R(t) = (t cos t, t sin 2t, t): R(pi) = (-pi, 0, pi), R'(0) = (1, 0, 1).
    mothership = result.mothership
    assert mothership is not None
    check(close(mothership.velocity[0], [1.0, 0.0, 1.0]), "R'(0) = (1, 0, 1)")
    return report


def upload(client: Client, data: Path) -> None:
    """Check an upload of the data file ``data`` through the generated client."""
    request = {"mothership": {"position": REPORT_MOTHERSHIP}, "mav": {"fit": {"degree": [4, 7, 2]}}}
    with data.open("rb") as handle:
        form = UploadForm(
            mav_file=File(payload=handle, file_name=data.name, mime_type="text/plain"),
            request=json.dumps(request),
        )
        result = create_analysis_upload.sync(client=client, body=form)
    check(isinstance(result, AnalysisResponse), "an upload answers a typed AnalysisResponse")
    assert isinstance(result, AnalysisResponse)
    assert result.fit is not None
    assert result.fit.mav is not None
    degrees = [component.degree for component in result.fit.mav.components]
    check(degrees == [4, 7, 2], "the upload was fitted with the degrees asked for")


def typed_problem(client: Client, report: AnalysisRequest) -> None:
    """Check that a bad expression answers a typed Problem."""
    body = report.to_dict()
    body["mav"] = {"position": ["cos(t)", "sinn(2*t)", "cos(2*t)"]}
    answer = create_analysis.sync_detailed(client=client, body=AnalysisRequest.from_dict(body))
    problem = answer.parsed
    check(answer.status_code == 422 and isinstance(problem, Problem), "a 422 is a typed Problem")
    assert isinstance(problem, Problem)
    check(problem.type_ == PROBLEMS + "invalid-expression", "its type is invalid-expression")
    [error] = problem.errors
    check(error.field == "mav.position[1]" and error.column == 1, "it names the field and column")


def csv_and_figures(client: Client, report: AnalysisRequest) -> None:
    """Check the CSV answer and the figures through the client's httpx client."""
    raw = client.get_httpx_client().post(
        "/v1/analyses", json=report.to_dict(), headers={"Accept": "text/csv"}
    )
    rows = raw.text.split("\r\n")
    check(
        raw.status_code == 200 and raw.headers["content-type"].startswith("text/csv"),
        "CSV through the client's httpx client",
    )
    check(rows[0].startswith("time,") and len(rows) == 102 and rows[-1] == "", "101 CSV lines")
    for fmt, magic in (
        (CreateFigureFormat.PNG, b"\x89PNG\r\n\x1a\n"),
        (CreateFigureFormat.SVG, b"<svg"),
    ):
        answer = create_figure.sync_detailed(
            CreateFigureName.COMPARISON, client=client, body=report, format_=fmt, width=400,
            height=300,
        )  # fmt: skip
        found = answer.content.startswith(magic) or magic in answer.content[:400]
        check(answer.status_code == 200 and found, f"the {fmt} figure's bytes")
        parsed = answer.parsed
        check(isinstance(parsed, File) and parsed.payload.read() == answer.content,
              f"the {fmt} figure as a File")  # fmt: skip


def main() -> None:
    """Run every check against the server at ``argv[1]`` with the data file ``argv[2]``."""
    base, data = sys.argv[1], Path(sys.argv[2])
    client = Client(base_url=base, timeout=60.0)
    report = json_analysis(client)
    upload(client, data)
    typed_problem(client, report)
    csv_and_figures(client, report)
    print("generated client: all checks passed")


if __name__ == "__main__":
    main()
