"""The frame kinds' cost on the report's example, as ratios to Frenet in the same run.

Run: ``python bench/bench_frames.py`` (``--max-exponent 5`` for N up to 10^5).

For each N it prints the best wall time (ms) of ``analyze`` in each frame
(compiled expressions cached) and its ratio to Frenet's.  ``attitude`` uses
the report's mothership with a coning attitude sampled at 200 times; the
Bishop time includes its integration (DOP853 at rtol 1e-12), which depends
on the path's turning, not on N.  Every kind runs on the pure-numpy path.
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.spatial.transform import Rotation
from timing import best_of

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.examples import (
    REPORT_MAV,
    REPORT_MOTHERSHIP,
    REPORT_TIME_START,
    REPORT_TIME_STOP,
)
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.frames import AttitudeSpec, BishopSpec, FlightPathSpec, FrameSpec
from unsteady_frames.core.frames.attitude import attitude_from_quaternions


def specs() -> dict[str, FrameSpec | None]:
    """Return every frame kind's specification for the report's time span."""
    samples = np.linspace(REPORT_TIME_START - 0.1, REPORT_TIME_STOP + 0.1, 200)
    u = samples[:, None]
    coning = (
        Rotation.from_euler("z", 0.7 * u)
        * Rotation.from_euler("x", 0.4)
        * Rotation.from_euler("z", 2.3 * u)
    )
    return {
        "frenet": None,
        "flight_path": FlightPathSpec(),
        "bishop": BishopSpec(),
        "attitude": AttitudeSpec(attitude_from_quaternions(samples, coning.as_quat())),
    }


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--max-exponent", type=int, default=4)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    ms, mav = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    kinds = specs()
    print(
        "| N | "
        + " | ".join(kinds)
        + " | "
        + " | ".join(f"{k} / frenet" for k in kinds if k != "frenet")
        + " |"
    )
    print("|---:|" + "---:|" * (2 * len(kinds) - 1))
    for exponent in range(2, args.max_exponent + 1):
        t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 10**exponent)
        times = {
            name: best_of(args.repeats, lambda spec=spec, t=t: analyze(ms, mav, t, frame=spec))
            for name, spec in kinds.items()
        }
        base = times["frenet"]
        cells = [f"{1e3 * value:.3g}" for value in times.values()]
        ratios = [f"{value / base:.3g}" for name, value in times.items() if name != "frenet"]
        print(f"| {10**exponent:,} | " + " | ".join(cells + ratios) + " |")


if __name__ == "__main__":
    main()
