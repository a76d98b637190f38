"""``unsteady-frames batch`` on its process pool: ``--jobs 2`` against ``--jobs 1``, wall and CPU.

    python bench/bench_batch.py [--files 32] [--samples 100000] [--rounds 2]

Writes ``--files`` copies of the report example at ``--samples`` samples (every
group) and runs ``unsteady-frames batch DIR -o OUT --format arrow --jobs J``
with J = 1 and 2, in alternating order, each round in the same run.  For each
command it prints the wall time and the CPU time of the whole process tree:
this process is made the tree's subreaper (Linux ``PR_SET_CHILD_SUBREAPER``),
so the workers' forkserver, orphaned when the command exits, is reaped here
and every process's CPU time adds up in ``RUSAGE_CHILDREN``.  The figures:

- wall ratio: seconds with 1 worker / seconds with 2 (the speed-up a user sees;
  on a machine that other work loads it is capped by the CPU the batch gets);
- idle-core estimate: C1 / (S + (C2 - S) / 2), with C1 and C2 the CPU of the
  commands and S the CPU of the command's start (measured first, as the
  command on one tiny request): the speed-up on two idle cores if the start is
  serial and the rest spreads over both cores.  It says what the pool itself
  costs (a second worker's start, dispatch), free of the other load.
Results: docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import resource
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from unsteady_frames.service.schemas.examples import HELIX_EXAMPLE, REPORT_EXAMPLE

PR_SET_CHILD_SUBREAPER = 36


def become_subreaper() -> None:
    """Adopt the orphans of the commands started here, so that their CPU time is counted."""
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_CHILD_SUBREAPER) failed")


def children_cpu() -> float:
    """Return the user plus system CPU seconds of every process reaped here so far."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def reap_orphans() -> None:
    """Wait for every adopted process (the forkserver ends when its command has)."""
    while True:
        try:
            os.waitpid(-1, 0)
        except ChildProcessError:
            return


def run_batch(folder: Path, out: Path, jobs: int) -> tuple[float, float]:
    """Run the command with ``--jobs jobs``; (wall s, CPU s of its process tree)."""
    command = shutil.which("unsteady-frames") or "unsteady-frames"
    argv = [command, "batch", str(folder), "-o", str(out), "--format", "arrow", "-j", str(jobs)]
    cpu_before = children_cpu()
    start = time.perf_counter()
    finished = subprocess.run(argv, stdout=subprocess.PIPE, text=True, check=False)
    wall = time.perf_counter() - start
    reap_orphans()
    assert finished.returncode == 0, finished.stdout
    return wall, children_cpu() - cpu_before


def main() -> None:
    """Write the requests, time the command with 1 and 2 workers, print the ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=int, default=32)
    parser.add_argument("--samples", type=int, default=100_000)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    become_subreaper()
    body = {**REPORT_EXAMPLE, "time": {"start": 0.0, "stop": 6.0, "samples": args.samples}}
    print(f"{args.files} files of {args.samples} samples, Arrow; {os.cpu_count()} cores, "
          f"load average {os.getloadavg()[0]:.1f}")  # fmt: skip
    totals = {1: [0.0, 0.0], 2: [0.0, 0.0]}
    with tempfile.TemporaryDirectory() as scratch:
        folder, out = Path(scratch) / "requests", Path(scratch) / "answers"
        tiny = Path(scratch) / "tiny"
        tiny.mkdir()
        (tiny / "helix.json").write_text(json.dumps(HELIX_EXAMPLE))
        _, start_cpu = run_batch(tiny, out, 1)
        print(f"start of the command (one tiny request): {start_cpu:.2f} s CPU")
        folder.mkdir()
        for index in range(args.files):
            (folder / f"request_{index:03d}.json").write_text(json.dumps(body))
        for round_ in range(args.rounds):
            for jobs in (1, 2) if round_ % 2 == 0 else (2, 1):
                wall, cpu = run_batch(folder, out, jobs)
                totals[jobs][0] += wall
                totals[jobs][1] += cpu
                print(f"round {round_ + 1}, --jobs {jobs}: {wall:7.2f} s wall, "
                      f"{cpu:7.2f} s CPU")  # fmt: skip
    (wall_1, cpu_1), (wall_2, cpu_2) = totals[1], totals[2]
    print(f"wall ratio (--jobs 1 / --jobs 2): {wall_1 / wall_2:.2f}")
    rounds = args.rounds
    estimate = cpu_1 / (rounds * start_cpu + (cpu_2 - rounds * start_cpu) / 2)
    print(f"idle-core estimate C1 / (S + (C2 - S) / 2): {estimate:.2f}")
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
