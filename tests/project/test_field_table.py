"""The README's field table and docs/fields.md are generated from the catalogue (never by hand)."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

from unsteady_frames.core.catalogue import CATALOGUE, GROUPS, MASKS, SHAPES

ROOT = Path(__file__).resolve().parents[2]


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "make_field_table", ROOT / "scripts" / "make_field_table.py"
    )
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_field_tables_match_the_catalogue() -> None:
    script = _script()
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert readme == script.updated_readme(readme), (
        f"README.md's field table is out of date; run `{script.COMMAND}` and commit it"
    )
    fields = (ROOT / "docs" / "fields.md").read_text(encoding="utf-8")
    assert fields == script.fields_document(), (
        f"docs/fields.md is out of date; run `{script.COMMAND}` and commit it"
    )


def test_every_series_is_in_the_table_once_with_its_mask() -> None:
    table = _script().series_table()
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
