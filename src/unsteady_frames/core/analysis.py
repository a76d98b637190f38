"""The core's entry point: two trajectories and a time grid in, one result out.

``analyze`` runs the pipeline (:mod:`unsteady_frames.core.pipeline`) on a grid, chunk by
chunk, writing every series into one :class:`~unsteady_frames.core.series_store.SeriesStore`
allocated once for the grid, and returns an
:class:`~unsteady_frames.core.result.AnalysisResult`.  ``check_consistency`` streams a long
grid (N = 10^7 and more) through one chunk-sized store and keeps only the
report, so memory stays bounded by the chunk size.  ``iter_analysis`` yields
the per-chunk results for callers that write them out as they come.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

from unsteady_frames.core import degeneracy
from unsteady_frames.core.consistency_report import ConsistencyReport
from unsteady_frames.core.fitting.bands import band_warnings
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.fitting.warnings import NEEDED_ORDER, body_warnings
from unsteady_frames.core.frames.kinds import FrameSpec
from unsteady_frames.core.frames.outputs import FrameStep, frame_step
from unsteady_frames.core.grid import chunks, validate_grid
from unsteady_frames.core.pipeline import ChunkOutput, run_chunk
from unsteady_frames.core.report_builder import ReportBuilder
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.thresholds import DEFAULT_CHUNK_SIZE, DEFAULT_TOLERANCE
from unsteady_frames.core.trajectory import FloatArray, Trajectory

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "DEFAULT_TOLERANCE",
    "analyze",
    "check_consistency",
    "iter_analysis",
    "validate_grid",
]


def _chunks(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    chunk_size: int,
    step: FrameStep,
    store: SeriesStore | None = None,
) -> Iterator[ChunkOutput]:
    """Run the pipeline chunk by chunk, with the frame ``step``, on a grid already validated.

    Each chunk is written into ``store`` at its offset (None: one
    chunk-sized store, reused, each chunk written at its start), with the local
    steps of the whole grid at its samples (:func:`unsteady_frames.core.grid.chunks`).
    """
    reused = SeriesStore(min(chunk_size, t.size)) if store is None else None
    for start, stop, dt in chunks(t, chunk_size):
        if reused is None:
            assert store is not None
            yield run_chunk(
                mothership, mav_relative, t[start:stop], dt, store, offset=start, frame_kind=step
            )
        else:
            window = reused.window(0, stop - start)
            chunk = run_chunk(mothership, mav_relative, t[start:stop], dt, window, frame_kind=step)
            yield dataclasses.replace(chunk, runs=[_shift(r, start) for r in chunk.runs])


def _shift(run: degeneracy.Run, offset: int) -> degeneracy.Run:
    return dataclasses.replace(run, first=run.first + offset, last=run.last + offset)


def iter_analysis(
    mothership: Trajectory,
    mav_relative: Trajectory,
    times: FloatArray,
    *,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    frame: FrameSpec | None = None,
) -> Iterator[AnalysisResult]:
    """Yield per-chunk results; each chunk's ``consistency`` covers that chunk only."""
    t = validate_grid(times)
    step = frame_step(frame, mothership, t)
    for start, stop, dt in chunks(t, chunk_size):
        store = SeriesStore(stop - start)
        chunk = run_chunk(mothership, mav_relative, t[start:stop], dt, store, frame_kind=step)
        builder = ReportBuilder(chunk.time, mothership, mav_relative, DEFAULT_TOLERANCE)
        builder.frame = None if frame is None else step
        builder.add(chunk)
        # One chunk may lie wholly in a degenerate stretch; only a grid with no
        # usable sample at all is an error, and iter_analysis cannot know that early.
        store.find_non_finite()
        yield AnalysisResult(chunk.time, store, builder.finish(require_usable=False))


def analyze(
    mothership: Trajectory,
    mav_relative: Trajectory,
    times: FloatArray,
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    frame: FrameSpec | None = None,
) -> AnalysisResult:
    """Compute every series of math.md and the consistency report, on one grid.

    Every series is allocated once for the whole grid and written chunk by
    chunk (no joining of chunks): the peak memory is the result plus one chunk's
    work arrays.

    Parameters
    ----------
    mothership : Trajectory
        R(t), GS components (L).
    mav_relative : Trajectory
        rbar(t), components along the mothership's T, N, B (L).
    times : array_like, shape (N,)
        Strictly increasing sample times (T).
    tolerance : float
        Relative tolerance of the exact comparisons.
    chunk_size : int
        Samples per chunk.
    frame : FrameSpec
        The mothership's moving frame (:data:`unsteady_frames.core.frames.kinds.FRAME_KINDS`).

    Returns
    -------
    AnalysisResult

    Raises
    ------
    GridError
        The grid is not a strictly increasing finite 1-D array.
    NoUsableSampleError
        The mothership's frame or the MAV's position is undefined everywhere.
    """
    t = validate_grid(times)
    builder = ReportBuilder(t, mothership, mav_relative, tolerance)
    step = frame_step(frame, mothership, t)
    builder.frame = None if frame is None else step
    store = SeriesStore(t.size)
    for chunk in _chunks(mothership, mav_relative, t, chunk_size, step, store):
        builder.add(chunk)
    store.find_non_finite()  # never a silent non-finite number: the service refuses them
    return AnalysisResult(
        time=t,
        series=store,
        consistency=builder.finish(),
        warnings=fit_warnings(mothership, mav_relative, t),
    )


def fit_warnings(mothership: Trajectory, mav: Trajectory, times: FloatArray) -> list[str]:
    """Warn about the fitted bodies, as :func:`analyze` reports them in ``warnings``.

    For each body that is a :class:`~unsteady_frames.core.fitting.trajectory.FittedTrajectory`
    (mothership first): its :func:`unsteady_frames.core.fitting.warnings.body_warnings` (poor
    fits, derivatives its degree cannot supply), then its
    :func:`unsteady_frames.core.uncertainty.band_warnings` over the grid.  Messages name the
    MAV's rbar ``"mav"``.

    Parameters
    ----------
    mothership, mav : Trajectory
        R(t) and rbar(t), as given to :func:`analyze`.
    times : ndarray, shape (N,)
        The grid, validated.

    Returns
    -------
    list of str
        Empty when neither body is fitted.
    """
    messages: list[str] = []
    for body, trajectory in (("mothership", mothership), ("mav", mav)):
        if isinstance(trajectory, FittedTrajectory):
            messages += body_warnings(trajectory.report, body)
            messages += band_warnings(trajectory, times, body, NEEDED_ORDER[body])
    return messages


def check_consistency(
    mothership: Trajectory,
    mav_relative: Trajectory,
    times: FloatArray,
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    frame: FrameSpec | None = None,
) -> ConsistencyReport:
    """Return the consistency report alone, streamed: memory O(chunk_size) whatever N is."""
    t = validate_grid(times)
    builder = ReportBuilder(t, mothership, mav_relative, tolerance)
    step = frame_step(frame, mothership, t)
    builder.frame = None if frame is None else step
    for chunk in _chunks(mothership, mav_relative, t, chunk_size, step):
        builder.add(chunk)
    return builder.finish()
