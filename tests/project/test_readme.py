"""The README is short, keeps the quick start's two commands, and its links and example hold.

The commands are the ones CI and users run, byte for byte; the example's numbers
are the service's answer to the report's example.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from unsteady_frames.service.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
QUICK_START = (
    "python3 -m venv .venv && .venv/bin/pip install -e . && .venv/bin/unsteady-frames",
    "python3 -m venv .venv && .venv/bin/pip install -e '.[test]' && .venv/bin/python -m pytest -q",
)
LINK = re.compile(r"\]\(([^)#]+)(?:#[^)]*)?\)")
NUMBER = re.compile(r"-?\d+\.\d+(?:e-?\d+)?")


def _readme() -> str:
    return README.read_text(encoding="utf-8")


def test_the_readme_is_at_most_300_lines() -> None:
    assert len(_readme().splitlines()) <= 300


@pytest.mark.parametrize("command", QUICK_START)
def test_the_quick_start_commands_are_there_byte_for_byte(command: str) -> None:
    assert f"\n    {command}\n" in _readme()


def test_every_relative_link_resolves() -> None:
    targets = [t for t in LINK.findall(_readme()) if not t.startswith(("http://", "https://"))]
    assert targets
    missing = [t for t in targets if not (ROOT / t).exists()]
    assert not missing, f"README.md links to missing files: {missing}"


def test_the_example_shows_the_answer_to_the_report_example(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    example = _readme().split("Abridged", 1)[1].split("\n\n", 2)[1]
    numbers = NUMBER.findall(example)
    assert len(numbers) > 10
    out = tmp_path / "report.json"
    with pytest.raises(SystemExit) as finished:
        main(["analyze", str(ROOT / "examples" / "requests" / "report.json"), "-o", str(out)])
    assert finished.value.code in (0, None), capsys.readouterr().err
    answer = out.read_text(encoding="utf-8")
    absent = [n for n in numbers if not re.search(rf"[\[,:]{re.escape(n)}[\],]", answer)]
    assert not absent, f"numbers of the README's example not in the answer: {absent}"
