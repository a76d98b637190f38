"""The chunk of any frame kind, on numpy: frame step, both approaches, Euler, series.

The frame kinds other than Frenet (flight path, Bishop, attitude:
:mod:`unsteady_frames.core.frames`) have no compiled kernel: their chunk runs
the vectorised references of :mod:`unsteady_frames.core.kinematics` on the frame
step's :class:`~unsteady_frames.core.moving_frame.FrameOutput`, then names every
series (:func:`assemble`).  The transport and direct steps share their inputs
(the derivative stacks and the frame) and nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import thresholds
from unsteady_frames.core.catalogue import MaskName
from unsteady_frames.core.kinematics.direct_reference import DirectKinematics, direct_kinematics
from unsteady_frames.core.kinematics.euler_reference import (
    EulerAngles313,
    body_rates_313,
    euler_angles_313,
)
from unsteady_frames.core.kinematics.frenet_reference import CurveState, classify
from unsteady_frames.core.kinematics.motion_reference import motion
from unsteady_frames.core.kinematics.transport_reference import (
    FrameRotation,
    TransportKinematics,
    frenet_to_gs,
    transport_kinematics,
)
from unsteady_frames.core.moving_frame import FrameKind, FrameOutput
from unsteady_frames.core.names import MAV_RELATIVE, MOTHERSHIP
from unsteady_frames.core.pipeline.checks import checks
from unsteady_frames.core.pipeline.flagged_runs import flagged_runs
from unsteady_frames.core.pipeline.inputs import MAV_RELATIVE_ORDER, MOTHERSHIP_ORDER, evaluate
from unsteady_frames.core.pipeline.outputs import ChunkOutput
from unsteady_frames.core.pipeline.stencil_checks import stencil_checks
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory


def transport(
    mothership: FloatArray, mav_relative: FloatArray, frame: FrameOutput
) -> TransportKinematics:
    """Compute rho, r, v, a from the transport theorem (math.md section 4).

    Parameters
    ----------
    mothership : ndarray, shape (5, N, 3)
        R to R'''' the frame step regularised (``frame.mothership``), GS (L, L/T, ...).
    mav_relative : ndarray, shape (4, N, 3)
        rbar to rbar''', frame components.
    frame : FrameOutput
        Q, omega and alpha (GS).
    """
    rotation = FrameRotation(frame.omega_gs, frame.omega_frame, frame.alpha_gs)
    return transport_kinematics(mothership[:3], frame.q, mav_relative[:3], rotation)


def direct(
    mothership: FloatArray, mav_relative: FloatArray, frame: FrameOutput
) -> DirectKinematics:
    """Compute r, v, a by differentiating r = R + Q rbar (math.md section 5).

    Uses only the jets of Q's columns, never omega or alpha.

    Parameters
    ----------
    mothership : ndarray, shape (5, N, 3)
        R to R'''' (``frame.mothership``), GS components.
    mav_relative : ndarray, shape (4, N, 3)
        rbar to rbar''', frame components.
    frame : FrameOutput
    """
    return direct_kinematics(mothership, mav_relative[:3], frame.jet)


@dataclass(frozen=True)
class EulerOutput:
    """The 3-1-3 angles of G and what follows from them (math.md section 6).

    Attributes
    ----------
    angles : EulerAngles313
        phi, theta, psi (rad) and their rates (rad/T), each (N,).
    body_rates_frame : ndarray, shape (N, 3)
        omega from the Euler rates, frame components (rad/T).
    omega_gs : ndarray, shape (N, 3)
        Q times ``body_rates_frame``, GS components (rad/T).
    regular : ndarray of bool, shape (N,)
        Where the frame is defined and sin(theta) is above the threshold.
    frame_rate : ndarray, shape (N, 3, 3)
        Q', exact, from the frame's jets.
    """

    angles: EulerAngles313
    body_rates_frame: FloatArray
    omega_gs: FloatArray
    regular: BoolArray
    frame_rate: FloatArray


def euler(frame: FrameOutput) -> EulerOutput:
    """Compute the 3-1-3 angles from the exact G and G' of the frame's jets (section 6)."""
    q_jet = frame.jet.derivatives_q()
    angles = euler_angles_313(np.swapaxes(q_jet[0], -1, -2), np.swapaxes(q_jet[1], -1, -2))
    regular = frame.valid & (angles.sin_theta > thresholds.EULER_SINE_TOL)
    body_rates = body_rates_313(angles)
    return EulerOutput(angles, body_rates, frenet_to_gs(q_jet[0], body_rates), regular, q_jet[1])


def assemble(
    ms: CurveState,
    rb: CurveState,
    frame: FrameOutput,
    moved: TransportKinematics,
    differentiated: DirectKinematics,
    angles: EulerOutput,
    dt: FloatArray,
) -> tuple[dict[str, FloatArray], dict[MaskName, BoolArray]]:
    """Name every catalogue series and mask of the chunk (math.md sections 2 to 6).

    The data is not yet masked: every key is a :data:`unsteady_frames.core.catalogue.CATALOGUE`
    name or a :data:`unsteady_frames.core.catalogue.MASKS` name, exactly once.

    :meth:`unsteady_frames.core.series_store.SeriesStore.write` then zeroes the undefined
    samples and records any defined sample that is not finite.
    """
    usable = frame.valid & rb.finite
    moved_motion = motion(moved.velocity_gs, moved.acceleration_gs, usable, dt)
    direct_motion = motion(differentiated.velocity_gs, differentiated.acceleration_gs, usable, dt)
    series: dict[str, FloatArray] = {}
    for body, curve in ((MOTHERSHIP, ms), (MAV_RELATIVE, rb)):
        d, state = curve.derivatives, curve.frenet
        series.update(
            {
                f"{body}.position": d[0],
                f"{body}.velocity": d[1],
                f"{body}.acceleration": d[2],
                f"{body}.speed": state.speed,
                f"{body}.tangential_acceleration": state.tangential_acceleration,
                f"{body}.normal_acceleration": state.normal_acceleration,
                f"{body}.curvature": state.curvature,
                f"{body}.torsion": state.torsion,
                f"{body}.frame.tangent": state.tangent,
                f"{body}.frame.normal": state.normal,
                f"{body}.frame.binormal": state.binormal,
            }
        )
    for way, found in (("transport", moved_motion), ("direct", direct_motion)):
        series[f"mav.speed.{way}"] = found.speed
        series[f"mav.tangential_acceleration.{way}"] = found.tangential_acceleration
        series[f"mav.normal_acceleration.{way}"] = found.normal_acceleration
    a = angles.angles
    series.update(
        {
            "mav.position": moved.position_gs,
            "mav.relative_position": moved.relative_position_gs,
            "mav.velocity.transport": moved.velocity_gs,
            "mav.velocity.direct": differentiated.velocity_gs,
            "mav.acceleration.transport": moved.acceleration_gs,
            "mav.acceleration.direct": differentiated.acceleration_gs,
            "frame_motion.rotation": np.swapaxes(frame.q, -1, -2),
            "frame_motion.angular_velocity.darboux": frame.omega_gs,
            "frame_motion.angular_velocity.euler": angles.omega_gs,
            "frame_motion.angular_velocity_frenet": frame.omega_frame,
            "frame_motion.angular_acceleration": frame.alpha_gs,
            "frame_motion.euler_angles.phi": a.phi,
            "frame_motion.euler_angles.theta": a.theta,
            "frame_motion.euler_angles.psi": a.psi,
            "frame_motion.euler_rates.phi": a.phi_rate,
            "frame_motion.euler_rates.theta": a.theta_rate,
            "frame_motion.euler_rates.psi": a.psi_rate,
            "frame_motion.euler_body_rates": angles.body_rates_frame,
        }
    )
    masks: dict[MaskName, BoolArray] = {
        "mothership.finite": ms.finite,
        "mothership.moving": ms.moving,
        "mothership.curved": ms.curved,
        "mav_relative.finite": rb.finite,
        "mav_relative.moving": rb.moving,
        "mav_relative.curved": rb.curved,
        "frame.defined": frame.valid,
        "mav.defined": usable,
        "mav.moving_transport": moved_motion.moving,
        "mav.moving_direct": direct_motion.moving,
        "euler.regular": angles.regular,
    }
    return series, masks


def run_chunk(
    frame_kind: FrameKind,
    trajectories: tuple[Trajectory, Trajectory],
    t: FloatArray,
    dt: FloatArray,
    store: SeriesStore,
    offset: int,
    with_checks: bool,
) -> ChunkOutput:
    """:func:`unsteady_frames.core.pipeline.run_chunk` with any frame kind, on numpy.

    ``trajectories``: R(t) (GS) and rbar(t) (frame components); the rest as there.
    """
    mothership, mav_relative = trajectories
    ms_values, ms_finite = evaluate(mothership, t, MOTHERSHIP_ORDER)
    rb_values, rb_finite = evaluate(mav_relative, t, MAV_RELATIVE_ORDER)
    ms = classify(ms_values, ms_finite, dt)
    rb = classify(rb_values, rb_finite, dt)
    frame = frame_kind(ms, t)
    # A sum or product of finite inputs may leave the float range (r = R + Q rbar near
    # 1e308): SeriesStore.find_non_finite records it, the service refuses it by name.
    with np.errstate(over="ignore", invalid="ignore"):
        moved = transport(frame.mothership, rb.derivatives, frame)
        differentiated = direct(frame.mothership, rb.derivatives, frame)
        angles = euler(frame)
        series, masks = assemble(ms, rb, frame, moved, differentiated, angles, dt)
        found = checks(t, ms, rb, frame, moved, differentiated, angles)
    store.write(offset, series, masks)

    if with_checks:
        window = store.window(offset, t.size)
        stencil_checks(found, trajectories, t, dt, ms, rb, frame, differentiated, angles, window)
    runs = flagged_runs(trajectories, t, ms, rb, frame, angles, masks["mav.moving_direct"], offset)
    return ChunkOutput(offset, t, found, int((frame.valid & rb.finite).sum()), runs)
