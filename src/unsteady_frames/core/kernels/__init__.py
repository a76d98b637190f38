"""Compiled per-sample kernels (numba) and their numpy reference.

The per-sample work of an analysis chunk runs in four kernels, each a loop
over the samples that writes into preallocated arrays and computes its own
validity masks:

- :mod:`unsteady_frames.core.kernels.curve`: Frenet frame, intrinsic kinematics and the
  degeneracy classification of one curve (math.md sections 2 and 7);
- :mod:`unsteady_frames.core.kernels.transport`: Darboux omega and alpha, transport theorem
  on rho = Q rbar (section 4);
- :mod:`unsteady_frames.core.kernels.direct`: jets of T, N, B and of r = R + Q rbar
  (section 5); shares no code with the transport kernel;
- :mod:`unsteady_frames.core.kernels.euler`: 3-1-3 angles, their rates and the body rates
  from the direct path's Q and Q' (section 6);

plus :mod:`unsteady_frames.core.kernels.motion` (speed, a_T, a_N of a pair v, a).
:mod:`unsteady_frames.core.kernels.reference` implements the same functions with the
readable numpy code of :mod:`unsteady_frames.core.frenet`, :mod:`unsteady_frames.core.rotating`,
:mod:`unsteady_frames.core.direct` and :mod:`unsteady_frames.core.euler`: it is what the kernels are
tested
against, and the fallback where numba is missing.

Selection: :func:`backend` is ``"numba"`` when numba imports and the
environment variable ``UNSTEADY_FRAMES_KERNELS`` is not ``numpy``.  Numba's
compiled code is cached on disk in ``NUMBA_CACHE_DIR``, which defaults to
``$XDG_CACHE_HOME/unsteady-frames/numba`` (``~/.cache/...``) when unset, and
falls back to a copy in the temporary directory where it is read-only.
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
