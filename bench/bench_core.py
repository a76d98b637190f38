"""Core speed on the report's example, against its floors and the way a sympy user does it.

Run: ``python bench/bench_core.py`` (``--max-exponent 7`` adds N = 10^7 streamed
with ``check_consistency`` and its peak memory; ``--sympy-max-exponent`` bounds
the slow sympy ways, 4 by default).

For each N it prints, in ms (best of a few repeats):
- ``warm``: ``analyze`` with the compiled expressions cached;
- ``cold``: compile the expressions (parse, differentiate, lambdify) and analyze;
- ``eval``: the floor of evaluating the derivatives alone (R to R'''', rbar to rbar''')
  with the lambdified numpy functions, and ``loops`` with the compiled loops
  (:mod:`unsteady_frames.core.expressions.compiled`), which ``warm`` uses as the service does;
- ``write``: the floor of writing 100 float64 series of N samples;
- ``sympy``: compose r(t) = R + T rbar_T + N rbar_N + B rbar_B symbolically,
  differentiate twice, lambdify and evaluate r, v and a, sympy's cache cleared
  before each run (else a second run reuses the first one's derivatives);
- ``sympy cse``: the same with ``lambdify(..., cse=True)``, its best form;
and the ratios warm / eval, warm / write and sympy cse / warm.  Then the
issue's targets (N = 10^4 warm, N = 10^6 time and peak memory, the cold
compile), each with its floor's ratio from the same run.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from functools import partial

import numpy as np
import sympy as sp
from timing import best_of

from unsteady_frames.core import kernels
from unsteady_frames.core.analysis import analyze, check_consistency
from unsteady_frames.core.examples import (
    REPORT_MAV,
    REPORT_MOTHERSHIP,
    REPORT_TIME_START,
    REPORT_TIME_STOP,
)
from unsteady_frames.core.expressions import trajectory as expression_trajectory
from unsteady_frames.core.expressions.grammar import DEFAULT_LIMITS, ExpressionLimits
from unsteady_frames.core.expressions.trajectory import ExpressionTrajectory, compile_trajectory
from unsteady_frames.core.pipeline import MAV_RELATIVE_ORDER, MOTHERSHIP_ORDER

SERIES = 100


def grid(n: int) -> np.ndarray:
    """Return the report's time range on ``n`` samples."""
    return np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, n)


def bodies(limits: ExpressionLimits = DEFAULT_LIMITS) -> tuple[ExpressionTrajectory, ...]:
    """Return the report's trajectories, compiled to the orders the analysis consumes (cached)."""
    return (
        compile_trajectory(REPORT_MOTHERSHIP, max_order=MOTHERSHIP_ORDER, limits=limits),
        compile_trajectory(REPORT_MAV, max_order=MAV_RELATIVE_ORDER, limits=limits),
    )


NUMPY_ONLY = ExpressionLimits(max_length=DEFAULT_LIMITS.max_length + 1)
"""Other limits, so other cached trajectories: those that never compile their loops."""


def warm_bodies() -> tuple[ExpressionTrajectory, ...]:
    """Return :func:`bodies` with their compiled loops, as the service's warm-up makes them."""
    found = bodies()
    for trajectory in found:
        trajectory.compile_loop()
    return found


def core_warm(n: int) -> None:
    """Analyse ``n`` samples with the compiled expressions cached."""
    ms, mav = warm_bodies()
    analyze(ms, mav, grid(n))


def compile_cold(_: int = 0) -> None:
    """Compile both trajectories afresh (the core's cache cleared, sympy's left as it is)."""
    expression_trajectory._compile.cache_clear()
    bodies()


def core_cold(n: int) -> None:
    """Compile the expressions afresh and analyse ``n`` samples."""
    compile_cold()
    core_warm(n)


def floor_evaluate(n: int) -> None:
    """Evaluate the derivatives alone with the lambdified numpy functions (a floor)."""
    ms, mav = bodies(NUMPY_ONLY)
    t = grid(n)
    ms.derivatives(t, MOTHERSHIP_ORDER)
    mav.derivatives(t, MAV_RELATIVE_ORDER)


def floor_evaluate_compiled(n: int) -> None:
    """Evaluate the derivatives alone with the compiled loops (a floor)."""
    ms, mav = warm_bodies()
    t = grid(n)
    ms.derivatives(t, MOTHERSHIP_ORDER)
    mav.derivatives(t, MAV_RELATIVE_ORDER)


def floor_write(n: int) -> None:
    """Write 100 float64 series of ``n`` samples (a floor)."""
    out = np.empty((SERIES, n))
    out.fill(1.0)


