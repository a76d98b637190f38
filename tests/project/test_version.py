"""The version is written once (client/unsteady_frames_client/_version.py); every place agrees.

The two pyproject files read it through setuptools' ``attr`` directive, the app
takes the installed distribution's, the committed OpenAPI document is generated
from the app, and the deploy files' image tags (YAML, which cannot compute) are
checked here.
"""

from __future__ import annotations

import json
import re
import tomllib
from importlib import import_module, metadata
from pathlib import Path

import pytest

from unsteady_frames.service.api.app import DISTRIBUTION, create_app
from unsteady_frames_client import __version__

ROOT = Path(__file__).resolve().parents[2]
PYPROJECTS = [ROOT / "pyproject.toml", ROOT / "client" / "pyproject.toml"]
IMAGE_TAG = re.compile(r"unsteady-frames:([0-9][^\s\"']*)")


def test_the_version_is_a_release_number() -> None:
    assert re.fullmatch(r"[0-9]+\.[0-9]+\.[0-9]+", __version__)


@pytest.mark.parametrize("path", PYPROJECTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_each_pyproject_reads_the_version_instead_of_writing_it(path: Path) -> None:
    config = tomllib.loads(path.read_text(encoding="utf-8"))
    assert "version" not in config["project"]
    assert "version" in config["project"]["dynamic"]
    module, _, name = config["tool"]["setuptools"]["dynamic"]["version"]["attr"].rpartition(".")
    assert module == "unsteady_frames_client._version"
    assert getattr(import_module(module), name) == __version__


def test_the_installed_distribution_has_the_version() -> None:
    installed = metadata.version(DISTRIBUTION)
    assert installed == __version__, f"installed {installed}: run pip install -e '.[test]'"


def test_the_app_and_its_openapi_document_carry_the_version() -> None:
    app = create_app()
    assert app.version == __version__
    assert app.openapi()["info"]["version"] == __version__
    committed = json.loads((ROOT / "openapi" / "openapi.json").read_text(encoding="utf-8"))
    assert committed["info"]["version"] == __version__


def test_the_deploy_files_tag_the_image_with_the_version() -> None:
    files = sorted((ROOT / "deploy").rglob("*.yaml"))
    tags = {
        (path.relative_to(ROOT).as_posix(), tag)
        for path in files
        for tag in IMAGE_TAG.findall(path.read_text(encoding="utf-8"))
    }
    assert tags, "no image tag found under deploy/"
    wrong = sorted(f"{path}: {tag}" for path, tag in tags if tag != __version__)
    assert not wrong, f"image tags differ from {__version__}: {wrong}"
