"""The core's entry point: two trajectories and a time grid in, one result out.

``analyze`` runs the pipeline (:mod:`unsteady_frames.core.pipeline`) on a grid, chunk by
chunk, writing every series into one :class:`~unsteady_frames.core.result.SeriesStore`
allocated once for the grid, and returns an
:class:`~unsteady_frames.core.result.AnalysisResult`.  ``check_consistency`` streams a long
grid (N = 10^7 and more) through one chunk-sized store and keeps only the
report, so memory stays bounded by the chunk size.  ``iter_analysis`` yields
the per-chunk results for callers that write them out as they come.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import degeneracy
from unsteady_frames.core.consistency import ComparisonAccumulator, OrthonormalityAccumulator
from unsteady_frames.core.errors import GridError, NoUsableSampleError
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.fitting.warnings import NEEDED_ORDER, body_warnings
from unsteady_frames.core.frames.kinds import FrameSpec
from unsteady_frames.core.frames.outputs import FrameStep, FrenetStep, frame_step
from unsteady_frames.core.names import (
    ATTITUDE_EXTRAPOLATED,
    EXTRAPOLATED,
    MAV_RELATIVE,
    MOTHERSHIP,
    Flag,
)
from unsteady_frames.core.pipeline import ChunkOutput, run_chunk
from unsteady_frames.core.result import (
    Agreement,
    AnalysisResult,
    BodyDerivatives,
    ConsistencyReport,
    DerivativeChecks,
    FlaggedInterval,
    Identities,
    Orthonormality,
    SeriesStore,
)
from unsteady_frames.core.thresholds import (
    ATTITUDE_LARGE_STEP,
    DEFAULT_CHUNK_SIZE,
    DEFAULT_TOLERANCE,
    DERIVATIVE_TOLERANCE,
    MOTION_TOLERANCE,
    NO_DIGIT,
    WIDE_TOLERANCE,
    local_step,
)
from unsteady_frames.core.trajectory import FloatArray, Trajectory

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "DEFAULT_TOLERANCE",
    "analyze",
    "check_consistency",
    "iter_analysis",
    "validate_grid",
]


def validate_grid(times: FloatArray) -> FloatArray:
    """Return the grid as a float64 array, checked: 1-D, nonempty, finite, strictly increasing.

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


def _chunks(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    chunk_size: int,
    store: SeriesStore | None = None,
    frame: FrameStep | None = None,
) -> Iterator[ChunkOutput]:
    """Run the pipeline chunk by chunk on a grid already validated.

    Each chunk is written into ``store`` at its offset (None: one
    chunk-sized store, reused, each chunk written at its start).  Each chunk
    gets the local steps of the whole grid at its samples, so that the
    degeneracy tests decide the same in chunks as on the whole grid.
    """
    reused = SeriesStore(min(chunk_size, t.size)) if store is None else None
    step = frame or FrenetStep()
    for start in range(0, t.size, chunk_size):
        stop = min(start + chunk_size, t.size)
        dt = local_step(
            t[start:stop],
            before=float(t[start - 1]) if start > 0 else None,
            after=float(t[stop]) if stop < t.size else None,
        )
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


def _new() -> ComparisonAccumulator:
    return ComparisonAccumulator()


