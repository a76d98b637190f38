"""The check the stencil frame kinds share: the direct path against the transport theorem."""

from __future__ import annotations

from unsteady_frames.core import vec
from unsteady_frames.core.frames.kinds import DirectMotion
from unsteady_frames.core.kinematics.transport_reference import TransportKinematics

BOUND_AT_MOST = 1e-6
"""A stencil's error bounds stay under this much of the largest |v| (|a|)."""


def assert_direct_matches_transport(
    direct: DirectMotion, transport: TransportKinematics, relative_error: float
) -> None:
    """Check the direct v and a (GS, shape (N, 3)) against the transport theorem's.

    Each error is within the direct path's bound at every sample, and at most
    ``relative_error`` of the largest |reference|; each bound is under
    :data:`BOUND_AT_MOST` of it.
    """
    assert direct.velocity_bound is not None
    assert direct.acceleration_bound is not None
    for value, reference, bound in (
        (direct.velocity_gs, transport.velocity_gs, direct.velocity_bound),
        (direct.acceleration_gs, transport.acceleration_gs, direct.acceleration_bound),
    ):
        error = vec.norm(value - reference)
        assert (error <= bound).all()
        assert error.max() / vec.norm(reference).max() < relative_error
        assert bound.max() / vec.norm(reference).max() < BOUND_AT_MOST
