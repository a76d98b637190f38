"""Cost of the Frenet jets' rounding bound (src/unsteady_frames/core/rounding.py) in ``analyze``.

Run: ``python bench/bench_rounding.py``.  The report's example at N = 10^2,
10^4, 10^5, analysed with the bound and without it (``motion_bounds``
answering None, the exact comparisons' plain 1e-9 as before the bound),
alternately, so that both see the same machine; prints the medians and
their ratio, and the kernel alone.
"""

from __future__ import annotations

import time

import numpy as np

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
from unsteady_frames.core.expressions import compile_trajectory
from unsteady_frames.core.kinematics.steps import frenet_rate_bounds
from unsteady_frames.core.pipeline import checks

REPEATS = {100: 60, 10_000: 30, 100_000: 8}


def _without_bound(frame, mav_relative, scaled=True):  # type: ignore[no-untyped-def]
    return None, None, None


def _seconds(function, *args) -> float:  # type: ignore[no-untyped-def]
    start = time.perf_counter()
    function(*args)
    return time.perf_counter() - start


def main() -> None:
    """Print the medians with and without the bound, per N."""
    mothership, mav = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    with_bound = checks.motion_bounds
    print("| N | with the bound (ms) | without (ms) | ratio | the kernel alone (ms) |")
    print("|---:|---:|---:|---:|---:|")
    for n, repeats in REPEATS.items():
        t = np.linspace(0.0, 2.0 * np.pi, n)
        analyze(mothership, mav, t)
        times: dict[str, list[float]] = {"with": [], "without": []}
        for _ in range(repeats):
            for name, bounds in (("with", with_bound), ("without", _without_bound)):
                checks.motion_bounds = bounds  # type: ignore[assignment]
                times[name].append(_seconds(analyze, mothership, mav, t))
        checks.motion_bounds = with_bound
        chunk = min(n, 32_768)
        d = mothership.derivatives(t[:chunk], 4)
        frenet_rate_bounds(d, False)
        kernel = np.median([_seconds(frenet_rate_bounds, d, False) for _ in range(50)])
        a, b = np.median(times["with"]), np.median(times["without"])
        print(f"| {n} | {a * 1e3:.3f} | {b * 1e3:.3f} | {a / b:.3f} | {kernel * 1e3:.3f} |")


if __name__ == "__main__":
    main()
