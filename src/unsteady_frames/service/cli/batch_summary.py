"""What ``unsteady-frames batch`` reports: the table it prints, the ``summary.json`` it writes."""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path

from unsteady_frames.service.cli.batch_jobs import Outcome

SUMMARY_FILE = "summary.json"
"""Written in the output folder, beside the answers."""

CONSISTENT_CELL = {"ok": "yes", "refused": "refused", "timeout": "timeout", "failed": "failed"}


def _number(value: float | None) -> str:
    return "-" if value is None else f"{value:.2e}"


def _consistent(outcome: Outcome) -> str:
    if outcome.status == "ok" and not outcome.consistent:
        return "NO"
    return CONSISTENT_CELL[outcome.status]


def summary_table(outcomes: Iterable[Outcome]) -> str:
    """Format the summary, one row per file (in file order), aligned columns, then the problems."""
    rows = [("file", "samples", "consistent", "v max_rel", "a max_rel", "time (s)")]
    problems = []
    for outcome in sorted(outcomes, key=lambda item: item.file):
        if outcome.problem is not None:
            problems.append(f"{outcome.file}: {outcome.problem}")
        rows.append(
            (
                outcome.file,
                "-" if outcome.samples is None else str(outcome.samples),
                _consistent(outcome),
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


def totals_line(outcomes: Sequence[Outcome], seconds: float, where: str) -> str:
    """Return ``3 files, 1 refused (malformed-json 1), 2 ok, 1.23 s on 2 workers``."""
    count = len(outcomes)
    kinds = Counter(str(outcome.problem_type) for outcome in outcomes if outcome.status != "ok")
    not_ok = sum(kinds.values())
    by_kind = ", ".join(f"{kind} {n}" for kind, n in sorted(kinds.items()))
    return (
        f"{count} file{'s' if count != 1 else ''}, {not_ok} refused"
        f"{f' ({by_kind})' if by_kind else ''}, {count - not_ok} ok, {seconds:.2f} s {where}\n"
    )


def write_summary(outcomes: Iterable[Outcome], folder: Path) -> Path:
    """Write ``folder/summary.json``: per file its status, problem, seconds and answer file."""
    files = [
        {
            "file": outcome.file,
            "status": outcome.status,
            "problem": None
            if outcome.problem_type is None
            else {"type": outcome.problem_type, "detail": outcome.problem_detail},
            "seconds": round(outcome.seconds, 6),
            "output": outcome.output,
        }
        for outcome in sorted(outcomes, key=lambda item: item.file)
    ]
    path = folder / SUMMARY_FILE
    path.write_text(json.dumps({"files": files}, indent=2) + "\n")
    return path
