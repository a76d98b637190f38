"""The core's entry point: two trajectories and a time grid in, one result out.

``analyze`` runs every computation of math.md on a grid, chunk by chunk, and
returns an :class:`~core.result.AnalysisResult`.  ``check_consistency``
streams a long grid (N = 10^7 and more) and keeps only the report, so memory
stays bounded by the chunk size.  ``iter_analysis`` yields the per-chunk
results for callers that write them out as they come.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from core import degeneracy
from core.chunk import ChunkOutput, analyze_chunk
from core.consistency import ComparisonAccumulator, OrthonormalityAccumulator
from core.errors import GridError, NoUsableSampleError
from core.fitting.trajectory import FittedTrajectory
from core.fitting.warnings import NEEDED_ORDER, body_warnings
from core.result import (
    AnalysisResult,
    BodyDerivatives,
    Comparison,
    ConsistencyReport,
    DegenerateInterval,
    DerivativeChecks,
    Identities,
    Orthonormality,
)
from core.trajectory import FloatArray, Trajectory

DEFAULT_TOLERANCE = 1e-9
"""Relative tolerance of the exact comparisons (transport vs direct, Euler vs Darboux,
position, identities)."""

DERIVATIVE_TOLERANCE = 1e-9
"""Floor of the input-derivative checks; their stencil's error bound (times 10) is added."""
MOTION_TOLERANCE = 1e-7
"""Floor of the central-difference checks of v and a; their error bound (times 10) is added."""

DEFAULT_CHUNK_SIZE = 8_192
"""Samples per chunk: (N, 3) work arrays of 200 kB stay in cache (at N = 10^5 twice as fast
as 32 768, and the peak memory of ``analyze`` is the result plus one small chunk)."""


