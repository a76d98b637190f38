"""Print the calibration of the uncertainty bands as a table (issue 15's Monte Carlo).

Run: ``python scripts/calibration_table.py`` (``--draws 200 --seed 17`` as
the slow test; ``--samples 50 --noise 1e-2`` for one corner, ``--fit
spline`` for one fit; ``--example`` for the README's example table instead).

For each fit, sample count n and noise sigma: over ``--draws`` noise draws
of issue 15's rbar under a slow helix mothership, the percentage of the
interior 90 % of the samples (and nonzero components) whose truth lies
inside the 2-sigma band, for rbar, rbar', rbar'' and the MAV's v and a
(direct).  It is ``coverage`` of tests/core/test_uncertainty.py, which
``test_bands_are_calibrated`` (``python -m pytest -m slow``) asserts in
90 % to 99 %.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.core.test_uncertainty import (
    CALIBRATION_NOISE,
    CALIBRATION_SAMPLES,
    coverage,
    interior,
    noisy,
    rbar_truth,
)

from unsteady_frames.core.fitting import fit_polynomial, fit_spline
from unsteady_frames.core.fitting.bands import derivative_bands

COLUMNS = ("position", "velocity", "acceleration", "mav.v", "mav.a")


def example(seeds: int = 20) -> None:
    """Print the README's example: issue 15's case, errors and bands, means over seeds 0 .. 19.

    Errors of rbar, rbar', rbar'' relative to the truth's largest value over
    the whole grid and (in brackets) its interior 90 %; the largest 1-sigma
    band of rbar'' (components T and N) on the interior, same scale.
    """
    n = 200
    inner = interior(n)
    print(f"200 samples, sigma 1e-3, means over seeds 0 to {seeds - 1}")
    print("| fit | rbar | rbar' | rbar'' | band of rbar'' |")
    print("|---|---|---|---|---|")
    for name, fit in (("polynomial auto (AICc)", fit_polynomial), ("spline auto", fit_spline)):
        rows = []
        for seed in range(seeds):
            t, samples = noisy(n, 1e-3, np.random.default_rng(seed))
            exact = rbar_truth(t)
            fitted = fit(samples)
            values, bands = fitted.derivatives(t, 2), derivative_bands(fitted, t, 2)
            row = []
            for k in range(3):
                error = np.abs(values[k] - exact[k]) / np.max(np.abs(exact[k]))
                row += [float(error.max()), float(error[inner].max())]
            row.append(float(bands[2][inner][:, :2].max() / np.max(np.abs(exact[2]))))
            rows.append(row)
        m = np.mean(rows, axis=0)
        cells = " | ".join(f"{m[2 * k]:.2g} ({m[2 * k + 1]:.2g})" for k in range(3))
        print(f"| {name} | {cells} | {m[6]:.2g} |")


def main(argv: list[str] | None = None) -> int:
    """Print one table row per (fit, n, noise); return 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=200)
    parser.add_argument("--seed", type=int, default=17)
    parser.add_argument("--fit", choices=("polynomial", "spline"), action="append")
    parser.add_argument("--samples", type=int, action="append")
    parser.add_argument("--noise", type=float, action="append")
    parser.add_argument("--example", action="store_true")
    args = parser.parse_args(argv)
    if args.example:
        example()
        return 0
    print(f"draws {args.draws}, seed {args.seed}; % of interior samples inside 2 sigma")
    print("| fit | n | noise | rbar | rbar' | rbar'' | MAV v | MAV a | s |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for method in args.fit or ("polynomial", "spline"):
        for n in args.samples or CALIBRATION_SAMPLES:
            for sigma in args.noise or CALIBRATION_NOISE:
                start = time.perf_counter()
                fractions = coverage(method, n, sigma, args.draws, args.seed, mav=True)
                cells = " | ".join(f"{100 * fractions[c]:.1f}" for c in COLUMNS)
                elapsed = time.perf_counter() - start
                print(f"| {method} | {n} | {sigma:g} | {cells} | {elapsed:.0f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
