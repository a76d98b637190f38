"""The numba backend of the per-sample maths: its selection, disk cache, decorator and warm-up.

The kernels themselves live beside their numpy references in
:mod:`unsteady_frames.core.kinematics` (``*_kernel.py`` beside ``*_reference.py``);
this package holds only what every kernel shares: :func:`backend` (which of the
two runs), the on-disk cache folder (set here, before numba is imported),
the one ``jit`` decorator (:mod:`unsteady_frames.core.kernels._jit`) and the scalar
3-vector primitives (:mod:`unsteady_frames.core.kernels.vec3`).  It imports no
other module of the core: the warm-up, which runs every kernel, is
:mod:`unsteady_frames.core.warm` (and :mod:`unsteady_frames.core.preload` for the
forkserver), outside it.

Selection: :func:`backend` is ``"numba"`` when numba imports and the
environment variable ``UNSTEADY_FRAMES_KERNELS`` is not ``numpy``.  Numba's
compiled code is cached on disk in ``NUMBA_CACHE_DIR``, which defaults to
``$XDG_CACHE_HOME/unsteady-frames/numba`` (``~/.cache/...``) when unset, and
falls back to a copy in the temporary directory where it is read-only.
The thresholds a kernel applies are passed to it as arguments on every call
(never read as globals, which numba would freeze into its cached code).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Literal

BACKEND_VARIABLE = "UNSTEADY_FRAMES_KERNELS"
"""Environment variable choosing the kernels: ``numba`` (default) or ``numpy``."""

Backend = Literal["numba", "numpy"]


def default_cache_dir() -> Path:
    """Numba's disk cache when ``NUMBA_CACHE_DIR`` is unset: a per-user cache folder."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "unsteady-frames" / "numba"


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        return False
    return True


def _configure_cache() -> None:
    """Point numba's disk cache at a writable folder before numba is imported.

    ``NUMBA_CACHE_DIR``, else :func:`default_cache_dir`.  Numba uses only a
    writable cache (it refuses to compile at all when it has none): where the
    folder is read-only (a read-only root file system with a cache warmed at
    build time), its files are copied to a folder of the temporary directory,
    which is used instead.
    """
    wanted = Path(os.environ.get("NUMBA_CACHE_DIR") or default_cache_dir())
    if not _writable(wanted):
        fallback = Path(tempfile.gettempdir()) / f"unsteady-frames-numba-{os.getuid()}"
        if wanted.is_dir():
            shutil.copytree(wanted, fallback, dirs_exist_ok=True)
        wanted = fallback
    os.environ["NUMBA_CACHE_DIR"] = str(wanted)


def _numba_importable() -> bool:
    _configure_cache()
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


NUMBA_AVAILABLE = _numba_importable()
"""Whether numba imports on this platform."""


def backend() -> Backend:
    """Return the kernels in use: ``numba`` unless numba is missing or ``numpy`` is asked."""
    wanted = os.environ.get(BACKEND_VARIABLE, "numba").strip().lower()
    if wanted == "numpy" or not NUMBA_AVAILABLE:
        return "numpy"
    return "numba"
