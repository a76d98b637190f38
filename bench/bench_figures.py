"""Cost of drawing expressions on the dense grid.

Each figure of the report's example with the curves on 2000 times and the 100 samples
marked, against the same figure on the 100 samples only, best of ``--repeat``.  The job
the figure routes run in a worker (:func:`unsteady_frames.service.execution.jobs.figure_image`)
runs here, in this process, so that the dense grid can be left out by replacing
``jobs.dense_analysis`` (a worker process would not see the replacement).

    python bench/bench_figures.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from unsteady_frames.service.execution import jobs  # noqa: E402
from unsteady_frames.service.ops.settings import Settings  # noqa: E402
from unsteady_frames.service.outputs.figures.options import (  # noqa: E402
    DEFAULT_HEIGHT,
    DEFAULT_WIDTH,
    FigureFormat,
    FigureName,
)
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE  # noqa: E402
from unsteady_frames.service.schemas.requests import AnalysisRequest  # noqa: E402


def best(name: FigureName, fmt: FigureFormat, repeat: int) -> tuple[float, int]:
    """(seconds, bytes) of the fastest of ``repeat`` drawings of one figure."""
    request, settings = AnalysisRequest.model_validate(REPORT_EXAMPLE), Settings()
    times, size = [], 0
    for _ in range(repeat):
        started = time.perf_counter()
        image = jobs.figure_image(name, request, settings, fmt, DEFAULT_WIDTH, DEFAULT_HEIGHT)
        times.append(time.perf_counter() - started)
        size = len(image)
    return min(times), size


def main() -> None:
    """Print the table: each figure and format, samples only against the dense grid."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    dense_analysis = jobs.dense_analysis
    print("| figure | format | samples only ms | dense ms | dense / samples | kB | dense kB |")
    print("|---|---|---:|---:|---:|---:|---:|")
    names: tuple[FigureName, ...] = ("frames", "kinematics", "trajectory", "comparison")
    formats: tuple[FigureFormat, ...] = ("png", "svg")
    for name in names:
        for fmt in formats:
            dense = best(name, fmt, args.repeat)
            jobs.dense_analysis = lambda *_: None  # type: ignore[assignment]
            try:
                sparse = best(name, fmt, args.repeat)
            finally:
                jobs.dense_analysis = dense_analysis
            print(
                f"| {name} | {fmt} | {sparse[0] * 1e3:.0f} | {dense[0] * 1e3:.0f} | "
                f"{dense[0] / sparse[0]:.2f} | {sparse[1] // 1000} | {dense[1] // 1000} |"
            )


if __name__ == "__main__":
    main()
