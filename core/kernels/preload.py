"""Importing this module compiles the kernels (or loads them from numba's disk cache).

For a forkserver's preload list (:data:`service.workers.PRELOAD`): worker
processes forked from it inherit the compiled kernels and the report
example's expression loops (their generated modules stay in ``sys.modules``),
so a new or restarted worker needs no JIT of its own.
"""

from __future__ import annotations

from core.kernels.warm import warm_report_example, warm_up

SECONDS = warm_up() + warm_report_example()
"""How long the warm-up took at import."""
