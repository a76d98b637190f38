"""Cost of drawing expressions on the dense grid.

Each figure of the report's example with the curves on 2000 times and the 100 samples
marked, against the same figure on the 100 samples only, in process (TestClient), best
of ``--repeat``.

    python bench/bench_figures.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fastapi.testclient import TestClient  # noqa: E402

from unsteady_frames.service.api.app import create_app  # noqa: E402
from unsteady_frames.service.api.routes import figures  # noqa: E402
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE  # noqa: E402


def best(client: TestClient, name: str, fmt: str, repeat: int) -> tuple[float, int]:
    """(seconds, bytes) of the fastest of ``repeat`` requests for one figure."""
    times, size = [], 0
    for _ in range(repeat):
        started = time.perf_counter()
        response = client.post(f"/v1/figures/{name}?format={fmt}", json=REPORT_EXAMPLE)
        times.append(time.perf_counter() - started)
        response.raise_for_status()
        size = len(response.content)
    return min(times), size


def main() -> None:
    """Print the table: each figure and format, samples only against the dense grid."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    dense_analysis = figures.dense_analysis
    print("| figure | format | samples only ms | dense ms | dense / samples | kB | dense kB |")
    print("|---|---|---:|---:|---:|---:|---:|")
    with TestClient(create_app()) as client:
        for name in ("frames", "kinematics", "trajectory", "comparison"):
            for fmt in ("png", "svg"):
                dense = best(client, name, fmt, args.repeat)
                figures.dense_analysis = lambda *_: None  # type: ignore[assignment]
                try:
                    sparse = best(client, name, fmt, args.repeat)
                finally:
                    figures.dense_analysis = dense_analysis
                print(
                    f"| {name} | {fmt} | {sparse[0] * 1e3:.0f} | {dense[0] * 1e3:.0f} | "
                    f"{dense[0] / sparse[0]:.2f} | {sparse[1] // 1000} | {dense[1] // 1000} |"
                )


if __name__ == "__main__":
    main()
