"""The checks that evaluate the trajectories again, and the identities (math.md section 11)."""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import identities, stencils, thresholds, vec
from unsteady_frames.core.consistency import ComparisonAccumulator
from unsteady_frames.core.kinematics.direct_reference import DirectKinematics, frame_jet
from unsteady_frames.core.kinematics.frenet_reference import substitute_benign
from unsteady_frames.core.pipeline.outputs import (
    ChunkChecks,
    Classified,
    DerivativeAccumulators,
    EulerOnGrid,
    FrameOnGrid,
)
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory


def _derivative_check(
    trajectory: Trajectory, t: FloatArray, d: FloatArray, finite: BoolArray, dt: FloatArray
) -> tuple[DerivativeAccumulators, FloatArray]:
    """Check each consumed derivative of ``trajectory`` against its reference; and time scale."""
    reference = stencils.derivative_reference(trajectory, t, d, dt)
    valid = finite & reference.valid
    orders = []
    for k in range(1, d.shape[0]):
        accumulator = ComparisonAccumulator()
        accumulator.add(t, d[k], reference.derivatives[k - 1], valid, bound=reference.bound[k - 1])
        orders.append(accumulator)
    unsmooth = int((finite & ~reference.valid).sum()) if reference.unsmooth else 0
    return DerivativeAccumulators(reference.method, orders, unsmooth), reference.scale


def stencil_checks(
    found: ChunkChecks,
    trajectories: tuple[Trajectory, Trajectory],
    t: FloatArray,
    dt: FloatArray,
    ms: Classified,
    rb: Classified,
    frame: FrameOnGrid,
    differentiated: DirectKinematics,
    angles: EulerOnGrid,
    store: SeriesStore,
) -> None:
    """Add the checks that evaluate the trajectories again, and the identities (section 11).

    They run on every sample of a chunk of up to ``CHECK_SAMPLES`` and on an
    evenly strided subset of a longer one, so their cost stays a small
    fraction of the analysis.  ``store`` holds the chunk's returned series.
    """
    mothership, mav_relative = trajectories
    usable = frame.valid & rb.finite
    every = slice(0, None, max(1, -(-t.size // thresholds.CHECK_SAMPLES)))
    ts, dts = t[every], dt[every]
    ms_derivatives, ms_scale = _derivative_check(
        mothership, ts, ms.derivatives[:, every], ms.finite[every], dts
    )
    rb_derivatives, rb_scale = _derivative_check(
        mav_relative, ts, rb.derivatives[:, every], rb.finite[every], dts
    )
    with np.errstate(divide="ignore"):
        rotation_scale = 1.0 / frame.rotation_rate[every]
    r_scale = stencils.with_fallback(
        np.minimum(np.minimum(ms_scale, rb_scale), rotation_scale), dts
    )
    if frame.orientation is None:
        position = stencils.position_from_inputs(
            frame.mothership[:3, every], rb.derivatives[0, every]
        )
    else:
        position = frame.mothership[0, every] + vec.columns_times(
            frame.q[every], rb.derivatives[0, every]
        )
    reference = stencils.motion_reference(
        mothership,
        mav_relative,
        ts,
        position,
        r_scale,
        orientation=frame.orientation,
        frame_knots=frame.knots,
    )
    valid = usable[every] & reference.valid
    found.mav_velocity.add(
        ts, differentiated.velocity_gs[every], reference.velocity, valid, reference.velocity_bound
    )
    found.mav_acceleration.add(
        ts,
        differentiated.acceleration_gs[every],
        reference.acceleration,
        valid,
        reference.acceleration_bound,
    )
    rb_regular = substitute_benign(rb.derivatives[:, every], ~rb.curved[every])
    rb_frame_rate = frame_jet(rb_regular, order=1, scale=rb.scaled).derivatives_q()[1]
    if frame.kind == "frenet":
        ms_frame_rate = angles.frame_rate[every]
    else:  # the mothership's own Frenet frame (its curve kinematics), not the chosen frame
        ms_regular = substitute_benign(ms.derivatives[:, every], ~ms.curved[every])
        ms_frame_rate = frame_jet(ms_regular, order=1, scale=ms.scaled).derivatives_q()[1]
    found.identities = identities.all_identities(ts, every, store, ms_frame_rate, rb_frame_rate)
    if frame.rate_bounds is not None:  # body rates from a stencil Q': within its bound
        found.identities["euler_body_rates"].bound_max = float(
            frame.rate_bounds[0][every][angles.regular[every]].max(initial=0.0)
        )
    found.mothership_derivatives = ms_derivatives
    found.mav_relative_derivatives = rb_derivatives
    found.unsmooth_samples = (
        ms_derivatives.unsmooth
        + rb_derivatives.unsmooth
        + (0 if reference.rough is None else int((usable[every] & reference.rough).sum()))
    )
