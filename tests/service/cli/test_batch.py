"""``unsteady-frames batch`` on this machine's worker pool: answers, summary, budget."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from unsteady_frames.service.cli.batch import main as batch
from unsteady_frames.service.cli.batch_jobs import Job, folder_jobs
from unsteady_frames.service.cli.batch_pool import run_on_pool
from unsteady_frames.service.cli.main import main
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import HELIX_EXAMPLE, REPORT_EXAMPLE

REQUESTS: dict[str, Any] = {
    "helix.json": HELIX_EXAMPLE,
    "report.json": REPORT_EXAMPLE,
    "report_mav.json": {**REPORT_EXAMPLE, "include": ["mav", "consistency"]},
}
BAD = {**REPORT_EXAMPLE, "mav": {"position": ["cos(t)", "sin(t)"]}}
"""A position with two components: the service refuses it (validation)."""


def request_folder(root: Path) -> Path:
    """Write the small requests, the bad one and a file that is not a request."""
    folder = root / "requests"
    folder.mkdir()
    for name, body in REQUESTS.items():
        (folder / name).write_text(json.dumps(body))
    (folder / "zz_bad.json").write_text(json.dumps(BAD))
    (folder / "notes.txt").write_text("not a request")
    return folder


def analyze_bytes(request: Path, fmt: str, out: Path) -> bytes:
    """Run ``unsteady-frames analyze`` on one request; the bytes it wrote."""
    with pytest.raises(SystemExit) as finished:
        main(["analyze", str(request), "--format", fmt, "-o", str(out)])
    assert finished.value.code == 0
    return out.read_bytes()


@pytest.mark.parametrize("fmt", ["json", "arrow"])
def test_each_answer_is_the_analyze_commands_and_the_summary_names_the_bad_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], fmt: str
) -> None:
    folder = request_folder(tmp_path)
    out = tmp_path / "answers"
    assert batch([str(folder), "-o", str(out), "--format", fmt, "-j", "2"]) == 1
    printed = capsys.readouterr().out.splitlines()
    assert any(line.startswith("zz_bad.json: validation-error:") for line in printed)
    assert printed[-1].startswith("4 files, 1 refused (validation-error 1), 3 ok, ")
    assert printed[-1].endswith(" with 2 workers")
    summary = json.loads((out / "summary.json").read_text())["files"]
    assert [entry["file"] for entry in summary] == [*REQUESTS, "zz_bad.json"]
    bad = summary[-1]
    assert bad["status"] == "refused"
    assert bad["problem"]["type"] == "validation-error"
    assert "mav.position" in bad["problem"]["detail"]
    assert bad["output"] is None
    assert not (out / f"zz_bad.{fmt}").exists()
    for entry in summary[:-1]:
        assert entry["status"] == "ok"
        assert entry["problem"] is None
        assert entry["seconds"] > 0
        answer = Path(entry["output"])
        assert answer == out / f"{Path(entry['file']).stem}.{fmt}"
        single = analyze_bytes(folder / entry["file"], fmt, tmp_path / f"single.{fmt}")
        assert answer.read_bytes() == single


def test_parquet_holds_the_arrow_answers_table(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "requests"
    folder.mkdir()
    (folder / "report.json").write_text(json.dumps(REPORT_EXAMPLE))
    out = tmp_path / "answers"
    assert batch([str(folder), "-o", str(out), "--format", "parquet", "-j", "1"]) == 0
    arrow = analyze_bytes(folder / "report.json", "arrow", tmp_path / "single.arrow")
    expected = pa.ipc.open_stream(arrow).read_all()
    table = pq.read_table(out / "report.parquet")
    assert table.num_rows == 100
    assert table.equals(expected)
    assert "1 file, 0 refused, 1 ok" in capsys.readouterr().out


def test_a_job_past_the_request_budget_is_stopped_and_reported(tmp_path: Path) -> None:
    folder = tmp_path / "requests"
    folder.mkdir()
    heavy = {**REPORT_EXAMPLE, "time": {"start": 0.0, "stop": 6.0, "samples": 100_000}}
    (folder / "heavy.json").write_text(json.dumps(heavy))
    jobs = folder_jobs(folder, tmp_path, "arrow")
    assert jobs == [Job(folder / "heavy.json", tmp_path / "heavy.arrow", "arrow")]
    [outcome] = run_on_pool(jobs, 1, Settings(request_timeout_s=0.01))
    assert outcome.status == "timeout"
    assert outcome.problem_type == "computation-timeout"
    assert "0.01 s" in str(outcome.problem_detail)
    assert not (tmp_path / "heavy.arrow").exists()


def test_an_answer_named_like_the_summary_is_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "summary.json").write_text(json.dumps(REPORT_EXAMPLE))
    assert batch([str(tmp_path), "-o", str(tmp_path / "out")]) == 2
    assert "summary.json" in capsys.readouterr().err


def test_scheduler_and_jobs_are_exclusive(tmp_path: Path) -> None:
    with pytest.raises(SystemExit) as finished:
        batch([str(tmp_path), "-j", "2", "--scheduler", "tcp://127.0.0.1:8786"])
    assert finished.value.code == 2
