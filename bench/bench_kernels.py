"""Where one analysis's time goes: each compiled kernel alone, and the report's checks.

Usage::

    python bench/bench_kernels.py              # kernels at N = 10^4, checks at N = 100
    python bench/bench_kernels.py --samples 1000000

Part 1 times every step of :mod:`unsteady_frames.core.kinematics.steps` alone on one chunk of the
report example (best of ``--repeats``, ms), beside the floor of evaluating the
derivatives with the compiled loops.  Part 2 times ``unsteady_frames.core.analysis.analyze`` at
N = 100, where per-call costs dominate, and the share of the report's stencil
checks and identities in it (each wrapped by a timer: the wrappers add a few
microseconds per call).
"""

from __future__ import annotations

import argparse
import collections
import functools
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.bench_core import grid, warm_bodies

from unsteady_frames.core import analysis, identities, kernels, pipeline, stencils
from unsteady_frames.core.kinematics import arrays, steps
from unsteady_frames.core.thresholds import local_step


def best_ms(function: Callable[[], object], repeats: int) -> float:
    """Return the best wall time of ``function()`` over ``repeats`` runs, in ms."""
    function()
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best * 1e3


def kernels_alone(n: int, repeats: int) -> None:
    """Print each kernel step's time on one chunk of ``n`` samples of the report example."""
    mothership, mav_relative = warm_bodies()
    t = grid(n)
    dt = local_step(t)
    ms = np.ascontiguousarray(mothership.derivatives(t, pipeline.MOTHERSHIP_ORDER))
    rb = np.ascontiguousarray(mav_relative.derivatives(t, pipeline.MAV_RELATIVE_ORDER))
    scratch = arrays.InputArrays.allocate(n)
    finite = scratch.finite
    ms_curve, rb_curve = arrays.CurveArrays.allocate(n), arrays.CurveArrays.allocate(n)
    steps.inputs(ms, scratch)
    steps.curve(ms, dt, finite, False, ms_curve)
    steps.curve(rb, dt, finite, False, rb_curve)
    frame = ms_curve.curved
    moved, direct = arrays.TransportArrays.allocate(n), arrays.DirectArrays.allocate(n)
    angles, motion = arrays.EulerArrays.allocate(n), arrays.MotionArrays.allocate(n)
    shared = arrays.PathInputs(ms, rb, frame, finite, False)
    rows: list[tuple[str, Callable[[], object]]] = [
        ("expression loops, both bodies", lambda: (ms_loop(t), rb_loop(t))),
        ("inputs, both bodies", lambda: (inputs(ms), inputs(rb))),
        ("needs_scaling, both bodies", lambda: (scaling(ms), scaling(rb))),
        ("curve, both bodies", lambda: (curve(ms, ms_curve), curve(rb, rb_curve))),
        ("transport", lambda: steps.transport(shared, moved)),
        ("direct", lambda: steps.direct(shared, direct)),
        ("euler", lambda: steps.euler(direct.frame_q, direct.frame_q_rate, frame, angles)),
        ("motion, both ways", lambda: (motion_of(moved), motion_of(direct))),
        ("one full-length comparison", lambda: compare(t, moved, direct, frame)),
    ]

    def ms_loop(times: np.ndarray) -> Any:
        return mothership.derivatives(times, pipeline.MOTHERSHIP_ORDER)

    def rb_loop(times: np.ndarray) -> Any:
        return mav_relative.derivatives(times, pipeline.MAV_RELATIVE_ORDER)

    def inputs(d: np.ndarray) -> int:
        return steps.inputs(d, scratch)

    def scaling(d: np.ndarray) -> bool:
        return steps.needs_scaling(d, 1, d.shape[0] - 1)

    def curve(d: np.ndarray, out: arrays.CurveArrays) -> bool:
        return steps.curve(d, dt, finite, False, out)

    def motion_of(way: arrays.TransportArrays | arrays.DirectArrays) -> bool:
        return steps.motion(way.velocity_gs, way.acceleration_gs, frame, dt, motion)

    def compare(
        times: np.ndarray, a: arrays.TransportArrays, b: arrays.DirectArrays, valid: np.ndarray
    ) -> object:
        from unsteady_frames.core.kinematics.comparison_kernel import compare as statistics

        return statistics(times, a.velocity_gs, b.velocity_gs, valid)

    print(f"kernels ({kernels.backend()}) alone on one chunk of N = {n}, best of {repeats}, ms")
    total = 0.0
    for label, function in rows:
        elapsed = best_ms(function, repeats)
        total += elapsed
        print(f"  {label:34s} {elapsed:9.3f}")
    whole = best_ms(lambda: analysis.analyze(mothership, mav_relative, t), repeats)
    print(f"  {'sum of the above':34s} {total:9.3f}  (the whole analyze: {whole:.3f})")


def checks_share(n: int, repeats: int) -> None:
    """Print analyze's time at ``n`` samples and the share of the report's checks in it."""
    spent: collections.Counter[str] = collections.Counter()
    wrapped = [
        (pipeline, "stencil_checks"),
        (pipeline, "_derivative_check"),
        (stencils, "motion_reference"),
        (stencils, "position_from_inputs"),
        (identities, "all_identities"),
        (pipeline, "frame_jet"),
        (pipeline, "checks"),
        (pipeline, "flagged_runs"),
    ]
    originals = []
    for module, name in wrapped:
        function = getattr(module, name)
        originals.append((module, name, function))

        def timed(*a: Any, _f: Any = function, _k: str = name, **k: Any) -> Any:
            start = time.perf_counter()
            try:
                return _f(*a, **k)
            finally:
                spent[_k] += time.perf_counter() - start

        setattr(module, name, functools.wraps(function)(timed))
    try:
        mothership, mav_relative = warm_bodies()
        t = grid(n)
        for _ in range(20):
            analysis.analyze(mothership, mav_relative, t)
        spent.clear()
        start = time.perf_counter()
        for _ in range(repeats):
            analysis.analyze(mothership, mav_relative, t)
        mean = (time.perf_counter() - start) / repeats
    finally:
        for module, name, function in originals:
            setattr(module, name, function)
    print(f"\nanalyze at N = {n}: {mean * 1e3:.3f} ms a call (mean of {repeats}, timers on)")
    for name, seconds in spent.most_common():
        print(f"  {name:34s} {seconds / repeats * 1e3:9.3f}")


def main() -> None:
    """Print both parts."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--samples", type=int, default=10_000, help="N of part 1")
    parser.add_argument("--repeats", type=int, default=50)
    args = parser.parse_args()
    kernels_alone(args.samples, args.repeats)
    checks_share(100, 10 * args.repeats)


if __name__ == "__main__":
    main()
