"""``unsteady-frames batch --scheduler``: the same jobs on a Dask cluster of two processes.

Needs the ``[cluster]`` extra (``.ci/run`` installs it); skipped without dask.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from unsteady_frames.service.cli.batch import main as batch
from unsteady_frames.service.cli.batch_cluster import connect, run_on_cluster
from unsteady_frames.service.cli.batch_jobs import folder_jobs
from unsteady_frames.service.cli.main import main
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import HELIX_EXAMPLE, REPORT_EXAMPLE

distributed = pytest.importorskip("distributed")

pytestmark = pytest.mark.slow  # a cluster of two processes starts in some seconds


@pytest.fixture(scope="module")
def scheduler() -> Iterator[str]:
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        yield cluster.scheduler_address


def test_the_cluster_writes_analyzes_answers_and_the_summary(
    scheduler: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "requests"
    folder.mkdir()
    (folder / "helix.json").write_text(json.dumps(HELIX_EXAMPLE))
    (folder / "report.json").write_text(json.dumps(REPORT_EXAMPLE))
    (folder / "broken.json").write_text("{")
    out = tmp_path / "answers"
    assert batch([str(folder), "-o", str(out), "--format", "arrow", "--scheduler", scheduler]) == 1
    printed = capsys.readouterr().out.splitlines()
    assert printed[-1].startswith("3 files, 1 refused (malformed-json 1), 2 ok, ")
    assert printed[-1].endswith(f"on {scheduler} (2 workers)")
    summary = {
        entry["file"]: entry for entry in json.loads((out / "summary.json").read_text())["files"]
    }
    assert summary["broken.json"]["status"] == "refused"
    assert summary["broken.json"]["problem"]["type"] == "malformed-json"
    for name in ("helix.json", "report.json"):
        assert summary[name]["status"] == "ok"
        single = tmp_path / "single.arrow"
        with pytest.raises(SystemExit):
            main(["analyze", str(folder / name), "--format", "arrow", "-o", str(single)])
        assert Path(summary[name]["output"]).read_bytes() == single.read_bytes()


def fresh_workers(client: distributed.Client, before: set[str]) -> int:
    """Wait until two workers run again; how many of them were not in ``before``."""
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline:
        now = set(client.nthreads())
        if len(now) == 2 and now != before:
            return len(now - before)
        time.sleep(0.1)
    return 0


def test_a_job_past_the_budget_is_stopped_and_its_worker_restarted(
    scheduler: str, tmp_path: Path
) -> None:
    folder = tmp_path / "requests"
    folder.mkdir()
    heavy = {**REPORT_EXAMPLE, "time": {"start": 0.0, "stop": 6.0, "samples": 100_000}}
    (folder / "heavy.json").write_text(json.dumps(heavy))
    jobs = folder_jobs(folder, tmp_path, "arrow")
    with connect(scheduler) as client:
        workers_before = set(client.nthreads())
        [outcome] = run_on_cluster(jobs, client, Settings(request_timeout_s=0.05))
        assert outcome.status == "timeout"
        assert outcome.problem_type == "computation-timeout"
        assert fresh_workers(client, workers_before) == 1  # a fresh worker took its place
    assert not (tmp_path / "heavy.arrow").exists()


def test_an_unreachable_scheduler_is_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "report.json").write_text(json.dumps(REPORT_EXAMPLE))
    assert batch([str(tmp_path), "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "cannot reach the Dask scheduler" in capsys.readouterr().err
