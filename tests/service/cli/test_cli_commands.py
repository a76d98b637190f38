"""``unsteady-frames analyze | figure | batch``: the HTTP answer's bytes, written without a server.

Each local output is compared byte for byte with the live app's answer to the
same request over a real socket.
"""

from __future__ import annotations

import fcntl
import json
import os
import pty
import struct
import subprocess
import sys
import termios
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from unsteady_frames.service.cli.background import background_server
from unsteady_frames.service.cli.main import main
from unsteady_frames.service.schemas.examples import HELIX_EXAMPLE, REPORT_EXAMPLE

ROOT = Path(__file__).resolve().parents[3]
MAV_DATA = ROOT / "examples" / "mav_data.txt"
SCRIPT = Path(sys.executable).parent / "unsteady-frames"
SAMPLED = {
    "mothership": REPORT_EXAMPLE["mothership"],
    "mav": {
        "samples": {
            "t": [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
            "position": [
                [1, 0, 0.5],
                [0.9, 0.4, 0.3],
                [0.5, 0.8, 0],
                [0, 1, -0.2],
                [-0.4, 0.9, -0.5],
                [-0.8, 0.6, -0.6],
                [-1, 0.1, -0.7],
            ],
        },
        "fit": {"degree": 3},
    },
    "time": {"start": 0.25, "stop": 3.5, "samples": 40},
}
"""Inline samples, a fit, and a grid reaching past the data (extrapolated)."""


@pytest.fixture(scope="module")
def http() -> Iterator[httpx.Client]:
    with background_server() as url, httpx.Client(base_url=url, timeout=30.0) as client:
        yield client


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """main(argv) in this process: (exit status, stderr)."""
    with pytest.raises(SystemExit) as finished:
        main(argv)
    code = finished.value.code
    return int(code) if isinstance(code, int) else 1, capsys.readouterr().err


def write(folder: Path, name: str, body: Any) -> Path:
    path = folder / name
    path.write_text(json.dumps(body))
    return path


@pytest.mark.live
@pytest.mark.parametrize(
    ("body", "fmt"),
    [
        (REPORT_EXAMPLE, "json"),
        (REPORT_EXAMPLE, "csv"),
        ({**REPORT_EXAMPLE, "include": ["mav", "consistency"]}, "json"),
        (SAMPLED, "json"),
        (SAMPLED, "csv"),
        (REPORT_EXAMPLE, "arrow"),
    ],
    ids=["report-json", "report-csv", "include", "samples-json", "samples-csv", "report-arrow"],
)
def test_analyze_writes_the_http_answer_byte_for_byte(
    http: httpx.Client,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    body: dict[str, Any],
    fmt: str,
) -> None:
    request = write(tmp_path, "request.json", body)
    out = tmp_path / f"answer.{fmt}"
    assert run(["analyze", str(request), "--format", fmt, "-o", str(out)], capsys) == (0, "")
    accept = {"csv": "text/csv", "arrow": "application/vnd.apache.arrow.stream"}.get(
        fmt, "application/json"
    )
    answer = http.post("/v1/analyses", json=body, headers={"accept": accept})
    assert answer.status_code == 200, answer.text
    assert out.read_bytes() == answer.content


@pytest.mark.live
def test_analyze_with_a_data_file_is_the_upload_answer(
    http: httpx.Client, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    request = ROOT / "examples" / "mav_fit_request.json"  # the README's example
    rest = json.loads(request.read_text())
    out = tmp_path / "answer.json"
    argv = ["analyze", str(request), "--mav-file", str(MAV_DATA), "-o", str(out)]
    assert run(argv, capsys) == (0, "")
    answer = http.post(
        "/v1/analyses/upload",
        data={"request": json.dumps(rest)},
        files={"mav_file": ("mav_data.txt", MAV_DATA.read_bytes(), "text/plain")},
    )
    assert answer.status_code == 200, answer.text
    assert out.read_bytes() == answer.content
    fit = json.loads(answer.content)["fit"]["mav"]["components"]
    assert [component["degree"] for component in fit] == [4, 7, 2]


@pytest.mark.live
def test_figure_writes_the_http_answer(
    http: httpx.Client, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    request = write(tmp_path, "request.json", REPORT_EXAMPLE)
    out = tmp_path / "comparison.png"
    argv = ["figure", "comparison", str(request), "-o", str(out), "--width", "600"]
    assert run(argv, capsys) == (0, "")
    answer = http.post("/v1/figures/comparison", params={"width": 600}, json=REPORT_EXAMPLE)
    assert answer.headers["content-type"] == "image/png"
    assert out.read_bytes() == answer.content
    svg = tmp_path / "frames.svg"
    assert run(["figure", "frames", str(request), "-o", str(svg)], capsys) == (0, "")
    assert b"<svg" in svg.read_bytes()[:500]


def test_figure_refuses_a_bad_name_size_or_a_fit_without_data(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    request = write(tmp_path, "request.json", REPORT_EXAMPLE)
    out = str(tmp_path / "x.png")
    assert run(["figure", "nope", str(request), "-o", out], capsys)[0] == 2
    assert run(["figure", "frames", str(request), "-o", out, "--width", "5"], capsys)[0] == 2
    code, err = run(["figure", "fit", str(request), "-o", out], capsys)
    assert code == 1
    assert json.loads(err)["type"].endswith("/figure-needs-data")
    assert not Path(out).exists()


BAD_BODIES = {
    "expression": b'{"mothership": {"position": ["t*cos(t)", "sinn(t)", "t"]}, "mav": '
    b'{"position": ["1", "0", "0"]}}',
    "no-usable-sample": b'{"mothership": {"position": ["t", "0", "0"]}, "mav": '
    b'{"position": ["1", "0", "0"]}}',
    "schema": b'{"mothership": {"position": ["t"]}, "mav": {"position": ["1", "0", "0"]}, "x": 1}',
    "malformed": b'{"mothership": ',
}


def same_problem(printed: dict[str, Any], answer: httpx.Response) -> None:
    expected = answer.json()
    for key in ("type", "title", "status", "detail", "errors"):
        assert printed[key] == expected[key], key


@pytest.mark.live
@pytest.mark.parametrize("name", list(BAD_BODIES))
def test_bad_input_exits_non_zero_with_the_http_problem_on_stderr(
    http: httpx.Client, tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    request = tmp_path / "request.json"
    request.write_bytes(BAD_BODIES[name])
    code, err = run(["analyze", str(request), "-o", str(tmp_path / "out.json")], capsys)
    assert code == 1
    assert not (tmp_path / "out.json").exists()
    printed = json.loads(err)
    headers = {"content-type": "application/json"}
    same_problem(printed, http.post("/v1/analyses", content=BAD_BODIES[name], headers=headers))
    assert printed["instance"] == str(request)


@pytest.mark.live
def test_the_console_script_reads_stdin_and_exits_1_on_a_problem(http: httpx.Client) -> None:
    """As a user runs it: the installed script, the request on stdin."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("UNSTEADY_FRAMES_")}
    command = [str(SCRIPT), "analyze", "-"]
    text = BAD_BODIES["expression"]
    finished = subprocess.run(command, input=text, capture_output=True, env=env, timeout=60)
    assert finished.returncode == 1
    assert finished.stdout == b""
    headers = {"content-type": "application/json"}
    same_problem(
        json.loads(finished.stderr), http.post("/v1/analyses", content=text, headers=headers)
    )
    good = json.dumps(REPORT_EXAMPLE).encode()
    finished = subprocess.run(command, input=good, capture_output=True, env=env, timeout=60)
    assert finished.returncode == 0
    assert finished.stderr == b""
    assert finished.stdout == http.post("/v1/analyses", content=good, headers=headers).content


def test_unreadable_files_are_usage_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, err = run(["analyze", str(tmp_path / "missing.json")], capsys)
    assert code == 2
    assert "cannot read" in err
    assert "missing.json" in err
    request = write(tmp_path, "request.json", {"mothership": REPORT_EXAMPLE["mothership"]})
    code, err = run(["analyze", str(request), "--mav-file", str(tmp_path / "none.txt")], capsys)
    assert code == 2
    assert "none.txt" in err


def test_a_bad_data_file_names_its_line_and_column(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = tmp_path / "bad.txt"
    data.write_text("0 1 0 0\n1 1 abc 0\n2 1 0 0\n")
    request = write(tmp_path, "request.json", {"mothership": REPORT_EXAMPLE["mothership"]})
    code, err = run(["analyze", str(request), "--mav-file", str(data)], capsys)
    problem = json.loads(err)
    assert code == 1
    assert problem["type"].endswith("/invalid-data")
    assert problem["errors"][0] == {**problem["errors"][0], "field": "mav_file", "line": 2}
    assert problem["errors"][0]["column"] == 3


def test_batch_analyses_a_folder_in_parallel_with_a_summary(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "requests"
    folder.mkdir()
    write(folder, "a_report.json", REPORT_EXAMPLE)
    write(folder, "b_sampled.json", SAMPLED)
    (folder / "c_broken.json").write_text("{")
    (folder / "notes.txt").write_text("not a request")
    out = tmp_path / "answers"
    with pytest.raises(SystemExit) as finished:
        main(["batch", str(folder), "-o", str(out), "-j", "2"])
    assert finished.value.code == 1  # one file refused
    printed = capsys.readouterr()
    assert printed.err == ""  # no progress bar: stderr is not a terminal
    table = printed.out.splitlines()
    assert table[0].split() == ["file", "samples", "consistent", "v", "max_rel", "a", "max_rel",
                                "time", "(s)"]  # fmt: skip
    report_row = table[1].split()
    assert report_row[:3] == ["a_report.json", "100", "yes"]
    assert float(report_row[3]) < 1e-12
    assert float(report_row[4]) < 1e-12
    assert table[2].split()[:3] == ["b_sampled.json", "40", "yes"]
    assert table[3].split()[:3] == ["c_broken.json", "-", "refused"]
    assert any(line.startswith("c_broken.json: malformed-json:") for line in table)
    assert table[-1].startswith("3 files, 1 refused")
    assert sorted(path.name for path in out.iterdir()) == [
        "a_report.json",
        "b_sampled.json",
        "summary.json",  # the batch's own summary, beside the answers
    ]
    # Each answer is the one `analyze` writes (and so the HTTP answer).
    single = tmp_path / "single.json"
    code, _ = run(["analyze", str(folder / "b_sampled.json"), "-o", str(single)], capsys)
    assert code == 0
    assert (out / "b_sampled.json").read_bytes() == single.read_bytes()


@pytest.mark.live
def test_batch_shows_a_progress_bar_on_a_terminal(tmp_path: Path) -> None:
    """The console script on a pseudo-terminal of 100 columns."""
    write(tmp_path, "helix.json", {**HELIX_EXAMPLE, "include": None})
    pid, fd = pty.fork()
    if pid == 0:  # the child: stdout and stderr are the terminal
        fcntl.ioctl(1, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 100, 0, 0))
        os.execv(str(SCRIPT), [str(SCRIPT), "batch", str(tmp_path), "-j", "1"])
    output = b""
    while True:
        try:
            chunk = os.read(fd, 65536)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        output += chunk
    _, status = os.waitpid(pid, 0)
    os.close(fd)
    assert os.waitstatus_to_exitcode(status) == 0
    text = output.decode()
    assert "100%|" in text
    assert "1/1" in text
    assert "helix.json" in text
    assert "1 file, 0 refused" in text


def test_batch_of_the_examples_folder_is_all_consistent(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as finished:
        main(["batch", str(ROOT / "examples" / "requests"), "-j", "1"])
    assert finished.value.code == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()[1:-1]]
    assert [row[0] for row in rows] == ["helix.json", "report.json", "report_dense.json"]
    assert all(row[2] == "yes" and float(row[3]) < 1e-12 for row in rows)


def test_batch_of_an_empty_or_missing_folder_is_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert run(["batch", str(tmp_path)], capsys)[0] == 2
    assert run(["batch", str(tmp_path / "missing")], capsys)[0] == 2


def test_serve_stays_the_default_and_lists_the_subcommands(
    capsys: pytest.CaptureFixture[str],
) -> None:
    for argv in (["--help"], ["serve", "--help"]):
        with pytest.raises(SystemExit) as finished:
            main(argv)
        assert finished.value.code == 0
        text = capsys.readouterr().out
        assert "--port" in text
        assert "analyze | figure | batch" in text
