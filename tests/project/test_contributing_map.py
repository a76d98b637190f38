"""CONTRIBUTING.md's map of the house names every package, and names none that is gone."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CONTRIBUTING = ROOT / "CONTRIBUTING.md"
PACKAGE_ROOT = ROOT / "src" / "unsteady_frames"
MAP_ENTRY = re.compile(r"^\*\*`(?P<path>[^`]+/)`\*\*:", re.MULTILINE)
SOURCE_PATH = re.compile(r"src/unsteady_frames[\w/.]*")


def _text() -> str:
    return CONTRIBUTING.read_text(encoding="utf-8")


def _packages() -> set[str]:
    """Return every package under src/unsteady_frames as a path with a trailing slash."""
    return {
        init.parent.relative_to(ROOT).as_posix() + "/"
        for init in PACKAGE_ROOT.rglob("__init__.py")
        if "__pycache__" not in init.parts
    }


def test_every_package_has_its_paragraph_in_the_map() -> None:
    mapped = set(MAP_ENTRY.findall(_text()))
    missing = sorted(_packages() - mapped)
    assert not missing, f"CONTRIBUTING.md's map of the house lacks a paragraph for {missing}"


def test_every_folder_the_map_names_exists() -> None:
    mapped = MAP_ENTRY.findall(_text())
    assert len(mapped) > len(_packages()), "the map names the folders beside the package too"
    gone = [path for path in mapped if not (ROOT / path).is_dir()]
    assert not gone, f"CONTRIBUTING.md's map names folders that do not exist: {gone}"
    not_packages = [
        path
        for path in mapped
        if path.startswith("src/") and not (ROOT / path / "__init__.py").is_file()
    ]
    assert not not_packages, f"the map names source folders that are not packages: {not_packages}"


def test_every_source_path_contributing_names_exists() -> None:
    named = sorted({path.rstrip(".") for path in SOURCE_PATH.findall(_text())})
    assert named
    gone = [path for path in named if not (ROOT / path).exists()]
    assert not gone, f"CONTRIBUTING.md names paths that do not exist: {gone}"
