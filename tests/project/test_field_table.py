"""The guide's field tables and docs/fields.md are generated from the catalogue (never by hand)."""

from __future__ import annotations

from pathlib import Path

from repo_scripts import load_script
from unsteady_frames.core.catalogue import CATALOGUE, GROUPS, MASKS, SHAPES

ROOT = Path(__file__).resolve().parents[2]


def test_committed_field_tables_match_the_catalogue() -> None:
    script = load_script("make_field_table")
    page = script.ANSWERS.read_text(encoding="utf-8")
    assert script.START in page, f"{script.ANSWERS} lost its marker {script.START}"
    assert page == script.updated_page(page), (
        f"docs/guide/answers.md's tables are out of date; run `{script.COMMAND}` and commit it"
    )
    fields = (ROOT / "docs" / "fields.md").read_text(encoding="utf-8")
    assert fields == script.fields_document(), (
        f"docs/fields.md is out of date; run `{script.COMMAND}` and commit it"
    )


def test_every_series_is_in_the_table_once_with_its_mask() -> None:
    table = load_script("make_field_table").series_table()
    for spec in CATALOGUE:
        assert table.count(f"| `{spec.name}` |") == 1, spec.name
        assert spec.mask in MASKS
        assert spec.components in SHAPES
        assert spec.path[:-1] in GROUPS, spec.name


def test_names_are_unique_and_groups_are_prefixes() -> None:
    names = [spec.name for spec in CATALOGUE]
    assert len(names) == len(set(names))
    for prefix in GROUPS:
        assert any(spec.path[: len(prefix)] == prefix for spec in CATALOGUE), prefix
