"""``unsteady-frames batch`` on a process pool: 2 workers against 1, wall and CPU time.

    python bench/bench_batch.py [--files 16] [--samples 50000] [--rounds 2]

Writes ``--files`` copies of the report example at ``--samples`` samples (every
group, answered as Arrow) and runs them through the batch's pool
(:func:`~unsteady_frames.service.cli.batch_pool.run_on_pool`, what ``unsteady-frames
batch DIR -o OUT --format arrow --jobs J`` runs) with 1 and with 2 workers, in
alternating order, each round in the same run, after an untimed job that
starts the forkserver.  For each it prints the wall
time and the CPU time of this process and its process tree (the forkserver and
the workers, read with psutil while the workers still run).  The figures:

- wall ratio: seconds with 1 worker / seconds with 2 (the speed-up a user sees;
  on a machine that other work loads it is capped by the CPU the batch gets);
- CPU-bound ratio: 2 x (CPU with 1 worker / CPU with 2), the speed-up on two
  idle cores if the jobs share them evenly: what the pool costs in extra CPU.

Results: docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

import psutil

from unsteady_frames.service.cli.batch_jobs import folder_jobs
from unsteady_frames.service.cli.batch_pool import run_on_pool
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas import REPORT_EXAMPLE


def tree_cpu() -> float:
    """Return the user plus system CPU seconds of this process and its living descendants."""
    me = psutil.Process()
    total = 0.0
    for process in [me, *me.children(recursive=True)]:
        try:
            times = process.cpu_times()
        except psutil.NoSuchProcess:  # a worker that just exited
            continue
        total += times.user + times.system
    return total


def run_batch(folder: Path, out: Path, workers: int, settings: Settings) -> tuple[float, float]:
    """Run every job of ``folder`` on ``workers`` processes; (wall s, CPU s) of the batch."""
    jobs = folder_jobs(folder, out, "arrow")
    cpu_before = tree_cpu()
    start = time.perf_counter()
    done = 0
    wall = cpu = 0.0
    for outcome in run_on_pool(jobs, workers, settings):
        assert outcome.status == "ok", outcome.problem
        done += 1
        if done == len(jobs):  # the workers still run: their CPU is readable
            wall = time.perf_counter() - start
            cpu = tree_cpu() - cpu_before
    return wall, cpu


def main() -> None:
    """Write the requests, time the batch with 1 and 2 workers, print the ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=int, default=16)
    parser.add_argument("--samples", type=int, default=50_000)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    settings = Settings(request_timeout_s=600.0)
    body = {**REPORT_EXAMPLE, "time": {"start": 0.0, "stop": 6.0, "samples": args.samples}}
    print(f"{args.files} files of {args.samples} samples, Arrow; {os.cpu_count()} cores, "
          f"load average {os.getloadavg()[0]:.1f}")  # fmt: skip
    with tempfile.TemporaryDirectory() as scratch:
        folder, out = Path(scratch) / "requests", Path(scratch) / "answers"
        folder.mkdir()
        out.mkdir()
        for index in range(args.files):
            (folder / f"request_{index:03d}.json").write_text(json.dumps(body))
        warm = Path(scratch) / "warm"
        warm.mkdir()
        (warm / "request.json").write_text(json.dumps(body))
        run_batch(warm, out, 1, settings)  # starts the forkserver (its imports): not counted
        totals = {1: [0.0, 0.0], 2: [0.0, 0.0]}
        for round_ in range(args.rounds):
            for workers in (1, 2) if round_ % 2 == 0 else (2, 1):
                wall, cpu = run_batch(folder, out, workers, settings)
                totals[workers][0] += wall
                totals[workers][1] += cpu
                print(f"round {round_ + 1}, {workers} worker(s): {wall:7.2f} s wall, "
                      f"{cpu:7.2f} s CPU")  # fmt: skip
    (wall_1, cpu_1), (wall_2, cpu_2) = totals[1], totals[2]
    print(f"wall ratio (1 worker / 2): {wall_1 / wall_2:.2f}")
    print(f"CPU-bound ratio 2 x (CPU 1 / CPU 2): {2 * cpu_1 / cpu_2:.2f}")
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
