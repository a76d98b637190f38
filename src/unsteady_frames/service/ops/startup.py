"""What the ``unsteady-frames`` command does first, before the app's heavy imports.

- :func:`seed_numba_cache`: where the numba cache folder is empty (a container's
  ``/tmp`` mounted fresh, as the read-only deployments do), fill it from the
  image's copy warmed at build time, so the kernels load instead of compiling.
- :func:`start_forkserver`: start the worker processes' forkserver at once, so
  that its preload (numba, sympy, the kernels from the disk cache) runs on the
  second core while this process imports the app, instead of after it.

Standard library only: importing this module costs nothing.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from multiprocessing import forkserver, get_context
from pathlib import Path

STARTED = time.monotonic()
"""When this module was imported (the fallback of :func:`since_start`)."""

PRELOAD = ["unsteady_frames.service.execution.jobs", "unsteady_frames.core.preload"]
"""Imported once by the forkserver, so a new worker starts in milliseconds, its kernels
compiled."""

SEED_VARIABLE = "UNSTEADY_FRAMES_NUMBA_SEED"
"""A folder holding a numba cache warmed at build time (read-only is fine): copied into
an empty ``NUMBA_CACHE_DIR`` at start."""


def since_start() -> float:
    """Return the seconds since this process started (Linux), else since :data:`STARTED`."""
    try:
        fields = Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()
        started = int(fields[19]) / os.sysconf("SC_CLK_TCK")  # field 22: start, in ticks
        return time.clock_gettime(time.CLOCK_BOOTTIME) - started
    except (OSError, ValueError, IndexError, AttributeError):
        return time.monotonic() - STARTED


@contextmanager
def safe_path() -> Iterator[None]:
    """Start the forkserver without the working directory on its ``sys.path``.

    It runs as ``python -c``, whose ``sys.path[0]`` is the working directory
    (Python 3.11 ignores the parent's path while preloading): another checkout
    there would be imported in place of the installed service.
    """
    before = os.environ.get("PYTHONSAFEPATH")
    os.environ["PYTHONSAFEPATH"] = "1"
    try:
        yield
    finally:
        if before is None:
            os.environ.pop("PYTHONSAFEPATH", None)
        else:
            os.environ["PYTHONSAFEPATH"] = before


def ensure_forkserver() -> None:
    """Start the forkserver with :data:`PRELOAD` unless it runs (returns at once)."""
    get_context("forkserver").set_forkserver_preload(PRELOAD)
    with safe_path():
        forkserver.ensure_running()


def _copy_if_newer(source: str, target: str) -> None:
    """Copy one file, times kept, unless ``target`` is as new; atomic for a concurrent reader."""
    if os.path.exists(target) and os.path.getmtime(target) >= os.path.getmtime(source):
        return
    partial = f"{target}.{os.getpid()}.partial"
    shutil.copy2(source, partial)  # modification time kept: numba's index checks it
    os.replace(partial, target)


def seed_numba_cache() -> bool:
    """Fill ``NUMBA_CACHE_DIR`` from ``UNSTEADY_FRAMES_NUMBA_SEED``; whether it copied.

    Only when both are set and the seed is a folder.  A file of the cache as new
    as the seed's is kept (a cache that outlived a restart has entries written
    at run time); an older one (a volume's cache from an older image) is
    replaced.  The build
    warms the cache at the very path it has at run time, so every entry hits,
    the report example's generated modules too (numba keys those by their
    folder, which a copy elsewhere would change).
    """
    cache = os.environ.get("NUMBA_CACHE_DIR")
    seed = os.environ.get(SEED_VARIABLE)
    if not cache or not seed or not Path(seed).is_dir():
        return False
    try:
        shutil.copytree(seed, cache, copy_function=_copy_if_newer, dirs_exist_ok=True)
    except (OSError, shutil.Error):  # the kernels compile instead (slower, still correct)
        return False
    return True


def _cache_folder() -> Path:
    """Numba's cache folder: ``NUMBA_CACHE_DIR``, else the core's default.

    The same folder as :func:`unsteady_frames.core.kernels.default_cache_dir` (not imported here:
    it imports the whole core).
    """
    folder = os.environ.get("NUMBA_CACHE_DIR")
    if not folder:
        base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        folder = str(Path(base) / "unsteady-frames" / "numba")
    return Path(folder)


def _cache_warm() -> bool:
    """Whether numba's cache folder holds compiled kernels (a file ``*.nbi`` anywhere in it)."""
    try:
        return next(_cache_folder().rglob("*.nbi"), None) is not None
    except OSError:
        return False


def _cache_writable() -> bool:
    """Whether numba's cache folder (:func:`_cache_folder`) is writable."""
    folder = _cache_folder()
    try:
        Path(folder).mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        return False
    return True


def start_forkserver(uvicorn_workers: int) -> bool:
    """Start the forkserver now when this process will serve the app; whether it did.

    With one uvicorn worker the app runs in this process and its pools use this
    forkserver.  Not with several (each uvicorn worker starts its own), nor
    where numba's cache folder is read-only: the core then copies it to the
    temporary directory at import, which this process must do first.  Nor
    with a cold cache (no compiled kernel in it, the first start after an
    install): its preload would then compile for seconds on the core this
    process needs to bind the port, so the app's lifespan starts it once the
    app is imported (``/healthz`` answers meanwhile; ``/readyz`` waits).
    """
    if uvicorn_workers != 1 or not _cache_writable() or not _cache_warm():
        return False
    ensure_forkserver()
    return True
