"""The command's first steps: seeding numba's cache, the early forkserver's conditions."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from unsteady_frames.core.kernels import default_cache_dir
from unsteady_frames.service.ops import startup


def _tree(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


@pytest.fixture
def seed(tmp_path: Path) -> Path:
    folder = tmp_path / "seed"
    (folder / "kernels_abc").mkdir(parents=True)
    (folder / "kernels_abc" / "curve.nbi").write_bytes(b"index")
    (folder / "expressions").mkdir()
    module = folder / "expressions" / "derivatives_1.py"
    module.write_text("def derivatives(): pass\n")
    os.utime(module, (1_000_000_000, 1_000_000_000))  # numba's index checks this
    return folder


def test_seed_fills_an_empty_cache_keeping_times(
    seed: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cache = tmp_path / "tmp" / "unsteady-frames" / "numba"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(cache))
    monkeypatch.setenv(startup.SEED_VARIABLE, str(seed))
    assert startup.seed_numba_cache()
    assert _tree(cache) == _tree(seed)
    copied = cache / "expressions" / "derivatives_1.py"
    assert copied.stat().st_mtime == 1_000_000_000
    assert not list(cache.rglob("*.partial"))


def test_seed_keeps_newer_files_and_replaces_older_ones(
    seed: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cache = tmp_path / "cache"
    (cache / "kernels_abc").mkdir(parents=True)
    newer = cache / "kernels_abc" / "curve.nbi"
    newer.write_bytes(b"written at run time")
    (cache / "expressions").mkdir()
    older = cache / "expressions" / "derivatives_1.py"
    older.write_text("an older image's module\n")
    os.utime(older, (999_999_999, 999_999_999))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(cache))
    monkeypatch.setenv(startup.SEED_VARIABLE, str(seed))
    assert startup.seed_numba_cache()
    assert newer.read_bytes() == b"written at run time"
    assert older.read_text() == "def derivatives(): pass\n"
    assert older.stat().st_mtime == 1_000_000_000


def test_no_seed_without_both_variables(
    seed: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(startup.SEED_VARIABLE, raising=False)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    assert not startup.seed_numba_cache()
    monkeypatch.setenv(startup.SEED_VARIABLE, str(tmp_path / "missing"))
    assert not startup.seed_numba_cache()
    assert not (tmp_path / "cache").exists()


def test_an_unwritable_cache_is_not_served_early(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(blocker / "numba"))  # unwritable, even for root
    assert not startup.start_forkserver(1)


def test_several_uvicorn_workers_start_their_own_forkservers() -> None:
    assert not startup.start_forkserver(2)


def test_the_default_cache_folder_is_the_cores(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert startup._cache_writable()
    assert default_cache_dir().is_dir()
    assert default_cache_dir() == tmp_path / "unsteady-frames" / "numba"


def test_the_process_age_is_counted_from_its_start() -> None:
    assert 0 < startup.since_start() < 24 * 3600
