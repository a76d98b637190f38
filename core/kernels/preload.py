"""Importing this module compiles the kernels (or loads them from numba's disk cache).

For a forkserver's preload list (:data:`service.workers.PRELOAD`): worker
processes forked from it inherit the compiled code and need no JIT of their own.
"""

from __future__ import annotations

from core.kernels.warm import warm_up

SECONDS = warm_up()
"""How long the warm-up took at import."""