def validate_grid(times: FloatArray) -> FloatArray:
    """The grid as a float64 array, checked: 1-D, nonempty, finite, strictly increasing.

    Raises
    ------
    GridError
        Naming the first offending sample.
    """
    t = np.asarray(times, dtype=np.float64)
    if t.ndim != 1 or t.size == 0:
        raise GridError(f"Expected a nonempty 1-D array of times; got shape {t.shape}.")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise GridError(f"Expected finite times; sample {bad[0]} is {t[bad[0]]}.")
    step = np.diff(t)
    bad = np.flatnonzero(step <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise GridError(
            f"Expected strictly increasing times; sample {i} (t={t[i]:.17g}) "
            f"is not after sample {i - 1} (t={t[i - 1]:.17g})."
        )
    return t


def iter_chunks(
    mothership: Trajectory,
    mav: Trajectory,
    times: FloatArray,
    *,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
) -> Iterator[ChunkOutput]:
    """Per-chunk outputs (series plus combinable statistics) over the grid."""
    return _chunks(mothership, mav, validate_grid(times), chunk_size)


def _chunks(
    mothership: Trajectory, mav: Trajectory, t: FloatArray, chunk_size: int
) -> Iterator[ChunkOutput]:
    """:func:`iter_chunks` on a grid already validated.

    Each chunk gets the local steps of the whole grid at its samples, so that
    the degeneracy tests decide the same in chunks as on the whole grid.
    """
    for start in range(0, t.size, chunk_size):
        stop = min(start + chunk_size, t.size)
        dt = degeneracy.local_step(
            t[start:stop],
            before=float(t[start - 1]) if start > 0 else None,
            after=float(t[stop]) if stop < t.size else None,
        )
        yield analyze_chunk(mothership, mav, t[start:stop], dt, offset=start)


def _new() -> ComparisonAccumulator:
    return ComparisonAccumulator()


@dataclass
class _ReportBuilder:
    """Folds chunk statistics into one :class:`ConsistencyReport`."""

    time: FloatArray
    mothership: Trajectory
    mav: Trajectory
    tolerance: float
    velocity: ComparisonAccumulator = dataclasses.field(default_factory=_new)
    acceleration: ComparisonAccumulator = dataclasses.field(default_factory=_new)
    angular: ComparisonAccumulator = dataclasses.field(default_factory=_new)
    position: ComparisonAccumulator = dataclasses.field(default_factory=_new)
    mav_velocity: ComparisonAccumulator = dataclasses.field(default_factory=_new)
    mav_acceleration: ComparisonAccumulator = dataclasses.field(default_factory=_new)
    derivatives: dict[str, tuple[str, list[ComparisonAccumulator]]] = dataclasses.field(
        default_factory=dict
    )
    identities: dict[str, ComparisonAccumulator] = dataclasses.field(default_factory=dict)
    frames: OrthonormalityAccumulator = dataclasses.field(default_factory=OrthonormalityAccumulator)
    runs: list[degeneracy.Run] = dataclasses.field(default_factory=list)
    usable: int = 0
    unsmooth: int = 0

    def add(self, chunk: ChunkOutput) -> None:
        self.velocity.merge(chunk.velocity)
        self.acceleration.merge(chunk.acceleration)
        self.angular.merge(chunk.angular_velocity)
        self.position.merge(chunk.position)
        self.mav_velocity.merge(chunk.mav_velocity)
        self.mav_acceleration.merge(chunk.mav_acceleration)
        for body, checks in (
            ("mothership", chunk.mothership_derivatives),
            ("mav_relative", chunk.mav_relative_derivatives),
        ):
            _, orders = self.derivatives.setdefault(
                body, (checks.method, [ComparisonAccumulator() for _ in checks.orders])
            )
            for total, part in zip(orders, checks.orders, strict=True):
                total.merge(part)
        for name, part in chunk.identities.items():
            self.identities.setdefault(name, ComparisonAccumulator()).merge(part)
        self.frames.merge(chunk.orthonormality)
        self.runs.extend(chunk.runs)
        self.usable += chunk.usable_samples
        self.unsmooth += chunk.unsmooth_samples

    def _derivative_checks(self) -> DerivativeChecks:
        bodies = {
            body: BodyDerivatives(
                method, tuple(a.finish_with_bound(DERIVATIVE_TOLERANCE) for a in orders)
            )
            for body, (method, orders) in self.derivatives.items()
        }
        return DerivativeChecks(
            mothership=bodies["mothership"],
            mav_relative=bodies["mav_relative"],
            mav_velocity=self.mav_velocity.finish_with_bound(MOTION_TOLERANCE),
            mav_acceleration=self.mav_acceleration.finish_with_bound(MOTION_TOLERANCE),
        )

    def _identities(self) -> Identities:
        done = {name: a.finish(self.tolerance) for name, a in self.identities.items()}

        def group(prefix: str) -> dict[str, Comparison]:
            return {
                name.split(".", 1)[1]: value
                for name, value in done.items()
                if name.startswith(prefix + ".")
            }

        return Identities(
            frenet_serret=group("frenet_serret"),
            speed=group("speed"),
            acceleration_components=group("acceleration_components"),
            relative_position=done["relative_position"],
            euler_rotation=done["euler_rotation"],
            euler_body_rates=done["euler_body_rates"],
        )

    def finish(self, *, require_usable: bool = True) -> ConsistencyReport:
        runs = degeneracy.merge_runs(self.runs)
        if self.usable == 0 and require_usable:
            reasons = sorted({f"{r.body}: {r.reason}" for r in runs})
            raise NoUsableSampleError(
                "No sample of the grid is usable: the mothership's frame or the MAV's "
                f"position is undefined everywhere ({'; '.join(reasons)}).",
                reasons,
            )
        intervals = [
            DegenerateInterval(
                start=float(self.time[r.first]),
                stop=float(self.time[r.last]),
                reason=r.reason,
                body=r.body,
                samples=r.last - r.first + 1,
            )
            for r in runs
        ]
        warnings = self._warnings(intervals)
        velocity = self.velocity.finish(self.tolerance)
        acceleration = self.acceleration.finish(self.tolerance)
        angular = self.angular.finish(self.tolerance)
        position = self.position.finish(self.tolerance)
        derivatives = self._derivative_checks()
        identities = self._identities()
        orthonormality = self.frames.finish()
        checks: list[Comparison | Orthonormality] = [
            velocity,
            acceleration,
            angular,
            position,
            orthonormality,
            *derivatives.comparisons(),
            *identities.comparisons(),
        ]
        return ConsistencyReport(
            velocity=velocity,
            acceleration=acceleration,
            angular_velocity=angular,
            position=position,
            derivatives=derivatives,
            identities=identities,
            orthonormality=orthonormality,
            tolerance=self.tolerance,
            consistent=all(c.passed for c in checks),
            degenerate=intervals,
            warnings=warnings,
        )

    def _warnings(self, intervals: list[DegenerateInterval]) -> list[str]:
        warnings = []
        if self.unsmooth:
            warnings.append(
                f"{self.unsmooth} sample checks left out of the derivative checks: a "
                "trajectory is not smooth within t +- 2h there (a kink of abs or sign)."
            )
        if self.angular.count == 0:
            warnings.append(
                "Euler-rate angular velocity not compared: the 3-1-3 angles are singular "
                "(B parallel to k) at every usable sample."
            )
        bodies = (("mothership", self.mothership), ("mav_relative", self.mav))
        for name, trajectory in bodies:
            count = sum(
                i.samples for i in intervals if (i.body, i.reason) == (name, "extrapolated")
            )
            if count and trajectory.time_range is not None:
                lo, hi = trajectory.time_range
                warnings.append(
                    f"{count} samples lie outside the {name} data's time range "
                    f"[{lo:.6g}, {hi:.6g}]: its fit is extrapolated there."
                )
        return warnings


def iter_analysis(
    mothership: Trajectory,
    mav: Trajectory,
    times: FloatArray,
    *,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
) -> Iterator[AnalysisResult]:
    """Per-chunk results; each chunk's ``consistency`` covers that chunk only."""
    for chunk in iter_chunks(mothership, mav, times, chunk_size=chunk_size):
        builder = _ReportBuilder(chunk.time, mothership, mav, DEFAULT_TOLERANCE)
        builder.add(dataclasses.replace(chunk, runs=[_local(r, chunk.offset) for r in chunk.runs]))
        # One chunk may lie wholly in a degenerate stretch; only a grid with no
        # usable sample at all is an error, and iter_analysis cannot know that early.
        yield chunk.result(builder.finish(require_usable=False))


def _local(run: degeneracy.Run, offset: int) -> degeneracy.Run:
    return dataclasses.replace(run, first=run.first - offset, last=run.last - offset)


def analyze(
    mothership: Trajectory,
    mav: Trajectory,
    times: FloatArray,
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
) -> AnalysisResult:
    """Every series of math.md and the consistency report, on one grid.

    Parameters
    ----------
    mothership : Trajectory
        R(t), GS components.
    mav : Trajectory
        rbar(t), components along the mothership's T, N, B.
    times : array_like, shape (N,)
        Strictly increasing sample times.
    tolerance : float
        Relative tolerance of the exact comparisons.

    Raises
    ------
    GridError
        The grid is not a strictly increasing finite 1-D array.
    NoUsableSampleError
        The mothership's frame or the MAV's position is undefined everywhere.
    """
    t = validate_grid(times)
    builder = _ReportBuilder(t, mothership, mav, tolerance)
    if t.size <= chunk_size:
        [chunk] = _chunks(mothership, mav, t, chunk_size)
        builder.add(chunk)
        result = chunk.result(builder.finish())
        return dataclasses.replace(result, warnings=fit_warnings(mothership, mav, t))
    # Each chunk is copied into arrays for the whole grid as it comes and then
    # dropped: the peak is the result plus one chunk (whose series may be views
    # of larger work arrays), not every chunk at once and then their join.
    buffers: dict[str, Any] = {}
    for chunk in _chunks(mothership, mav, t, chunk_size):
        builder.add(chunk)
        for group in GROUPS:
            if group not in buffers:
                buffers[group] = _template(getattr(chunk, group), t.size)
            _fill(buffers[group], getattr(chunk, group), chunk.offset)
        del chunk
    report = builder.finish()
    return AnalysisResult(
        time=t,
        **{group: _build(buffers[group]) for group in GROUPS},
        consistency=report,
        warnings=fit_warnings(mothership, mav, t),
    )


def fit_warnings(mothership: Trajectory, mav: Trajectory, times: FloatArray) -> list[str]:
    """Warn about the fitted bodies, as :func:`analyze` reports them in ``warnings``.

    For each body that is a :class:`~core.fitting.trajectory.FittedTrajectory`
    (mothership first): its :func:`core.fitting.warnings.body_warnings` (poor
    fits, derivatives its degree cannot supply), then its
    :func:`core.uncertainty.band_warnings` over the grid.  Messages name the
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
    # core.uncertainty builds on this module (validate_grid), so it is imported here.
    from core.uncertainty import band_warnings

    messages: list[str] = []
    for body, trajectory in (("mothership", mothership), ("mav", mav)):
        if isinstance(trajectory, FittedTrajectory):
            messages += body_warnings(trajectory.report, body)
            messages += band_warnings(trajectory, times, body, NEEDED_ORDER[body])
    return messages


def check_consistency(
    mothership: Trajectory,
    mav: Trajectory,
    times: FloatArray,
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
) -> ConsistencyReport:
    """The consistency report alone, streamed: memory O(chunk_size) whatever N is."""
    t = validate_grid(times)
    builder = _ReportBuilder(t, mothership, mav, tolerance)
    for chunk in _chunks(mothership, mav, t, chunk_size):
        builder.add(chunk)
    return builder.finish()


class _Leaf:
    """One joined series: its data, and its mask once a chunk has masked samples."""

    def __init__(self, part: np.ndarray, size: int) -> None:
        self.masked = isinstance(part, np.ma.MaskedArray)
        self.data = np.empty((size, *part.shape[1:]), dtype=np.ma.getdata(part).dtype)
        self.mask: np.ndarray | None = None

    def fill(self, part: np.ndarray, start: int) -> None:
        stop = start + part.shape[0]
        self.data[start:stop] = np.ma.getdata(part)
        mask = np.ma.getmask(part) if self.masked else np.ma.nomask
        if mask is not np.ma.nomask:
            if self.mask is None:
                self.mask = np.zeros(self.data.shape, dtype=bool)
            self.mask[start:stop] = mask
        elif self.mask is not None:
            self.mask[start:stop] = False

    def value(self) -> np.ndarray:
        if not self.masked:
            return self.data
        if self.mask is None:
            return self.data.view(np.ma.MaskedArray)
        return np.ma.MaskedArray(self.data, mask=self.mask)


def _template(part: Any, size: int) -> Any:
    """Buffers shaped like ``part`` (a dataclass tree of per-sample arrays) for ``size`` samples."""
    if dataclasses.is_dataclass(part):
        return (
            type(part),
            {f.name: _template(getattr(part, f.name), size) for f in dataclasses.fields(part)},
        )
    return _Leaf(part, size)


def _fill(buffers: Any, part: Any, start: int) -> None:
    if isinstance(buffers, _Leaf):
        buffers.fill(part, start)
        return
    for name, child in buffers[1].items():
        _fill(child, getattr(part, name), start)


def _build(buffers: Any) -> Any:
    if isinstance(buffers, _Leaf):
        return buffers.value()
    kind, children = buffers
    return kind(**{name: _build(child) for name, child in children.items()})


GROUPS = ("mothership", "mav_relative", "mav", "frame_motion")
