"""Render the report's example figures into ``docs/figures/`` (PNG, 1200 x 800).

Usage::

    .venv/bin/python scripts/make_figures.py [--out docs/figures] [--width 1200 --height 800]

The report's example (R = (t cos t, t sin 2t, t), rbar = (cos t, sin 2t, cos 2t),
100 samples on [0, 2 pi]) gives ``frames``, ``kinematics``, ``trajectory`` and
``comparison``, drawn as ``POST /v1/figures/{name}`` draws them: the curves on
2000 times, the 100 requested samples as dots.  ``examples/mav_data.txt``
(noisy samples of the same rbar) gives ``fit``, with the degrees chosen by
AICc, and ``fit_report_degrees`` with the report's degrees (4, 7, 2), whose
quadratic cannot follow cos 2t.
Issue 15's noisy case (:func:`noisy_example`) gives ``uncertainty_kinematics``,
``uncertainty_comparison`` and ``uncertainty_fit``, drawn with their 2-sigma bands.
Each file is printed with its size.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from unsteady_frames.core.analysis import analyze  # noqa: E402
from unsteady_frames.core.columnar import read_columnar  # noqa: E402
from unsteady_frames.core.examples import REPORT_MOTHERSHIP  # noqa: E402
from unsteady_frames.core.expressions.trajectory import compile_trajectory  # noqa: E402
from unsteady_frames.core.fitting.polynomial import fit_polynomial  # noqa: E402
from unsteady_frames.core.fitting.spline import fit_spline  # noqa: E402
from unsteady_frames.core.samples import Samples  # noqa: E402
from unsteady_frames.core.uncertainty import propagate  # noqa: E402
from unsteady_frames.service.compute.analysis import RunResult, run_analysis  # noqa: E402
from unsteady_frames.service.execution.jobs import dense_analysis  # noqa: E402
from unsteady_frames.service.ops.settings import Settings  # noqa: E402
from unsteady_frames.service.outputs.figures.fit import FitInput  # noqa: E402
from unsteady_frames.service.outputs.figures.render import render_figure  # noqa: E402
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE  # noqa: E402
from unsteady_frames.service.schemas.requests import AnalysisRequest  # noqa: E402

MAV_DATA = ROOT / "examples" / "mav_data.txt"
REPORT_FIT_DEGREES = (4, 7, 2)
"""The polynomial degrees the report fits to T, N and B (its section VII)."""


NOISY_SIGMA = 1e-3
NOISY_SAMPLES = 200
NOISY_SEED = 2026


def noisy_example() -> RunResult:
    """Issue 15's case: rbar = [0.6 + 0.2 sin 0.8t, 0.3 cos 0.6t, 0.1t - 0.3] on [0, 2 pi].

    200 samples with Gaussian noise sigma = 1e-3, fitted by the automatic
    quintic spline, under the report's mothership; with the 1-sigma bands.
    """
    t = np.linspace(0.0, 2.0 * np.pi, NOISY_SAMPLES)
    exact = np.column_stack([0.6 + 0.2 * np.sin(0.8 * t), 0.3 * np.cos(0.6 * t), 0.1 * t - 0.3])
    noise = NOISY_SIGMA * np.random.default_rng(NOISY_SEED).standard_normal(exact.shape)
    fitted = fit_spline(Samples(t, exact + noise))
    mothership = compile_trajectory(REPORT_MOTHERSHIP)
    result = analyze(mothership, fitted, t)
    parts = {f.name: getattr(result, f.name) for f in dataclasses.fields(result)}
    return RunResult(
        **parts, fits={"mav": fitted}, uncertainty=propagate(mothership, fitted, result)
    )


def main(argv: list[str] | None = None) -> int:
    """Draw every figure of the examples into ``--out``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    parser.add_argument("--width", type=int, default=1200)
    parser.add_argument("--height", type=int, default=800)
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    request = AnalysisRequest.model_validate(REPORT_EXAMPLE)
    settings = Settings()
    result = run_analysis(request, settings)
    dense = dense_analysis(request, result, settings)
    images: dict[str, bytes] = {}
    for name in ("frames", "kinematics", "trajectory", "comparison"):
        images[name] = render_figure(
            name,
            dense or result,
            samples=result if dense else None,
            width=args.width,
            height=args.height,
        )

    if MAV_DATA.exists():
        samples = read_columnar(MAV_DATA.read_bytes())
        for file_name, degree in (("fit", "auto"), ("fit_report_degrees", REPORT_FIT_DEGREES)):
            fitted = fit_polynomial(samples, degree)
            images[file_name] = render_figure(
                "fit", None, fit=FitInput(fitted, "mav"), width=args.width, height=args.height
            )
    else:
        print(f"skipping fit: {MAV_DATA} not found", file=sys.stderr)

    banded = noisy_example()
    for name in ("kinematics", "comparison"):
        images[f"uncertainty_{name}"] = render_figure(
            name, banded, width=args.width, height=args.height
        )
    images["uncertainty_fit"] = render_figure(
        "fit", None, fit=FitInput(banded.fits["mav"], "mav"), width=args.width, height=args.height
    )

    for file_name, image in images.items():
        path = args.out / f"{file_name}.png"
        path.write_bytes(image)
        print(
            f"{path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}: "
            f"{len(image) / 1000:.0f} kB"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
