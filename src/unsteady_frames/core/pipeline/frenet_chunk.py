"""The chunk of :func:`core.pipeline.run_chunk` with the Frenet frame, on either backend.

Evaluate (numpy, or the compiled expression loops), then the inputs, curve,
transport, direct, Euler and motion steps (:mod:`unsteady_frames.core.kinematics.steps`:
the compiled kernels, or their numpy references), each writing straight into the grid's
:class:`unsteady_frames.core.series_store.SeriesStore` at the chunk's offset (no per-series
temporaries, nothing to mask afterwards: the kernels write 0 where a mask is
False; :meth:`unsteady_frames.core.series_store.SeriesStore.find_non_finite` finds any value that
is not finite afterwards), then the report's checks and runs
(:mod:`.checks`, :mod:`.stencil_checks`, :mod:`.flagged_runs`), which take what the
steps wrote.  The numpy fallback is this same code on the references.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import cast

import numpy as np

from unsteady_frames.core.catalogue import MaskName
from unsteady_frames.core.kinematics import steps
from unsteady_frames.core.kinematics.arrays import (
    CurveArrays,
    DirectArrays,
    EulerArrays,
    InputArrays,
    MotionArrays,
    PathInputs,
    TransportArrays,
)
from unsteady_frames.core.kinematics.direct_reference import DirectKinematics
from unsteady_frames.core.kinematics.frenet_reference import substitute_benign
from unsteady_frames.core.kinematics.transport_reference import TransportKinematics
from unsteady_frames.core.names import MAV_RELATIVE, MOTHERSHIP, Reason
from unsteady_frames.core.pipeline.checks import checks
from unsteady_frames.core.pipeline.flagged_runs import flagged_runs
from unsteady_frames.core.pipeline.inputs import MAV_RELATIVE_ORDER, MOTHERSHIP_ORDER
from unsteady_frames.core.pipeline.outputs import ChunkOutput
from unsteady_frames.core.pipeline.stencil_checks import stencil_checks
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory


@dataclass(frozen=True)
class Curve:
    """A curve's derivatives and masks, as the checks read them (:class:`.outputs.Classified`)."""

    derivatives: FloatArray
    finite: BoolArray
    moving: BoolArray
    curved: BoolArray
    scaled: bool


@dataclass(frozen=True)
class Frame:
    """The Frenet frame as the checks read it (:class:`.outputs.FrameOnGrid`)."""

    q: FloatArray
    omega_gs: FloatArray
    valid: BoolArray
    rotation_rate: FloatArray
    mothership: FloatArray
    kind: str = "frenet"
    rate_bounds: tuple[FloatArray, FloatArray] | None = None  # exact jets
    reasons: tuple[tuple[Reason, BoolArray], ...] = ()  # none beyond the mothership's
    orientation: Callable[[FloatArray, FloatArray], FloatArray] | None = None  # from R', R''
    knots: FloatArray | None = None


@dataclass(frozen=True)
class Euler:
    """Euler-rate omega (GS), where the angles are regular, and Q' (``outputs.EulerOnGrid``)."""

    omega_gs: FloatArray
    regular: BoolArray
    frame_rate: FloatArray


def _mask(window: SeriesStore, name: str) -> BoolArray:
    """Return the mask ``name`` of the window (a :data:`core.catalogue.MaskName`)."""
    return window.masks[cast(MaskName, name)]


def _curve(
    body: str,
    trajectory: Trajectory,
    t: FloatArray,
    order: int,
    dt: FloatArray,
    window: SeriesStore,
) -> tuple[Curve, bool]:
    """Evaluate a curve, write its series and masks into ``window``; its Curve, all finite.

    The derivatives X .. X^(order) (order + 1, N, 3) are zeroed where one is
    not finite (:func:`.inputs.evaluate`'s rule, on a copy), and those
    samples are marked False in ``{body}.finite``.
    """
    with np.errstate(all="ignore"):
        d = np.ascontiguousarray(trajectory.derivatives(t, order), dtype=np.float64)
    a = window.arrays
    finite = _mask(window, f"{body}.finite")
    given = InputArrays(
        a[f"{body}.position"], a[f"{body}.velocity"], a[f"{body}.acceleration"], finite
    )
    if steps.inputs(d, given):
        d = np.where(finite[None, :, None], d, 0.0)
    scaled = steps.needs_scaling(d, 1, d.shape[0] - 1)
    out = CurveArrays(
        speed=a[f"{body}.speed"],
        tangential_acceleration=a[f"{body}.tangential_acceleration"],
        normal_acceleration=a[f"{body}.normal_acceleration"],
        curvature=a[f"{body}.curvature"],
        torsion=a[f"{body}.torsion"],
        tangent=a[f"{body}.frame.tangent"],
        normal=a[f"{body}.frame.normal"],
        binormal=a[f"{body}.frame.binormal"],
        moving=_mask(window, f"{body}.moving"),
        curved=_mask(window, f"{body}.curved"),
    )
    written_finite = steps.curve(d, dt, finite, scaled, out)
    return Curve(d, finite, out.moving, out.curved, scaled), written_finite


