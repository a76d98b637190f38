"""The pipeline's two paths on one frame step, and the check the stencil frame kinds share."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import degeneracy, vec
from unsteady_frames.core.frames.outputs import FrameStep
from unsteady_frames.core.kinematics.direct_reference import DirectKinematics
from unsteady_frames.core.kinematics.frenet_reference import classify
from unsteady_frames.core.kinematics.transport_reference import TransportKinematics
from unsteady_frames.core.moving_frame import FrameOutput
from unsteady_frames.core.pipeline.any_frame import direct, transport
from unsteady_frames.core.pipeline.checks import motion_bounds

BOUND_AT_MOST = 1e-6
"""A stencil's error bounds stay under this much of the largest |v| (|a|)."""


@dataclass(frozen=True)
class Paths:
    """One frame step's output and both paths the pipeline computes from it (GS, (N, 3))."""

    frame: FrameOutput
    transport: TransportKinematics
    direct: DirectKinematics
    velocity_bound: np.ndarray | None
    acceleration_bound: np.ndarray | None


def pipeline_paths(
    step: FrameStep, mothership: np.ndarray, mav_relative: np.ndarray, t: np.ndarray
) -> Paths:
    """Run ``step`` and the pipeline's transport and direct steps on R .. R'''' (5, N, 3).

    ``mav_relative`` is rbar, rbar', rbar'' (3, N, 3) in frame components;
    the bounds are the consistency report's (:func:`motion_bounds`).
    """
    curve = classify(mothership, np.ones(t.shape, dtype=bool), degeneracy.local_step(t))
    frame = step(curve, t)
    bounds = motion_bounds(frame, mav_relative, curve.scaled)
    return Paths(
        frame,
        transport(frame.mothership, mav_relative, frame),
        direct(frame.mothership, mav_relative, frame),
        bounds[0],
        bounds[1],
    )


def assert_direct_matches_transport(paths: Paths, relative_error: float) -> None:
    """Check the direct v and a (GS, shape (N, 3)) against the transport theorem's.

    Each error is within the direct path's bound at every sample, and at most
    ``relative_error`` of the largest |reference|; each bound is under
    :data:`BOUND_AT_MOST` of it.
    """
    assert paths.velocity_bound is not None
    assert paths.acceleration_bound is not None
    for value, reference, bound in (
        (paths.direct.velocity_gs, paths.transport.velocity_gs, paths.velocity_bound),
        (
            paths.direct.acceleration_gs,
            paths.transport.acceleration_gs,
            paths.acceleration_bound,
        ),
    ):
        error = vec.norm(value - reference)
        assert (error <= bound).all()
        assert error.max() / vec.norm(reference).max() < relative_error
        assert bound.max() / vec.norm(reference).max() < BOUND_AT_MOST
