"""Core speed on the report's example, against the way a sympy user does it.

Run: ``python bench/bench_core.py`` (add ``--max-exponent 7`` for N = 10^7,
which uses the streamed ``check_consistency`` and reports its peak memory).

For each N it prints:
- ``core warm``: ``analyze`` with the compiled expressions cached;
- ``core cold``: compile the expressions (parse, differentiate, lambdify) and analyze;
- ``sympy way``: compose r(t) = R + T rbar_T + N rbar_N + B rbar_B symbolically,
  differentiate twice, lambdify and evaluate r, v and a;
and the ratios sympy / core.  Times are the best of a few repeats, in ms.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import time

import numpy as np
import sympy as sp

from core.analysis import analyze, check_consistency
from core.examples import REPORT_MAV, REPORT_MOTHERSHIP, REPORT_TIME_START, REPORT_TIME_STOP
from core.expressions import trajectory as expression_trajectory
from core.expressions.trajectory import compile_trajectory


def best_of(repeats: int, function, n: int) -> float:  # type: ignore[no-untyped-def]
    """Best wall time of ``repeats`` calls ``function(n)``, in seconds."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function(n)
        best = min(best, time.perf_counter() - start)
    return best


def grid(n: int) -> np.ndarray:
    """Return ``n`` equally spaced times over the report's interval."""
    return np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, n)


def core_warm(n: int) -> None:
    """Analyse the report's example on ``n`` times, compiled expressions cached."""
    ms, mav = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    analyze(ms, mav, grid(n))


def core_cold(n: int) -> None:
    """Analyse the report's example on ``n`` times after clearing the compile cache."""
    expression_trajectory._compile.cache_clear()
    core_warm(n)


def sympy_way(n: int) -> None:
    """Compute r, v, a on ``n`` times the sympy way: differentiate symbolically, lambdify."""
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
    function = sp.lambdify(t, [list(r), list(v), list(a)], "numpy")
    np.asarray(function(grid(n)))


def peak_rss_mib_of_streamed_run(n: int) -> float:
    """Peak resident memory of a fresh process streaming N samples, MiB."""
    code = (
        "import numpy as np\n"
        "from core.analysis import check_consistency\n"
        "from core.expressions.trajectory import compile_trajectory\n"
        "from core.examples import *\n"
        f"t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, {n})\n"
        "r = check_consistency(compile_trajectory(REPORT_MOTHERSHIP), "
        "compile_trajectory(REPORT_MAV), t)\n"
        "assert r.consistent, r\n"
        # VmHWM, not ru_maxrss: Linux carries the parent's peak into ru_maxrss across exec.
        "hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')][0]\n"
        "print(int(hwm.split()[1]) / 1024)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.strip())


def main() -> None:
    """Print the three ways' times (ms) for N = 10^2 .. 10^max_exponent, and their ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-exponent", type=int, default=6)
    parser.add_argument(
        "--repeats", type=int, default=5, help="repeats of core warm up to N = 10^4 (best taken)"
    )
    args = parser.parse_args()
    print(
        f"{'N':>9} {'core warm':>11} {'core cold':>11} {'sympy way':>11} "
        f"{'sympy/warm':>11} {'sympy/cold':>11}"
    )
    for exponent in range(2, min(args.max_exponent, 6) + 1):
        n = 10**exponent
        repeats = args.repeats if n <= 10**4 else 2
        warm = best_of(repeats, core_warm, n)
        cold = best_of(2, core_cold, n)
        reference = best_of(1, sympy_way, n)
        print(
            f"{n:>9} {warm * 1e3:>11.2f} {cold * 1e3:>11.2f} {reference * 1e3:>11.1f} "
            f"{reference / warm:>11.0f} {reference / cold:>11.1f}"
        )
    if args.max_exponent >= 7:
        n = 10**7
        t = grid(n)
        ms, mav = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
        start = time.perf_counter()
        check_consistency(ms, mav, t)
        elapsed = time.perf_counter() - start
        print(
            f"N = 10^7 streamed (check_consistency): {elapsed:.1f} s, "
            f"peak RSS of a fresh process {peak_rss_mib_of_streamed_run(n):.0f} MiB"
        )
    print(
        f"peak RSS of this process: "
        f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB"
    )


if __name__ == "__main__":
    main()