def floor_differentiate(_: int = 0) -> None:
    """Differentiate the six components with sympy alone, to the orders compiled (a floor)."""
    t = sp.Symbol("t", real=True)
    for texts, order in ((REPORT_MOTHERSHIP, MOTHERSHIP_ORDER), (REPORT_MAV, MAV_RELATIVE_ORDER)):
        for text in texts:
            expression = sp.sympify(text, locals={"t": t})
            for _ in range(order):
                expression = expression.diff(t)


def _sympy_way(n: int, cse: bool) -> None:
    sp.core.cache.clear_cache()
    t = sp.Symbol("t", real=True)
    big_r = sp.Matrix([t * sp.cos(t), t * sp.sin(2 * t), t])
    rbar = sp.Matrix([sp.cos(t), sp.sin(2 * t), sp.cos(2 * t)])
    d1, d2 = big_r.diff(t), big_r.diff(t, 2)
    tangent = d1 / sp.sqrt(d1.dot(d1))
    c = d1.cross(d2)
    binormal = c / sp.sqrt(c.dot(c))
    normal = binormal.cross(tangent)
    r = big_r + rbar[0] * tangent + rbar[1] * normal + rbar[2] * binormal
    v = r.diff(t)
    a = v.diff(t)
    function = sp.lambdify(t, [list(r), list(v), list(a)], "numpy", cse=cse)
    np.asarray(function(grid(n)))


def sympy_way(n: int) -> None:
    """Run the sympy way on ``n`` samples."""
    _sympy_way(n, cse=False)


def sympy_way_cse(n: int) -> None:
    """Run the sympy way with ``cse=True`` on ``n`` samples."""
    _sympy_way(n, cse=True)


def peak_rss_mib(n: int, streamed: bool) -> tuple[float, float, float]:
    """Return (seconds, peak resident MiB, resident MiB before) of a fresh process's analysis.

    "Before" is the process once the libraries are imported, the expressions
    compiled and the kernels loaded: the peak less it is what the analysis took.
    """
    call = "check_consistency" if streamed else "analyze"
    code = (
        "import time\n"
        "import numpy as np\n"
        "from unsteady_frames.core.analysis import analyze, check_consistency\n"
        "from bench_core import bodies, grid\n"
        "ms, mav = bodies()\n"
        "analyze(ms, mav, grid(1000))\n"  # compile and JIT-load outside the timing
        f"t = grid({n})\n"
        "rss = [l for l in open('/proc/self/status') if l.startswith('VmRSS')][0]\n"
        "start = time.perf_counter()\n"
        f"r = {call}(ms, mav, t)\n"
        "elapsed = time.perf_counter() - start\n"
        # VmHWM, not ru_maxrss: Linux carries the parent's peak into ru_maxrss across exec.
        "hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')][0]\n"
        "print(elapsed, int(hwm.split()[1]) / 1024, int(rss.split()[1]) / 1024)\n"
    )
    here = os.path.dirname(os.path.abspath(__file__))  # bench_core and timing importable
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=here
    )
    elapsed, peak, before = out.stdout.split()
    return float(elapsed), float(peak), float(before)


def n_result_mib(n: int) -> float:
    """Return the MiB of one analysis result of N samples: its series and masks."""
    from unsteady_frames.core.series_store import SeriesStore

    store = SeriesStore(1)
    masks = len(store.masks)
    return n * (store.buffer.size * 8 + masks) / 2**20


def loop_break_even() -> None:
    """Print the compiled expression loops' cost, gain and break-even against numpy."""
    code = (
        "import os, sys, tempfile, time\n"
        "os.environ['NUMBA_CACHE_DIR'] = sys.argv[1]\n"
        "from bench_core import bodies\n"
        "ms, mav = bodies()\n"
        "start = time.perf_counter()\n"
        "ms.compile_loop(); mav.compile_loop()\n"
        "print(time.perf_counter() - start)\n"
    )
    here = os.path.dirname(os.path.abspath(__file__))  # bench_core and timing importable
    with tempfile.TemporaryDirectory() as cache:
        seconds = []
        for _ in range(2):  # uncached, then from the disk cache, each in a fresh process
            out = subprocess.run(
                [sys.executable, "-c", code, cache],
                capture_output=True,
                text=True,
                check=True,
                cwd=here,
            )
            seconds.append(float(out.stdout.strip()))
    n = 10**5
    numpy_time = best_of(5, partial(floor_evaluate, n))
    loop_time = best_of(5, partial(floor_evaluate_compiled, n))
    gain = (numpy_time - loop_time) / n
    print(
        f"  expression loops (both bodies): compile {seconds[0]:.2f} s uncached, "
        f"{seconds[1] * 1e3:.0f} ms from the disk cache; evaluation {numpy_time / n * 1e9:.0f} ns "
        f"per sample with numpy, {loop_time / n * 1e9:.0f} ns compiled; break-even "
        f"{seconds[0] / gain:.1e} samples uncached, {seconds[1] / gain:.1e} cached"
    )


