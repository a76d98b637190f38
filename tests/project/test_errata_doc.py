"""docs/errata.md is generated from POST /v1/errata's answers (never edited by hand)."""

from __future__ import annotations

from pathlib import Path

from repo_scripts import load_script

ROOT = Path(__file__).resolve().parents[2]


def test_committed_errata_page_matches_the_endpoint() -> None:
    script = load_script("make_errata")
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