@dataclass
class _ReportBuilder:
    """Folds chunk statistics into one :class:`ConsistencyReport`."""

    time: FloatArray
    mothership: Trajectory
    mav_relative: Trajectory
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
    frame: FrameStep | None = None

    def add(self, chunk: ChunkOutput) -> None:
        """Fold one chunk's statistics and runs in."""
        found = chunk.checks
        self.velocity.merge(found.velocity)
        self.acceleration.merge(found.acceleration)
        self.angular.merge(found.angular_velocity)
        self.position.merge(found.position)
        self.mav_velocity.merge(found.mav_velocity)
        self.mav_acceleration.merge(found.mav_acceleration)
        for body, checks in (
            (MOTHERSHIP, found.mothership_derivatives),
            (MAV_RELATIVE, found.mav_relative_derivatives),
        ):
            _, orders = self.derivatives.setdefault(
                body, (checks.method, [ComparisonAccumulator() for _ in checks.orders])
            )
            for total, part in zip(orders, checks.orders, strict=True):
                total.merge(part)
        for name, part in found.identities.items():
            self.identities.setdefault(name, ComparisonAccumulator()).merge(part)
        self.frames.merge(found.orthonormality)
        self.runs.extend(chunk.runs)
        self.usable += chunk.usable_samples
        self.unsmooth += found.unsmooth_samples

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
        done = {name: a.finish_with_bound(self.tolerance) for name, a in self.identities.items()}

        def group(prefix: str) -> dict[str, Agreement]:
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
        """Return the report of every chunk added.

        Raises
        ------
        NoUsableSampleError
            No sample was usable (and ``require_usable``), with the (body, reason) flags.
        """
        runs = degeneracy.merge_runs(self.runs)
        if self.usable == 0 and require_usable:
            flags: list[Flag] = sorted({(r.body, r.reason) for r in runs})
            described = "; ".join(f"{body}: {reason}" for body, reason in flags)
            raise NoUsableSampleError(
                "No sample of the grid is usable: the mothership's frame or the MAV's "
                f"position is undefined everywhere ({described}).",
                flags,
            )
        intervals = [
            FlaggedInterval(
                start=float(self.time[r.first]),
                stop=float(self.time[r.last]),
                reason=r.reason,
                body=r.body,
                samples=r.last - r.first + 1,
            )
            for r in runs
        ]
        warnings = self._warnings(intervals)
        # The exact comparisons add 10 times the direct path's error bound: the Frenet
        # jets' rounding (core.kinematics.rounding_reference), a stencil frame's stencils.
        velocity = self.velocity.finish_exact(self.tolerance)
        acceleration = self.acceleration.finish_exact(self.tolerance)
        angular = self.angular.finish_exact(self.tolerance)
        for name, accumulator, agreement in (
            ("velocity", self.velocity, velocity),
            ("acceleration", self.acceleration, acceleration),
            ("angular_velocity", self.angular, angular),
        ):
            frenet = self.frame is None or isinstance(self.frame, FrenetStep)
            warning = _wide_tolerance(name, accumulator, agreement, frenet)
            if warning:
                warnings.append(warning)
        position = self.position.finish(self.tolerance)
        derivatives = self._derivative_checks()
        identities = self._identities()
        orthonormality = self.frames.finish()
        checks: list[Agreement | Orthonormality] = [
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
            frame=None if self.frame is None else self.frame.report(),
        )

    def _warnings(self, intervals: list[FlaggedInterval]) -> list[str]:
        warnings = []
        if self.unsmooth:
            warnings.append(
                f"{self.unsmooth} sample checks left out of the derivative checks: a "
                "trajectory is not smooth within t +- 2h there (a kink of abs or sign)."
            )
        if self.angular.count == 0:
            axis = "B" if self.frame is None else "the frame's e3"
            warnings.append(
                "Euler-rate angular velocity not compared: the 3-1-3 angles are singular "
                f"({axis} parallel to k) at every usable sample."
            )
        fit = None if self.frame is None else getattr(self.frame.report(), "attitude", None)
        if fit is not None:
            outside = sum(i.samples for i in intervals if i.reason == ATTITUDE_EXTRAPOLATED)
            lo, hi = fit.time_range
            if outside:
                warnings.append(
                    f"{outside} samples lie outside the attitude data's time range "
                    f"[{lo:.6g}, {hi:.6g}]: its spline is extrapolated there."
                )
            if fit.largest_step > ATTITUDE_LARGE_STEP:
                warnings.append(
                    f"The attitude turns by up to {fit.largest_step:.3g} rad between two "
                    "samples: near pi the spline cannot tell the turn from the other way "
                    "round; sample it more often."
                )
        bodies = ((MOTHERSHIP, self.mothership), (MAV_RELATIVE, self.mav_relative))
        for name, trajectory in bodies:
            count = sum(i.samples for i in intervals if (i.body, i.reason) == (name, EXTRAPOLATED))
            if count and trajectory.time_range is not None:
                lo, hi = trajectory.time_range
                warnings.append(
                    f"{count} samples lie outside the {name} data's time range "
                    f"[{lo:.6g}, {hi:.6g}]: its fit is extrapolated there."
                )
        return warnings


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
    for start in range(0, t.size, chunk_size):
        stop = min(start + chunk_size, t.size)
        dt = local_step(
            t[start:stop],
            before=float(t[start - 1]) if start > 0 else None,
            after=float(t[stop]) if stop < t.size else None,
        )
        store = SeriesStore(stop - start)
        chunk = run_chunk(mothership, mav_relative, t[start:stop], dt, store, frame_kind=step)
        builder = _ReportBuilder(chunk.time, mothership, mav_relative, DEFAULT_TOLERANCE)
        builder.frame = None if frame is None else step
        builder.add(chunk)
        # One chunk may lie wholly in a degenerate stretch; only a grid with no
        # usable sample at all is an error, and iter_analysis cannot know that early.
        store.find_non_finite()
        yield AnalysisResult(chunk.time, store, builder.finish(require_usable=False))


def _wide_tolerance(
    name: str, found: ComparisonAccumulator, agreement: Agreement, frenet: bool
) -> str | None:
    """Say where an exact comparison's tolerance grew past ``WIDE_TOLERANCE``, if it did."""
    if agreement.tolerance <= WIDE_TOLERANCE or found.bound_time is None:
        return None
    paths = "Euler-rate and Darboux omega" if name == "angular_velocity" else "transport and direct"
    cause = (
        "near an inflection (R'' through 0, where float64 fixes the frame's derivatives only "
        "to eps |c'|/|c| and eps (|c'|/|c|)^2, c = R' x R'')"
        if frenet
        else "where the frame's stencils are least accurate"
    )
    where = f"t={found.bound_time:.17g}, {cause}"
    if agreement.tolerance >= NO_DIGIT:
        return (
            f"{name}: {paths} not verified (the check fails): their error bound leaves no "
            f"digit at {where}."
        )
    return (
        f"{name}: {paths} compared only to {agreement.tolerance:.2g} relative: their error "
        f"bound peaks at {where}."
    )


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
    frame_kind : FrameKind
        The mothership's moving frame (:data:`unsteady_frames.core.moving_frame.FRAME_KINDS`).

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
    builder = _ReportBuilder(t, mothership, mav_relative, tolerance)
    step = frame_step(frame, mothership, t)
    builder.frame = None if frame is None else step
    store = SeriesStore(t.size)
    for chunk in _chunks(mothership, mav_relative, t, chunk_size, store, step):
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
    # unsteady_frames.core.uncertainty builds on this module (validate_grid), so it is imported
    # here.
    from unsteady_frames.core.uncertainty import band_warnings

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
    builder = _ReportBuilder(t, mothership, mav_relative, tolerance)
    step = frame_step(frame, mothership, t)
    builder.frame = None if frame is None else step
    for chunk in _chunks(mothership, mav_relative, t, chunk_size, frame=step):
        builder.add(chunk)
    return builder.finish()
