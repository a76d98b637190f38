"""One job of ``unsteady-frames batch``: a file in, an answer file out.

A :class:`Job` names its input file and the answer file to write; the file's
suffix picks the reader that makes a request of it (:data:`READERS`: a request
body today; a log reader adds its suffix there).  :func:`run_job` is a
plain function of picklable arguments, so the same job runs in this process,
in a worker of the local pool (:mod:`unsteady_frames.service.cli.batch_pool`)
or on a Dask worker (:mod:`unsteady_frames.service.cli.batch_cluster`), and
always returns an :class:`Outcome`, never raises for bad input.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from unsteady_frames.core.errors import UnsteadyFramesError
from unsteady_frames.service.cli.analyze import OUTPUT_FORMATS
from unsteady_frames.service.cli.local import UsageError, load_request
from unsteady_frames.service.compute.analysis import RunResult, run_analysis
from unsteady_frames.service.errors.problem import ApiProblem
from unsteady_frames.service.errors.table import core_problem
from unsteady_frames.service.execution.jobs import encode_analysis
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.negotiation import ARROW_MEDIA_TYPE
from unsteady_frames.service.schemas.requests import AnalysisRequest

Reader = Callable[[Path, Settings], AnalysisRequest]

READERS: dict[str, Reader] = {".json": load_request}
"""Input suffix -> the reader that makes a request of such a file (the limits of ``Settings``)."""

ANSWER_FORMATS = (*sorted(OUTPUT_FORMATS), "parquet")
"""``--format`` choices: the HTTP answer's encodings, and Parquet (the Arrow table's columns)."""

Status = Literal["ok", "refused", "timeout", "failed"]
"""``ok``: answered; ``refused``: the service would refuse the input (4xx); ``timeout``:
stopped past the request budget; ``failed``: the worker died or raised."""

UNREADABLE = "unreadable-file"
"""Problem type of an input file that cannot be read (the HTTP service never sees one)."""


@dataclass(frozen=True)
class Job:
    """One input file and where its answer goes (``output`` None: analysed, nothing written)."""

    source: Path
    output: Path | None
    fmt: str
    """One of :data:`ANSWER_FORMATS`."""


@dataclass(frozen=True, slots=True)
class Outcome:
    """What became of one job (picklable: it comes back from a worker)."""

    file: str
    status: Status
    seconds: float
    """Wall time of the job where it ran (its budget when it was stopped)."""
    output: str | None = None
    samples: int | None = None
    consistent: bool | None = None
    velocity_max_rel: float | None = None
    acceleration_max_rel: float | None = None
    problem_type: str | None = None
    """The problem's type slug (``malformed-json``, ``computation-timeout``, ...)."""
    problem_detail: str | None = None

    @property
    def problem(self) -> str | None:
        """``<type>: <detail>``, or None when the job was answered."""
        if self.problem_type is None:
            return None
        return f"{self.problem_type}: {self.problem_detail}"


def stopped(job: Job, status: Status, seconds: float, kind: str, detail: str) -> Outcome:
    """Return the outcome of a job that gave no answer (timed out, or its worker failed)."""
    return Outcome(job.source.name, status, seconds, problem_type=kind, problem_detail=detail)


def answer_bytes(result: RunResult, request: AnalysisRequest, fmt: str) -> bytes:
    """Encode the answer in ``fmt``: the bytes ``unsteady-frames analyze --format`` writes.

    Parquet holds the Arrow answer's table (same columns, same nulls).
    """
    if fmt != "parquet":
        return encode_analysis(result, request, OUTPUT_FORMATS[fmt])
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.ipc.open_stream(encode_analysis(result, request, ARROW_MEDIA_TYPE)).read_all()
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    data: bytes = sink.getvalue().to_pybytes()  # pyarrow is untyped
    return data


def _refused(job: Job, start: float, kind: str, detail: str) -> Outcome:
    return stopped(job, "refused", time.perf_counter() - start, kind, detail)


def run_job(job: Job, settings: Settings) -> Outcome:
    """Read, analyse and write one job; a refusal is an outcome naming its problem."""
    start = time.perf_counter()
    try:
        request = READERS[job.source.suffix](job.source, settings)
        result = run_analysis(request, settings)
        data = answer_bytes(result, request, job.fmt)
        if job.output is not None:
            job.output.write_bytes(data)
    except UnsteadyFramesError as exc:
        problem = core_problem(exc)
        return _refused(job, start, problem.kind.slug or problem.kind.title, problem.detail)
    except ApiProblem as exc:
        return _refused(job, start, exc.kind.slug or exc.kind.title, exc.detail)
    except (UsageError, OSError) as exc:
        return _refused(job, start, UNREADABLE, str(exc))
    report = result.consistency
    return Outcome(
        job.source.name,
        "ok",
        time.perf_counter() - start,
        output=None if job.output is None else str(job.output),
        samples=int(result.time.shape[0]),
        consistent=report.consistent,
        velocity_max_rel=report.velocity.max_rel,
        acceleration_max_rel=report.acceleration.max_rel,
    )


def folder_jobs(folder: Path, output_dir: Path | None, fmt: str) -> list[Job]:
    """Return a job for each readable-looking file directly in ``folder``, sorted by name.

    The files are those with a suffix of :data:`READERS`; the answer of
    ``NAME.SUFFIX`` is ``OUT/NAME.<fmt>``.
    """
    sources = sorted(path for path in folder.iterdir() if path.suffix in READERS and path.is_file())
    return [
        Job(source, None if output_dir is None else output_dir / f"{source.stem}.{fmt}", fmt)
        for source in sources
    ]