def _verdict(value: float, limit: float) -> str:
    return "met" if value <= limit else "NOT met"


def main() -> None:
    """Print the table and the targets."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--max-exponent", type=int, default=6)
    parser.add_argument("--sympy-max-exponent", type=int, default=4)
    parser.add_argument(
        "--repeats", type=int, default=7, help="repeats up to N = 10^4 (best taken)"
    )
    args = parser.parse_args()
    print(f"kernels: {kernels.backend()}")
    core_warm(100)  # compile the expressions and load the kernels before timing
    header = (
        f"{'N':>9} {'warm':>9} {'cold':>9} {'eval':>9} {'loops':>9} {'write':>9} {'sympy':>9} "
        f"{'sympy cse':>10} {'warm/eval':>10} {'warm/write':>11} {'cse/warm':>9}"
    )
    print(header)
    rows: dict[int, dict[str, float]] = {}
    for exponent in range(2, min(args.max_exponent, 6) + 1):
        n = 10**exponent
        repeats = args.repeats if n <= 10**4 else 2
        row = {
            "warm": best_of(repeats, partial(core_warm, n)),
            "cold": best_of(min(repeats, 3), partial(core_cold, n)),
            "eval": best_of(repeats, partial(floor_evaluate, n)),
            "loops": best_of(repeats, partial(floor_evaluate_compiled, n)),
            "write": best_of(repeats, partial(floor_write, n)),
        }
        slow = exponent <= args.sympy_max_exponent
        row["sympy"] = best_of(1, partial(sympy_way, n)) if slow else float("nan")
        row["cse"] = best_of(1, partial(sympy_way_cse, n)) if slow else float("nan")
        rows[n] = row
        print(
            f"{n:>9} {row['warm'] * 1e3:>9.2f} {row['cold'] * 1e3:>9.2f} "
            f"{row['eval'] * 1e3:>9.2f} {row['loops'] * 1e3:>9.2f} {row['write'] * 1e3:>9.2f} "
            f"{row['sympy'] * 1e3:>9.0f} "
            f"{row['cse'] * 1e3:>10.0f} {row['warm'] / row['eval']:>10.2f} "
            f"{row['warm'] / row['write']:>11.2f} {row['cse'] / row['warm']:>9.0f}"
        )

    print("\ntargets")
    if 10**4 in rows:
        row = rows[10**4]
        print(
            f"  N = 10^4 warm: {row['warm'] * 1e3:.2f} ms (at most 3 ms: "
            f"{_verdict(row['warm'], 3e-3)}), {row['warm'] / row['eval']:.2f}x evaluating "
            f"the derivatives alone, sympy way with cse / warm = {row['cse'] / row['warm']:.0f}"
        )
    if 10**6 in rows:
        elapsed, peak, before = peak_rss_mib(10**6, streamed=False)
        row = rows[10**6]
        print(
            f"  N = 10^6: {row['warm']:.3f} s in this process, {elapsed:.3f} s in a fresh one "
            f"(at most 0.8 s: {_verdict(row['warm'], 0.8)}), {row['warm'] / row['eval']:.2f}x "
            f"evaluating the derivatives alone, {row['warm'] / row['write']:.2f}x writing "
            f"{SERIES} series; peak memory of the fresh process {peak:.0f} MiB "
            f"(under 1 GB: {_verdict(peak * 2**20, 1e9)}), of which {before:.0f} MiB before "
            f"the analysis (libraries, compiled expressions, kernels) and {peak - before:.0f} "
            f"MiB the analysis (the result alone: {n_result_mib(10**6):.0f} MiB)"
        )
    compile_time = best_of(args.repeats, partial(compile_cold, 0))
    differentiate = best_of(args.repeats, partial(floor_differentiate, 0))
    print(
        f"  cold compile of the report example: {compile_time * 1e3:.2f} ms (at most 25 ms: "
        f"{_verdict(compile_time, 25e-3)}), {compile_time / differentiate:.2f}x "
        f"differentiating with sympy alone ({differentiate * 1e3:.2f} ms)"
    )
    loop_break_even()
    if args.max_exponent >= 7:
        n = 10**7
        ms, mav = bodies()
        start = time.perf_counter()
        check_consistency(ms, mav, grid(n))
        elapsed = time.perf_counter() - start
        _, peak, _ = peak_rss_mib(n, streamed=True)
        print(
            f"  N = 10^7 streamed (check_consistency): {elapsed:.1f} s, "
            f"peak RSS of a fresh process {peak:.0f} MiB"
        )


if __name__ == "__main__":
    main()
