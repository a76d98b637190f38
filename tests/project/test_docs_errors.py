"""The errors page of the user guide has a row for every problem type, with its status."""

from __future__ import annotations

import re
from pathlib import Path

from unsteady_frames.service.errors.catalogue import PROBLEM_KINDS

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "guide" / "errors.md"
ROW = re.compile(r"^\| `(?P<slug>[a-z:-]+)` \| (?P<status>[0-9, ]+) \|", re.MULTILINE)


def test_every_problem_type_has_a_row_with_its_status() -> None:
    rows = {m["slug"]: m["status"] for m in ROW.finditer(PAGE.read_text(encoding="utf-8"))}
    wrong = [
        f"{kind.slug} ({kind.status}): {rows.get(str(kind.slug), 'no row')}"
        for kind in PROBLEM_KINDS
        if rows.get(str(kind.slug)) != str(kind.status)
    ]
    assert not wrong, f"docs/guide/errors.md's table disagrees with the catalogue: {wrong}"
