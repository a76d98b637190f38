"""Cost of the fits and of the uncertainty bands, as ratios within one run.

Run: ``python bench/bench_uncertainty.py`` (``--quick`` for fewer sizes).

Prints two tables:

- the automatic spline (``fit_spline``) on issue 8's hard rows ``i, i%7,
  i%5, 1`` for N rows, in ms and per 1 000 rows (linear in N when that
  column is flat), beside the polynomial of automatic degree;
- the analysis of issue 15's noisy rbar (fitted, quintic spline or
  polynomial) under the report's mothership on its own N-sample grid, and
  the cost of its uncertainty bands (``propagate``) as a ratio to it.

Times are the best of a few repeats, in ms.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from timing import best_of

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.examples import REPORT_MOTHERSHIP
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.fitting.spline import fit_spline
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.uncertainty import propagate


def hard_rows(n: int) -> Samples:
    """Return ``n`` rows ``i, i % 7, i % 5, 1``: data a spline fits badly."""
    i = np.arange(n, dtype=np.float64)
    return Samples(i, np.column_stack([i % 7, i % 5, np.ones(n)]))


def noisy_rbar(n: int) -> Samples:
    """Return ``n`` noisy samples of a smooth rbar over [0, 2 pi] (noise sd 1e-3)."""
    t = np.linspace(0.0, 2.0 * math.pi, n)
    exact = np.column_stack([0.6 + 0.2 * np.sin(0.8 * t), 0.3 * np.cos(0.6 * t), 0.1 * t - 0.3])
    return Samples(t, exact + 1e-3 * np.random.default_rng(0).standard_normal(exact.shape))


def main(argv: list[str] | None = None) -> int:
    """Print the fit times per row count, then the bands' cost against the analysis's."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    sizes = (1_000, 10_000) if args.quick else (1_000, 4_000, 10_000, 100_000)

    print("| rows | spline ms | spline ms / 1 000 rows | polynomial ms |")
    print("|---:|---:|---:|---:|")
    for n in sizes:
        samples = hard_rows(n)
        spline = 1e3 * best_of(3, lambda samples=samples: fit_spline(samples))
        polynomial = 1e3 * best_of(3, lambda samples=samples: fit_polynomial(samples))
        print(f"| {n:,} | {spline:.0f} | {spline / n * 1e3:.2f} | {polynomial:.0f} |")

    print()
    print("| fit | N | analysis ms | bands ms | bands / analysis |")
    print("|---|---:|---:|---:|---:|")
    mothership = compile_trajectory(REPORT_MOTHERSHIP)
    for method in ("spline", "polynomial"):
        for n in (200, 2_000) if args.quick else (200, 2_000, 20_000):
            samples = noisy_rbar(n)
            fitted = fit_spline(samples) if method == "spline" else fit_polynomial(samples)
            t = samples.t
            result = analyze(mothership, fitted, t)
            analysis = 1e3 * best_of(5, lambda fitted=fitted, t=t: analyze(mothership, fitted, t))
            bands = 1e3 * best_of(
                3,
                lambda fitted=fitted, result=result: propagate(mothership, fitted, result),
            )
            print(f"| {method} | {n:,} | {analysis:.1f} | {bands:.0f} | {bands / analysis:.0f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
