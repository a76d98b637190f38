"""The runs of flagged samples of a chunk, by body and reason (math.md section 7)."""

from __future__ import annotations

from unsteady_frames.core import degeneracy, time_range
from unsteady_frames.core.names import (
    EULER_SINGULARITY,
    EXTRAPOLATED,
    MAV,
    MAV_RELATIVE,
    MOTHERSHIP,
    NOT_FINITE,
    ZERO_CURVATURE,
    ZERO_SPEED,
    Body,
)
from unsteady_frames.core.pipeline.outputs import Classified, EulerOnGrid, FrameOnGrid
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory


def _curve_runs(body: Body, curve: Classified, offset: int) -> list[degeneracy.Run]:
    return (
        degeneracy.runs(~curve.finite, NOT_FINITE, body, offset)
        + degeneracy.runs(curve.finite & ~curve.moving, ZERO_SPEED, body, offset)
        + degeneracy.runs(curve.moving & ~curve.curved, ZERO_CURVATURE, body, offset)
    )


def flagged_runs(
    trajectories: tuple[Trajectory, Trajectory],
    t: FloatArray,
    ms: Classified,
    rb: Classified,
    frame: FrameOnGrid,
    angles: EulerOnGrid,
    mav_moving: BoolArray,
    offset: int,
) -> list[degeneracy.Run]:
    """List the runs of flagged samples of the chunk, by body and reason (math.md section 7)."""
    usable = frame.valid & rb.finite
    mothership, mav_relative = trajectories
    frame_runs = [
        run
        for reason, flagged in frame.reasons
        for run in degeneracy.runs(flagged, reason, MOTHERSHIP, offset)
    ]
    return (
        frame_runs
        + _curve_runs(MOTHERSHIP, ms, offset)
        + _curve_runs(MAV_RELATIVE, rb, offset)
        + degeneracy.runs(usable & ~mav_moving, ZERO_SPEED, MAV, offset)
        + degeneracy.runs(frame.valid & ~angles.regular, EULER_SINGULARITY, MOTHERSHIP, offset)
        + degeneracy.runs(
            time_range.outside(mothership.time_range, t), EXTRAPOLATED, MOTHERSHIP, offset
        )
        + degeneracy.runs(
            time_range.outside(mav_relative.time_range, t), EXTRAPOLATED, MAV_RELATIVE, offset
        )
    )
