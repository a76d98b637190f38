"""Importing this module compiles the kernels (or loads them from numba's disk cache).

For a forkserver's preload list (:data:`unsteady_frames.service.ops.startup.PRELOAD`, last in it):
worker processes forked from it inherit the compiled kernels and the report
example's expression loops (their generated modules stay in ``sys.modules``),
so a new or restarted worker needs no JIT of its own.  Then every object is
moved to the garbage collector's permanent generation (:func:`gc.freeze`): a
forked worker's collections no longer walk the preloaded heap (numba, LLVM,
sympy), which cost each replacement worker some 0.2 s of CPU and copied the
pages it shares with the forkserver.
"""

from __future__ import annotations

import gc

from unsteady_frames.core.warm import warm_report_example, warm_up

SECONDS = warm_up() + warm_report_example()
"""How long the warm-up took at import."""

gc.collect()
gc.freeze()
