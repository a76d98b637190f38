"""requirements.lock pins every runtime dependency of pyproject.toml, with hashes.

The container image installs the lock and nothing else, so a dependency added
to pyproject.toml but not to the lock would be missing from the image.  The
lock is generated (never edited by hand) by ``scripts/lock.sh``.
"""

from __future__ import annotations

import re
import tomllib
from importlib import metadata
from pathlib import Path

from packaging.markers import Marker
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[2]
LOCK = ROOT / "requirements.lock"
COMMAND = "scripts/lock.sh"
IMAGE_ENVIRONMENT = {
    "python_version": "3.11",
    "python_full_version": "3.11.0",
    "sys_platform": "linux",
    "platform_system": "Linux",
}
"""Marker values of the image's interpreter (CPython 3.11 on Linux), which the lock targets."""

_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;\\]+)", re.MULTILINE)


def runtime_requirements() -> list[Requirement]:
    """``[project] dependencies`` of pyproject.toml."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    return [Requirement(text) for text in project["dependencies"]]


def applies(marker: Marker | None, extra: str = "") -> bool:
    """Whether a requirement's marker holds in the image."""
    return marker is None or marker.evaluate({**IMAGE_ENVIRONMENT, "extra": extra})


def locked_versions() -> dict[str, str]:
    """Canonical name -> pinned version, from requirements.lock."""
    text = LOCK.read_text(encoding="utf-8") if LOCK.exists() else ""
    return {canonicalize_name(name): version for name, version in _PIN.findall(text)}


def extra_requirements(requirement: Requirement) -> list[Requirement]:
    """List what the extras of ``requirement`` (``uvicorn[standard]``) add, per the metadata."""
    if not requirement.extras:
        return []
    declared = [Requirement(text) for text in metadata.requires(requirement.name) or []]
    return [
        sub
        for sub in declared
        if sub.marker is not None
        and any(applies(sub.marker, extra) for extra in requirement.extras)
        and not applies(sub.marker)
    ]


def test_every_runtime_dependency_is_pinned_in_the_lock() -> None:
    locked = locked_versions()
    wanted = [r for r in runtime_requirements() if applies(r.marker)]
    wanted += [sub for r in wanted for sub in extra_requirements(r)]
    missing = sorted({r.name for r in wanted if canonicalize_name(r.name) not in locked})
    assert not missing, (
        f"requirements.lock lacks {', '.join(missing)} from pyproject.toml; "
        f"regenerate it with `{COMMAND}` and commit it"
    )


def test_locked_versions_satisfy_pyproject() -> None:
    locked = locked_versions()
    stale = [
        f"{r.name}=={locked[canonicalize_name(r.name)]} (pyproject: {r.specifier})"
        for r in runtime_requirements()
        if canonicalize_name(r.name) in locked
        and not r.specifier.contains(locked[canonicalize_name(r.name)], prereleases=True)
    ]
    assert not stale, f"requirements.lock is stale: {', '.join(stale)}; run `{COMMAND}`"


def test_every_pin_carries_a_hash() -> None:
    entries = re.split(r"\n(?=[A-Za-z0-9])", LOCK.read_text(encoding="utf-8"))
    unhashed = [e.split("==")[0] for e in entries if "==" in e and "--hash=sha256:" not in e]
    assert len(locked_versions()) > 10
    assert not unhashed, f"pins without hashes: {unhashed}; run `{COMMAND}`"
