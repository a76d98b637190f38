"""``unsteady-frames batch DIR``: analyse every request file of a folder, in parallel.

Every ``*.json`` file directly in DIR (sorted by name) is one request body.
The files are analysed in worker processes (``--jobs``, default one per
core), with a progress bar on a terminal, and each answer is written to
``OUT/<name>.json`` (or ``.csv``) when ``-o OUT`` is given: the bytes of
:func:`unsteady_frames.service.execution.jobs.encode_analysis`, as over HTTP.  A summary table
follows (file, samples, consistent, max_rel of v and of a, seconds), then
each failed file's problem.  Exit status 0 when every file was analysed, 1
when any was refused.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from collections.abc import Iterable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from unsteady_frames.service.cli.analyze import OUTPUT_FORMATS
from unsteady_frames.service.cli.local import EXIT_PROBLEM, EXIT_USAGE, UsageError, load_request
from unsteady_frames.service.compute.analysis import run_analysis
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.execution.jobs import encode_analysis
from unsteady_frames.service.ops.settings import get_settings


@dataclass(frozen=True)
class Outcome:
    """What became of one request file (picklable: it comes back from a worker)."""

    file: str
    seconds: float
    samples: int | None = None
    consistent: bool | None = None
    velocity_max_rel: float | None = None
    acceleration_max_rel: float | None = None
    problem: str | None = None
    """``<type slug or title>: <detail>`` when the request was refused."""


def analyse_file(path: Path, output_dir: Path | None, fmt: str) -> Outcome:
    """Analyse one request file; write its answer to ``output_dir`` (if given)."""
    start = time.perf_counter()
    settings = get_settings()
    try:
        request = load_request(path, settings)
        result = run_analysis(request, settings)
        body = encode_analysis(result, request, OUTPUT_FORMATS[fmt])
    except (ApiProblem, UsageError) as exc:
        if isinstance(exc, ApiProblem):
            kind = exc.kind.slug or exc.kind.title
            text = f"{kind}: {exc.detail}"
        else:
            text = str(exc)
        return Outcome(path.name, time.perf_counter() - start, problem=text)
    if output_dir is not None:
        (output_dir / f"{path.stem}.{fmt}").write_bytes(body)
    report = result.consistency
    return Outcome(
        path.name,
        time.perf_counter() - start,
        samples=int(result.time.shape[0]),
        consistent=report.consistent,
        velocity_max_rel=report.velocity.max_rel,
        acceleration_max_rel=report.acceleration.max_rel,
    )


def request_files(folder: Path) -> list[Path]:
    """List the ``*.json`` files directly in ``folder``, sorted by name."""
    return sorted(path for path in folder.glob("*.json") if path.is_file())


def _worker_context() -> multiprocessing.context.BaseContext:
    """Return the multiprocessing context of the batch's workers.

    Workers are forked from a clean server process with this module loaded (never
    from a parent that runs threads); spawned where there is no fork server.
    """
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload([__name__])
    return context


def _run(files: Sequence[Path], output_dir: Path | None, fmt: str, jobs: int) -> Iterator[Outcome]:
    if jobs == 1:
        for path in files:
            yield analyse_file(path, output_dir, fmt)
        return
    with ProcessPoolExecutor(max_workers=jobs, mp_context=_worker_context()) as pool:
        futures: list[Future[Outcome]] = [
            pool.submit(analyse_file, path, output_dir, fmt) for path in files
        ]
        for future in as_completed(futures):
            yield future.result()


def _number(value: float | None) -> str:
    return "-" if value is None else f"{value:.2e}"


def summary_table(outcomes: Iterable[Outcome]) -> str:
    """Format the summary, one row per file (in file order), aligned columns, then the problems."""
    rows = [("file", "samples", "consistent", "v max_rel", "a max_rel", "time (s)")]
    problems = []
    for outcome in sorted(outcomes, key=lambda item: item.file):
        if outcome.problem is not None:
            consistent = "refused"
            problems.append(f"{outcome.file}: {outcome.problem}")
        else:
            consistent = "yes" if outcome.consistent else "NO"
        rows.append(
            (
                outcome.file,
                "-" if outcome.samples is None else str(outcome.samples),
                consistent,
                _number(outcome.velocity_max_rel),
                _number(outcome.acceleration_max_rel),
                f"{outcome.seconds:.3f}",
            )
        )
    widths = [max(len(row[column]) for row in rows) for column in range(len(rows[0]))]
    lines = [
        "  ".join(
            cell.ljust(width) if column == 0 else cell.rjust(width)
            for column, (cell, width) in enumerate(zip(row, widths, strict=True))
        ).rstrip()
        for row in rows
    ]
    return "\n".join(lines + problems) + "\n"


def default_jobs() -> int:
    """One worker per core this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def build_parser() -> argparse.ArgumentParser:
    """Build the parser of ``unsteady-frames batch``."""
    parser = argparse.ArgumentParser(
        prog="unsteady-frames batch",
        description="Analyse every *.json request file in DIR locally, in parallel.",
    )
    parser.add_argument("folder", metavar="DIR", help="folder of request files (*.json)")
    parser.add_argument(
        "-o", "--output-dir", metavar="OUT", help="write each answer to OUT/<name>.<format>"
    )
    parser.add_argument(
        "--format", choices=sorted(OUTPUT_FORMATS), default="json", help="answer format (json)"
    )
    parser.add_argument(
        "-j", "--jobs", type=int, default=None, help="worker processes (default: one per core)"
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the subcommand; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    folder = Path(args.folder)
    if not folder.is_dir():
        print(f"unsteady-frames batch: {folder} is not a folder", file=sys.stderr)
        return EXIT_USAGE
    files = request_files(folder)
    if not files:
        print(f"unsteady-frames batch: no *.json request files in {folder}", file=sys.stderr)
        return EXIT_USAGE
    jobs = args.jobs if args.jobs is not None else default_jobs()
    if jobs < 1:
        parser.error(f"--jobs must be at least 1; got {jobs}")
    output_dir = None if args.output_dir is None else Path(args.output_dir)
    if output_dir is not None:
        output_dir.mkdir(parents=True, exist_ok=True)
    jobs = min(jobs, len(files))
    start = time.perf_counter()
    outcomes = []
    with tqdm(total=len(files), unit="file", file=sys.stderr, disable=None) as progress:
        for outcome in _run(files, output_dir, args.format, jobs):
            outcomes.append(outcome)
            progress.update(1)
    sys.stdout.write(summary_table(outcomes))
    refused = sum(outcome.problem is not None for outcome in outcomes)
    sys.stdout.write(
        f"{len(outcomes)} file{'s' if len(outcomes) != 1 else ''}, {refused} refused, "
        f"{time.perf_counter() - start:.2f} s "
        f"with {jobs} worker{'s' if jobs > 1 else ''}\n"
    )
    return EXIT_PROBLEM if refused else 0
