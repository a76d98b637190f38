"""The exact comparisons of the consistency report on one chunk (math.md section 11)."""

from __future__ import annotations

from unsteady_frames.core import vec
from unsteady_frames.core.consistency import ComparisonAccumulator, OrthonormalityAccumulator
from unsteady_frames.core.kinematics.direct_reference import DirectKinematics
from unsteady_frames.core.kinematics.steps import frenet_rate_bounds
from unsteady_frames.core.kinematics.transport_reference import TransportKinematics
from unsteady_frames.core.pipeline.outputs import (
    ChunkChecks,
    Classified,
    EulerOnGrid,
    FrameOnGrid,
)
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


def _compare(
    t: FloatArray,
    value: FloatArray,
    reference: FloatArray,
    valid: BoolArray,
    bound: FloatArray | None = None,
) -> ComparisonAccumulator:
    accumulator = ComparisonAccumulator()
    accumulator.add(t, value, reference, valid, bound=bound)
    return accumulator


def checks(
    t: FloatArray,
    ms: Classified,
    rb: Classified,
    frame: FrameOnGrid,
    moved: TransportKinematics,
    differentiated: DirectKinematics,
    angles: EulerOnGrid,
) -> ChunkChecks:
    """Compute the exact comparisons of the report on one chunk (math.md section 11)."""
    usable = frame.valid & rb.finite
    orthonormality = OrthonormalityAccumulator()
    orthonormality.add(frame.q, frame.valid)
    bounds = motion_bounds(frame, rb.derivatives, ms.scaled)
    return ChunkChecks(
        velocity=_compare(t, moved.velocity_gs, differentiated.velocity_gs, usable, bounds[0]),
        acceleration=_compare(
            t, moved.acceleration_gs, differentiated.acceleration_gs, usable, bounds[1]
        ),
        angular_velocity=_compare(t, angles.omega_gs, frame.omega_gs, angles.regular, bounds[2]),
        position=_compare(t, moved.position_gs, differentiated.position_gs, usable),
        orthonormality=orthonormality,
    )


def motion_bounds(
    frame: FrameOnGrid, mav_relative: FloatArray, scaled: bool = True
) -> tuple[FloatArray | None, FloatArray | None, FloatArray | None]:
    """Error bounds of the direct path's v and a and of the Euler-rate omega, each (N,).

    From the bounds e1, e2 of Q' and Q'': |dv| <= e1 |rbar|, |da| <= e2 |rbar|
    + 2 e1 |rbar'|, |d omega| <= e1.  A stencil frame gives its own
    (``frame.rate_bounds``); for Frenet they are the jets' rounding
    (:func:`unsteady_frames.core.kinematics.steps.frenet_rate_bounds`), which matters only near an
    inflection; None (plain exact comparisons) for the flight-path frame.
    ``scaled``: whether the mothership's magnitudes need scaling (its ``scaled``).
    """
    if frame.rate_bounds is not None:
        first, second = frame.rate_bounds
    elif frame.kind == "frenet":
        first, second = frenet_rate_bounds(frame.mothership, scaled)
    else:
        return None, None, None
    size, rate = vec.norm(mav_relative[0]), vec.norm(mav_relative[1])
    return first * size, second * size + 2.0 * first * rate, first