def run_chunk(
    trajectories: tuple[Trajectory, Trajectory],
    t: FloatArray,
    dt: FloatArray,
    store: SeriesStore,
    offset: int = 0,
    with_checks: bool = True,
) -> ChunkOutput:
    """:func:`core.pipeline.run_chunk` with the Frenet frame, on the steps' backend.

    ``trajectories``: R(t) (GS) and rbar(t) (Frenet components); the rest as there.
    """
    mothership, mav_relative = trajectories
    n = t.size
    window = store.window(offset, n)
    a, m = window.arrays, window.masks
    # X, X', X'' are finite (the rest zeroed); each kernel says of its own outputs.
    ms, ms_written_finite = _curve(MOTHERSHIP, mothership, t, MOTHERSHIP_ORDER, dt, window)
    rb, rb_written_finite = _curve(MAV_RELATIVE, mav_relative, t, MAV_RELATIVE_ORDER, dt, window)
    ms_values, rb_values, rb_finite = ms.derivatives, rb.derivatives, rb.finite
    written_finite = ms_written_finite and rb_written_finite
    frame_valid = ms.curved  # Frenet: defined where the mothership is curved
    m["frame.defined"][...] = frame_valid
    usable = m["mav.defined"]
    np.logical_and(frame_valid, rb_finite, out=usable)

    # The two approaches: the same inputs, two kernels that share no code.
    moved = TransportArrays(
        omega_gs=a["frame_motion.angular_velocity.darboux"],
        omega_frenet=a["frame_motion.angular_velocity_frenet"],
        alpha_gs=a["frame_motion.angular_acceleration"],
        relative_position_gs=a["mav.relative_position"],
        position_gs=a["mav.position"],
        velocity_gs=a["mav.velocity.transport"],
        acceleration_gs=a["mav.acceleration.transport"],
    )
    shared = PathInputs(ms_values, rb_values, frame_valid, rb_finite, ms.scaled)
    written_finite &= steps.transport(shared, moved)
    differentiated = DirectArrays(
        position_gs=np.empty((n, 3)),
        velocity_gs=a["mav.velocity.direct"],
        acceleration_gs=a["mav.acceleration.direct"],
        frame_q=np.empty((n, 3, 3)),
        frame_q_rate=np.empty((n, 3, 3)),
    )
    written_finite &= steps.direct(shared, differentiated)
    angles = EulerArrays(
        phi=a["frame_motion.euler_angles.phi"],
        theta=a["frame_motion.euler_angles.theta"],
        psi=a["frame_motion.euler_angles.psi"],
        phi_rate=a["frame_motion.euler_rates.phi"],
        theta_rate=a["frame_motion.euler_rates.theta"],
        psi_rate=a["frame_motion.euler_rates.psi"],
        angular_velocity_frenet=a["frame_motion.euler_body_rates"],
        angular_velocity_gs=a["frame_motion.angular_velocity.euler"],
        regular=m["euler.regular"],
    )
    written_finite &= steps.euler(
        differentiated.frame_q, differentiated.frame_q_rate, frame_valid, angles
    )
    for way, v, acc in (
        ("transport", moved.velocity_gs, moved.acceleration_gs),
        ("direct", differentiated.velocity_gs, differentiated.acceleration_gs),
    ):
        found_motion = MotionArrays(
            speed=a[f"mav.speed.{way}"],
            tangential_acceleration=a[f"mav.tangential_acceleration.{way}"],
            normal_acceleration=a[f"mav.normal_acceleration.{way}"],
            moving=_mask(window, f"mav.moving_{way}"),
        )
        written_finite &= steps.motion(v, acc, usable, dt, found_motion)
    # G = Q^T: rows T, N, B of the mothership, where its frame is defined.
    rotation = a["frame_motion.rotation"]
    np.multiply(a["mothership.frame.tangent"], frame_valid[:, None], out=rotation[:, 0])
    rotation[:, 1] = a["mothership.frame.normal"]
    rotation[:, 2] = a["mothership.frame.binormal"]
    if written_finite:  # every series of the window (G is T, N, B): no scan needed
        store.verified_finite += n

    frame = Frame(
        q=np.swapaxes(rotation, -1, -2),
        omega_gs=moved.omega_gs,
        valid=frame_valid,
        rotation_rate=a["mothership.speed"]
        * np.hypot(a["mothership.curvature"], a["mothership.torsion"]),
        mothership=ms_values if frame_valid.all() else substitute_benign(ms_values, ~frame_valid),
    )
    transport = TransportKinematics(
        relative_position_gs=moved.relative_position_gs,
        position_gs=moved.position_gs,
        velocity_gs=moved.velocity_gs,
        acceleration_gs=moved.acceleration_gs,
    )
    direct = DirectKinematics(
        position_gs=differentiated.position_gs,
        velocity_gs=differentiated.velocity_gs,
        acceleration_gs=differentiated.acceleration_gs,
    )
    euler = Euler(angles.angular_velocity_gs, angles.regular, differentiated.frame_q_rate)
    found = checks(t, ms, rb, frame, transport, direct, euler)
    if with_checks:
        stencil_checks(found, trajectories, t, dt, ms, rb, frame, direct, euler, window)
    runs = flagged_runs(trajectories, t, ms, rb, frame, euler, m["mav.moving_direct"], offset)
    return ChunkOutput(offset, t, found, int(usable.sum()), runs)
