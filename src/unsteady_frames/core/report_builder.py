"""The consistency report of a grid, folded chunk by chunk (math.md section 11).

:class:`ReportBuilder` merges each chunk's statistics
(:class:`unsteady_frames.core.pipeline.outputs.ChunkChecks`) and flagged runs, then
finishes them into one :class:`~unsteady_frames.core.consistency_report.ConsistencyReport`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from unsteady_frames.core import degeneracy
from unsteady_frames.core.consistency import ComparisonAccumulator, OrthonormalityAccumulator
from unsteady_frames.core.consistency_report import (
    Agreement,
    BodyDerivatives,
    ConsistencyReport,
    DerivativeChecks,
    FlaggedInterval,
    Identities,
    Orthonormality,
)
from unsteady_frames.core.errors import NoUsableSampleError
from unsteady_frames.core.frames.outputs import FrameStep, FrenetStep
from unsteady_frames.core.names import (
    ATTITUDE_EXTRAPOLATED,
    EXTRAPOLATED,
    MAV_RELATIVE,
    MOTHERSHIP,
    Flag,
)
from unsteady_frames.core.pipeline import ChunkOutput
from unsteady_frames.core.thresholds import (
    ATTITUDE_LARGE_STEP,
    DERIVATIVE_TOLERANCE,
    MOTION_TOLERANCE,
    NO_DIGIT,
    WIDE_TOLERANCE,
)
from unsteady_frames.core.trajectory import FloatArray, Trajectory


def _new() -> ComparisonAccumulator:
    return ComparisonAccumulator()


@dataclass
class ReportBuilder:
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
