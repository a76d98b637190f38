"""The settings page of the user guide has a row for every UNSTEADY_FRAMES_* variable."""

from __future__ import annotations

import re
from pathlib import Path

from unsteady_frames.service.ops.settings import Settings

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "guide" / "settings.md"
ROW = re.compile(r"^\| `(?P<name>[A-Z][A-Z0-9_]*)` \|", re.MULTILINE)
VARIABLE = re.compile(r"\bUNSTEADY_FRAMES_[A-Z0-9_]*[A-Z0-9]\b")


def _rows() -> set[str]:
    return set(ROW.findall(PAGE.read_text(encoding="utf-8")))


def test_every_setting_has_a_row() -> None:
    prefix = str(Settings.model_config.get("env_prefix", ""))
    variables = {prefix + name.upper() for name in Settings.model_fields}
    missing = sorted(variables - _rows())
    assert not missing, f"docs/guide/settings.md has no row for {missing}"


def test_every_variable_the_source_reads_has_a_row() -> None:
    sources = (ROOT / "src" / "unsteady_frames").rglob("*.py")
    variables = {v for path in sources for v in VARIABLE.findall(path.read_text(encoding="utf-8"))}
    missing = sorted(variables - _rows())
    assert not missing, f"docs/guide/settings.md has no row for {missing}"
