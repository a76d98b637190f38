"""``unsteady-frames batch DIR``: analyse every request file of a folder, on all cores or a cluster.

Every file directly in DIR with a suffix of
:data:`~unsteady_frames.service.cli.batch_jobs.READERS` (sorted by name; a
``*.json`` request body) is one job: read, analysed, and its answer written to
``OUT/<name>.<format>`` when ``-o OUT`` is given, the bytes ``unsteady-frames
analyze`` writes (and so the HTTP answer's), or Parquet of the Arrow answer's
table.  The jobs run on ``--jobs`` worker processes of this machine (default
one per core: :mod:`~unsteady_frames.service.cli.batch_pool`) or, with
``--scheduler ADDRESS``, on a Dask cluster
(:mod:`~unsteady_frames.service.cli.batch_cluster`); each under the HTTP
service's request budget (``UNSTEADY_FRAMES_REQUEST_TIMEOUT_S``), stopped past
it.  A progress bar shows on a terminal; a summary table follows (file,
samples, consistent, max_rel of v and of a, seconds, then each refused file's
problem and the totals), and ``OUT/summary.json`` says per file its status,
problem, seconds and answer file.  Exit status 0 when every file was answered,
1 when any was not.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path

from tqdm import tqdm

from unsteady_frames.service.cli.batch_cluster import ClusterUnavailable, connect, run_on_cluster
from unsteady_frames.service.cli.batch_jobs import (
    ANSWER_FORMATS,
    READERS,
    Job,
    Outcome,
    folder_jobs,
)
from unsteady_frames.service.cli.batch_pool import run_on_pool
from unsteady_frames.service.cli.batch_summary import (
    SUMMARY_FILE,
    summary_table,
    totals_line,
    write_summary,
)
from unsteady_frames.service.cli.local import EXIT_PROBLEM, EXIT_USAGE
from unsteady_frames.service.ops.settings import Settings, get_settings


def default_jobs() -> int:
    """One worker per core this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def build_parser() -> argparse.ArgumentParser:
    """Build the parser of ``unsteady-frames batch``."""
    suffixes = ", ".join(f"*{suffix}" for suffix in READERS)
    parser = argparse.ArgumentParser(
        prog="unsteady-frames batch",
        description=f"Analyse every request file ({suffixes}) in DIR, on this machine's cores "
        "or on a Dask cluster.",
    )
    parser.add_argument("folder", metavar="DIR", help=f"folder of request files ({suffixes})")
    parser.add_argument(
        "-o",
        "--output-dir",
        metavar="OUT",
        help=f"write each answer to OUT/<name>.<format>, and OUT/{SUMMARY_FILE}",
    )
    parser.add_argument(
        "--format", choices=ANSWER_FORMATS, default="json", help="answer format (json)"
    )
    where = parser.add_mutually_exclusive_group()
    where.add_argument(
        "-j", "--jobs", type=int, default=None, help="worker processes (default: one per core)"
    )
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the jobs on the Dask cluster of this scheduler (tcp://host:8786; "
        "needs the [cluster] extra)",
    )
    return parser


def _outcomes(
    args: argparse.Namespace, jobs: Sequence[Job], settings: Settings
) -> tuple[Iterator[Outcome], str]:
    """Start the jobs where the command line says; their outcomes and where they ran."""
    if args.scheduler is not None:
        client = connect(args.scheduler)
        workers = len(client.nthreads())

        def on_cluster() -> Iterator[Outcome]:
            with client:
                yield from run_on_cluster(jobs, client, settings)

        return on_cluster(), f"on {args.scheduler} ({workers} workers)"
    count = min(args.jobs if args.jobs is not None else default_jobs(), len(jobs))
    return run_on_pool(jobs, count, settings), f"with {count} worker{'s' if count > 1 else ''}"


def main(argv: Sequence[str] | None = None) -> int:
    """Run the subcommand; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.jobs is not None and args.jobs < 1:
        parser.error(f"--jobs must be at least 1; got {args.jobs}")
    folder = Path(args.folder)
    if not folder.is_dir():
        print(f"unsteady-frames batch: {folder} is not a folder", file=sys.stderr)
        return EXIT_USAGE
    output_dir = None if args.output_dir is None else Path(args.output_dir).resolve()
    jobs = folder_jobs(folder.resolve(), output_dir, args.format)
    if not jobs:
        print(f"unsteady-frames batch: no request files in {folder}", file=sys.stderr)
        return EXIT_USAGE
    if output_dir is not None:
        if any(job.output == output_dir / SUMMARY_FILE for job in jobs):
            print(
                f"unsteady-frames batch: an answer would overwrite {SUMMARY_FILE}", file=sys.stderr
            )
            return EXIT_USAGE
        output_dir.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    try:
        running, where = _outcomes(args, jobs, get_settings())
    except ClusterUnavailable as exc:
        print(f"unsteady-frames batch: {exc}", file=sys.stderr)
        return EXIT_USAGE
    outcomes = []
    with tqdm(total=len(jobs), unit="file", file=sys.stderr, disable=None) as progress:
        for outcome in running:
            outcomes.append(outcome)
            progress.update(1)
    sys.stdout.write(summary_table(outcomes))
    sys.stdout.write(totals_line(outcomes, time.perf_counter() - start, where))
    if output_dir is not None:
        write_summary(outcomes, output_dir)
    return 0 if all(outcome.status == "ok" for outcome in outcomes) else EXIT_PROBLEM
