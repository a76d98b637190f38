"""docs/errata.md is generated from POST /v1/errata's answers (never edited by hand)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "make_errata.py"


def _script():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("make_errata", SCRIPT)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["make_errata"] = module
    spec.loader.exec_module(module)
    return module


def test_committed_errata_page_matches_the_endpoint() -> None:
    script = _script()
    report, upload, _ = script.answers()
    generated = script.render(report, upload)
    committed = script.PAGE.read_text(encoding="utf-8") if script.PAGE.exists() else ""
    assert committed == generated, (
        f"docs/errata.md differs from the endpoint's answers; regenerate it with "
        f"`{script.COMMAND}` and commit it"
    )


def test_the_page_quotes_the_published_row() -> None:
    text = (ROOT / "docs" / "errata.md").read_text(encoding="utf-8")
    assert (
        "| **published** (transpose, full_position, euler_atan, omega_components) | 0.819 |" in text
    )
