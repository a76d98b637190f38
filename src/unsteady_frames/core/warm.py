"""Compile (or load from numba's disk cache) every kernel before the first request needs it.

``python -m unsteady_frames.core.warm`` does it, plus the report example's compiled
expressions, and prints the times and the cache folder: the container image
runs it at build time, so that its disk cache is warm and the kernels load
in a fraction of a second at start (docs/benchmarks.md, "Container start to
ready").
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from unsteady_frames.core.kernels import backend
from unsteady_frames.core.kinematics import arrays, steps

_KERNEL_MODULES = ("unsteady_frames.core.kernels.", "unsteady_frames.core.kinematics.")
"""Where the compiled dispatchers live (the references there have none)."""


def warm_up() -> float:
    """Run each kernel once on two samples of a helix; the seconds it took."""
    start = time.perf_counter()
    t = np.array([0.0, 0.5])
    d = np.empty((5, 2, 3))
    for k in range(5):  # derivatives of (cos t, sin t, t)
        d[k, :, 0] = np.cos(t + k * np.pi / 2)
        d[k, :, 1] = np.sin(t + k * np.pi / 2)
        d[k, :, 2] = t if k == 0 else (1.0 if k == 1 else 0.0)
    dt = np.full(2, 0.5)
    finite = np.ones(2, dtype=bool)
    curve = arrays.CurveArrays.allocate(2)
    steps.inputs(d, arrays.InputArrays.allocate(2))
    scaled = steps.needs_scaling(d, 1, 4)
    steps.curve(d, dt, finite, scaled, curve)
    shared = arrays.PathInputs(d, d[:4], curve.curved, finite, scaled)
    transport = arrays.TransportArrays.allocate(2)
    steps.transport(shared, transport)
    direct = arrays.DirectArrays.allocate(2)
    steps.direct(shared, direct)
    steps.euler(direct.frame_q, direct.frame_q_rate, curve.curved, arrays.EulerArrays.allocate(2))
    motion = arrays.MotionArrays.allocate(2)
    steps.motion(transport.velocity_gs, transport.acceleration_gs, finite, dt, motion)
    steps.compare(t, transport.velocity_gs, direct.velocity_gs, finite)
    steps.orthonormality(direct.frame_q, finite)
    steps.frenet_rate_bounds(d, scaled)
    if backend() == "numba":
        from unsteady_frames.core.kinematics.comparison_kernel import all_finite

        all_finite(direct.frame_q.reshape(-1))
    return time.perf_counter() - start


def compiled_in_this_process() -> int:
    """Return how many kernel signatures numba compiled in this process.

    The cache misses of every dispatcher of the imported kernel modules
    (:mod:`unsteady_frames.core.kernels` and the ``*_kernel`` modules of
    :mod:`unsteady_frames.core.kinematics`): 0 when each kernel this process
    called was loaded from numba's disk cache (and on the numpy backend).
    """
    misses = 0
    for name, module in list(sys.modules.items()):
        if not name.startswith(_KERNEL_MODULES):
            continue

        for value in list(vars(module).values()):
            stats = getattr(value, "stats", None)
            if stats is not None and hasattr(value, "py_func"):
                misses += sum(stats.cache_misses.values())
    return misses


def warm_report_example() -> float:
    """Compile the report example's expression loops (:mod:`core.expressions.compiled`).

    With the core's default limits; another process's trajectories of the same
    texts generate the same code and load it from numba's disk cache.
    Returns the seconds it took.
    """
    from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
    from unsteady_frames.core.expressions.trajectory import compile_trajectory
    from unsteady_frames.core.pipeline import MAV_RELATIVE_ORDER, MOTHERSHIP_ORDER

    start = time.perf_counter()
    compile_trajectory(REPORT_MOTHERSHIP, max_order=MOTHERSHIP_ORDER).compile_loop()
    compile_trajectory(REPORT_MAV, max_order=MAV_RELATIVE_ORDER).compile_loop()
    return time.perf_counter() - start


def main() -> None:
    """Warm the kernels and the report example's loops; say how long it took."""
    seconds = warm_up()
    print(f"kernels ({backend()}) ready in {seconds:.2f} s, {compiled_in_this_process()} compiled")
    seconds = warm_report_example()
    print(f"the report example's compiled expressions ready in {seconds:.2f} s")
    print(f"numba's disk cache: {os.environ.get('NUMBA_CACHE_DIR')}")


if __name__ == "__main__":
    main()
