"""One chunk of the analysis: every series on a slice of the grid.

The two derivative approaches share their inputs here (the derivatives of
R and rbar) and nothing else: :mod:`core.rotating` and :mod:`core.direct`
never call each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from core import degeneracy, identities, stencils, time_range, vec
from core.consistency import ComparisonAccumulator, OrthonormalityAccumulator
from core.degeneracy import BoolArray
from core.direct import direct_kinematics, frame_jet
from core.euler import body_rates_313, euler_angles_313
from core.frenet import FrenetState, frenet_state, substitute_benign
from core.result import (
    AnalysisResult,
    ConsistencyReport,
    CurveKinematics,
    FrameMotion,
    MavKinematics,
    MotionKinematics,
)
from core.rotating import darboux_rotation, frenet_to_gs, transport_kinematics
from core.trajectory import FloatArray, Trajectory

MOTHERSHIP_ORDER = 4  # alpha needs tau', hence R''''
MAV_ORDER = 3  # rbar'' for the transport theorem, rbar''' for the torsion of rbar


_PRODUCT_SAFE = 1e300
"""Products |v| |a| below this need no scaling."""
CHECK_SAMPLES = 256
"""Samples per chunk of the derivative checks and the identities (a stride beyond)."""


def masked(values: FloatArray, valid: BoolArray) -> np.ma.MaskedArray:
    """``values`` (shape (N, ...)) masked where not ``valid`` (shape (N,)), data 0 there."""
    if valid.all():
        return values.view(np.ma.MaskedArray)  # mask np.ma.nomask; the cheapest construction
    shape = valid.shape + (1,) * (values.ndim - 1)
    mask = np.broadcast_to(~valid.reshape(shape), values.shape)
    return np.ma.MaskedArray(np.where(mask, 0.0, values), mask=mask.copy())


def _evaluate(trajectory: Trajectory, t: FloatArray, order: int) -> tuple[FloatArray, BoolArray]:
    """Derivatives (order + 1, N, 3) with non-finite samples zeroed, and the finite mask."""
    with np.errstate(all="ignore"):
        values = np.asarray(trajectory.derivatives(t, order), dtype=np.float64)
    # all(axis=0).all(axis=1): 3x faster than all(axis=(0, 2)) on (K + 1, N, 3)
    finite: BoolArray = np.asarray(np.asarray(np.isfinite(values).all(axis=0)).all(axis=1))
    if not finite.all():
        values = np.where(finite[None, :, None], values, 0.0)
    return values, finite


def _outside(trajectory: Trajectory, t: FloatArray) -> BoolArray:
    """Flag the samples outside the trajectory's data time range (one rule: core.time_range)."""
    return time_range.outside(trajectory.time_range, t)


def _classify(
    norms: list[FloatArray], finite: BoolArray, dt: FloatArray, state: FrenetState
) -> tuple[BoolArray, BoolArray]:
    """(moving, curved): where T is defined, and where N and B are too (local tests).

    ``norms`` are |X'|, |X''|, ... (each shape (N,)); ``state`` is the curve's
    :func:`frenet_state`, whose scaled norms the collinearity test reuses.
    """
    m1, m2 = state.scales
    speed_change = degeneracy.change_over_step(norms[1:2], dt)  # |X''| dt
    moving = finite & ~degeneracy.zero_speed(state.speed, speed_change, m1)
    floor = degeneracy.ACCELERATION_RTOL * degeneracy.change_over_step(norms[2:3], dt) / m2
    curved = moving & ~degeneracy.collinear(
        state.scaled_cross_norm, state.scaled_speed, state.scaled_acceleration_norm, floor
    )
    return moving, curved


def _curve(
    d: FloatArray, finite: BoolArray, moving: BoolArray, curved: BoolArray, state: FrenetState
) -> CurveKinematics:
    """Masked intrinsic kinematics of a curve from its derivatives (4, N, 3).

    ``state`` is ``frenet_state(d[1], d[2], d[3])``.
    """
    return CurveKinematics(
        position=masked(d[0], finite),
        velocity=masked(d[1], finite),
        acceleration=masked(d[2], finite),
        speed=masked(state.speed, finite),
        tangential_acceleration=masked(state.tangential_acceleration, moving),
        normal_acceleration=masked(state.normal_acceleration, moving),
        curvature=masked(state.curvature, moving),
        torsion=masked(state.torsion, curved),
        tangent=masked(state.tangent, moving),
        normal=masked(state.normal, curved),
        binormal=masked(state.binormal, curved),
    )


def _motion(
    velocity: FloatArray, acceleration: FloatArray, valid: BoolArray, dt: FloatArray
) -> tuple[MotionKinematics, BoolArray]:
    """Speed, a_T, a_N of (v, a), each shape (N,), and where the speed is nonzero."""
    speed = vec.norm(velocity)
    magnitude = vec.norm(acceleration)
    moving = valid & ~degeneracy.zero_speed(speed, magnitude * dt)
    if float(speed.max(initial=0.0)) * float(magnitude.max(initial=0.0)) < _PRODUCT_SAFE:
        safe = np.where(moving, speed, 1.0)
        a_t = vec.dot(velocity, acceleration) / safe
        a_n = vec.norm(vec.cross(velocity, acceleration)) / safe
    else:  # products beyond the float range: from the unit-scaled velocity
        unit_velocity, scale = vec.scaled(velocity)
        safe = np.where(moving, speed / scale, 1.0)
        a_t = vec.dot(unit_velocity, acceleration) / safe
        a_n = vec.norm(vec.cross(unit_velocity, acceleration)) / safe
    return (
        MotionKinematics(
            speed=masked(speed, valid),
            tangential_acceleration=masked(a_t, moving),
            normal_acceleration=masked(a_n, moving),
        ),
        moving,
    )


def _runs_of_curve(
    body: str, finite: BoolArray, moving: BoolArray, curved: BoolArray, offset: int
) -> list[degeneracy.Run]:
    return (
        degeneracy.runs(~finite, "not_finite", body, offset)
        + degeneracy.runs(finite & ~moving, "zero_speed", body, offset)
        + degeneracy.runs(moving & ~curved, "zero_curvature", body, offset)
    )


@dataclass(frozen=True)
class DerivativeAccumulators:
    """Per-chunk statistics of one body's derivative checks (orders 1 .. K)."""

    method: str
    orders: list[ComparisonAccumulator]
    unsmooth: int = 0


def _derivative_check(
    trajectory: Trajectory, t: FloatArray, d: FloatArray, finite: BoolArray, dt: FloatArray
) -> tuple[DerivativeAccumulators, FloatArray]:
    """Each consumed derivative of ``trajectory`` against its reference; and the time scale."""
    reference = stencils.derivative_reference(trajectory, t, d, dt)
    valid = finite & reference.valid
    orders = []
    for k in range(1, d.shape[0]):
        accumulator = ComparisonAccumulator()
        accumulator.add(t, d[k], reference.derivatives[k - 1], valid, bound=reference.bound[k - 1])
        orders.append(accumulator)
    unsmooth = int((finite & ~reference.valid).sum()) if reference.unsmooth else 0
    return DerivativeAccumulators(reference.method, orders, unsmooth), reference.scale


def _identities(
    t: FloatArray,
    every: slice,
    mothership: CurveKinematics,
    mav_relative: CurveKinematics,
    mav: MavKinematics,
    frame_motion: FrameMotion,
    mothership_frame_rate: FloatArray,
    mav_relative_frame_rate: FloatArray,
) -> dict[str, ComparisonAccumulator]:
    """The identities of :mod:`core.identities` on the returned series, flat by name.

    ``t`` are the times of the samples ``every``; the frame rates Q' are given there.
    """
    out = {
        "frenet_serret.mothership": identities.frenet_serret(
            t, mothership, mothership_frame_rate, every
        ),
        "frenet_serret.mav_relative": identities.frenet_serret(
            t, mav_relative, mav_relative_frame_rate, every
        ),
        "relative_position": identities.relative_position(
            t, mav, mav_relative, frame_motion, every
        ),
        "euler_rotation": identities.euler_rotation(t, frame_motion, every),
        "euler_body_rates": identities.euler_body_rates(t, frame_motion, every),
    }
    speed, components = identities.intrinsic(t, mothership, mav_relative, mav, every)
    out.update({f"speed.{body}": value for body, value in speed.items()})
    out.update({f"acceleration_components.{body}": value for body, value in components.items()})
    return out


@dataclass(frozen=True)
class ChunkOutput:
    """Series of one chunk plus the statistics the report is built from."""

    offset: int
    time: FloatArray
    mothership: CurveKinematics
    mav_relative: CurveKinematics
    mav: MavKinematics
    frame_motion: FrameMotion
    velocity: ComparisonAccumulator
    acceleration: ComparisonAccumulator
    angular_velocity: ComparisonAccumulator
    position: ComparisonAccumulator
    mothership_derivatives: DerivativeAccumulators
    mav_relative_derivatives: DerivativeAccumulators
    mav_velocity: ComparisonAccumulator
    mav_acceleration: ComparisonAccumulator
    identities: dict[str, ComparisonAccumulator]
    orthonormality: OrthonormalityAccumulator
    usable_samples: int
    runs: list[degeneracy.Run] = field(default_factory=list)
    unsmooth_samples: int = 0
    """Samples left out of a stencil check: not smooth within t +- 2h."""

    def result(self, report: ConsistencyReport) -> AnalysisResult:
        """This chunk's series with the given report."""
        return AnalysisResult(
            time=self.time,
            mothership=self.mothership,
            mav_relative=self.mav_relative,
            mav=self.mav,
            frame_motion=self.frame_motion,
            consistency=report,
        )


def analyze_chunk(
    mothership: Trajectory,
    mav: Trajectory,
    t: FloatArray,
    dt: FloatArray | None = None,
    *,
    offset: int = 0,
    checks: bool = True,
) -> ChunkOutput:
    """Every series of math.md on the times ``t`` (shape (N,)).

    ``dt`` is the local grid step at each sample (:func:`core.degeneracy.local_step`
    of the whole grid; None: ``t`` is the whole grid); ``offset`` is the index
    of ``t[0]`` in the whole grid (for the reported runs).  ``checks=False``
    leaves out the report's stencil checks and identities (they evaluate the
    trajectories at other times): for callers that want the series only.
    """
    if dt is None:
        dt = degeneracy.local_step(t)
    ms, ms_finite = _evaluate(mothership, t, MOTHERSHIP_ORDER)
    rb, rb_finite = _evaluate(mav, t, MAV_ORDER)

    ms_norms = [vec.norm(x) for x in ms[1:]]  # |R'| .. |R''''|
    rb_norms = [vec.norm(x) for x in rb[1:]]
    # Scale before squaring only where some magnitude is extreme (math.md section 7).
    ms_scaled = not vec.in_safe_range(*ms_norms)
    rb_scaled = not vec.in_safe_range(*rb_norms)
    ms_state = frenet_state(ms[1], ms[2], ms[3], scale=ms_scaled)
    rb_state = frenet_state(rb[1], rb[2], rb[3], scale=rb_scaled)
    ms_moving, ms_frame = _classify(ms_norms, ms_finite, dt, ms_state)
    rb_moving, rb_curved = _classify(rb_norms, rb_finite, dt, rb_state)
    usable = ms_frame & rb_finite  # where the MAV's GS kinematics are defined

    # Rotating-frame approach (math.md section 4) on a copy of R's derivatives in
    # which samples without a frame are replaced by a regular one (masked below).
    if ms_frame.all():  # the usual case: nothing to replace, the state is the frame's
        ms_regular, frame = ms, ms_state
    else:
        ms_regular = substitute_benign(ms, ~ms_frame)
        frame = frenet_state(ms_regular[1], ms_regular[2], ms_regular[3], scale=ms_scaled)
    frame_q = frame.frame_q
    rotation = darboux_rotation(frame, *ms_regular[1:5], scale=ms_scaled)
    transport = transport_kinematics(ms_regular[:3], frame_q, rb[:3], rotation)

    # Direct approach (math.md section 5): jets of T, N, B and of r = R + Q rbar.
    frame_jets = frame_jet(ms_regular, order=2, scale=ms_scaled)
    direct = direct_kinematics(ms_regular, rb[:3], frame_jets)

    # Euler angles (math.md section 6) from the exact G and G' of the frame's jet.
    q_jet = frame_jets.derivatives_q()
    angles = euler_angles_313(np.swapaxes(q_jet[0], -1, -2), np.swapaxes(q_jet[1], -1, -2))
    regular_angles = ms_frame & (angles.sin_theta > degeneracy.EULER_SINE_TOL)
    omega_euler_frenet = body_rates_313(angles)
    omega_euler_gs = frenet_to_gs(q_jet[0], omega_euler_frenet)

    transport_motion, _ = _motion(transport.velocity_gs, transport.acceleration_gs, usable, dt)
    direct_motion, mav_moving = _motion(direct.velocity_gs, direct.acceleration_gs, usable, dt)

    mothership_kinematics = _curve(ms, ms_finite, ms_moving, ms_frame, ms_state)
    mav_relative_kinematics = _curve(rb, rb_finite, rb_moving, rb_curved, rb_state)
    mav_kinematics = MavKinematics(
        position_gs=masked(transport.position_gs, usable),
        relative_position_gs=masked(transport.relative_position_gs, usable),
        velocity_transport_gs=masked(transport.velocity_gs, usable),
        velocity_direct_gs=masked(direct.velocity_gs, usable),
        acceleration_transport_gs=masked(transport.acceleration_gs, usable),
        acceleration_direct_gs=masked(direct.acceleration_gs, usable),
        intrinsic_transport=transport_motion,
        intrinsic_direct=direct_motion,
    )
    frame_motion = FrameMotion(
        rotation_g=masked(np.swapaxes(frame_q, -1, -2), ms_frame),
        angular_velocity_darboux_gs=masked(rotation.omega_gs, ms_frame),
        angular_velocity_euler_gs=masked(omega_euler_gs, regular_angles),
        angular_velocity_frenet=masked(rotation.omega_frenet, ms_frame),
        angular_acceleration_gs=masked(rotation.alpha_gs, ms_frame),
        euler_phi=masked(angles.phi, regular_angles),
        euler_theta=masked(angles.theta, ms_frame),
        euler_psi=masked(angles.psi, regular_angles),
        euler_phi_rate=masked(angles.phi_rate, regular_angles),
        euler_theta_rate=masked(angles.theta_rate, regular_angles),
        euler_psi_rate=masked(angles.psi_rate, regular_angles),
        angular_velocity_euler_frenet=masked(omega_euler_frenet, regular_angles),
    )

    # The consistency report's statistics (math.md section 11).
    velocity = ComparisonAccumulator()
    velocity.add(t, transport.velocity_gs, direct.velocity_gs, usable)
    acceleration = ComparisonAccumulator()
    acceleration.add(t, transport.acceleration_gs, direct.acceleration_gs, usable)
    angular = ComparisonAccumulator()
    angular.add(t, omega_euler_gs, rotation.omega_gs, regular_angles)
    position = ComparisonAccumulator()
    position.add(t, np.ma.getdata(mav_kinematics.position_gs), direct.position_gs, usable)
    orthonormality = OrthonormalityAccumulator()
    orthonormality.add(frame_q, ms_frame)

    if checks:
        # The checks that evaluate the trajectories again, and the identities, run on
        # every sample of a chunk of up to CHECK_SAMPLES and on an evenly strided
        # subset of a longer one: their cost stays a small fraction of the analysis.
        every = slice(0, None, max(1, -(-t.size // CHECK_SAMPLES)))
        ts, dts = t[every], dt[every]
        ms_derivatives, ms_scale = _derivative_check(
            mothership, ts, ms[:, every], ms_finite[every], dts
        )
        rb_derivatives, rb_scale = _derivative_check(mav, ts, rb[:, every], rb_finite[every], dts)
        rotation_rate = frame.speed[every] * np.hypot(frame.curvature[every], frame.torsion[every])
        with np.errstate(divide="ignore"):
            rotation_scale = 1.0 / rotation_rate
        r_scale = stencils.with_fallback(
            np.minimum(np.minimum(ms_scale, rb_scale), rotation_scale), dts
        )
        motion = stencils.motion_reference(
            mothership,
            mav,
            ts,
            stencils.position_from_inputs(ms_regular[:3, every], rb[0, every]),
            r_scale,
        )
        motion_valid = usable[every] & motion.valid
        mav_velocity = ComparisonAccumulator()
        mav_velocity.add(
            ts, direct.velocity_gs[every], motion.velocity, motion_valid, motion.velocity_bound
        )
        mav_acceleration = ComparisonAccumulator()
        mav_acceleration.add(
            ts,
            direct.acceleration_gs[every],
            motion.acceleration,
            motion_valid,
            motion.acceleration_bound,
        )
        rb_regular = substitute_benign(rb[:, every], ~rb_curved[every])
        checks_done = _identities(
            ts,
            every,
            mothership_kinematics,
            mav_relative_kinematics,
            mav_kinematics,
            frame_motion,
            q_jet[1][every],
            frame_jet(rb_regular, order=1, scale=rb_scaled).derivatives_q()[1],
        )
        unsmooth = (
            ms_derivatives.unsmooth
            + rb_derivatives.unsmooth
            + (0 if motion.rough is None else int((usable[every] & motion.rough).sum()))
        )
    else:  # the series alone (e.g. the uncertainty bands' perturbed runs)
        ms_derivatives = DerivativeAccumulators("none", [])
        rb_derivatives = DerivativeAccumulators("none", [])
        mav_velocity, mav_acceleration = ComparisonAccumulator(), ComparisonAccumulator()
        checks_done = {}
        unsmooth = 0

    runs = (
        _runs_of_curve("mothership", ms_finite, ms_moving, ms_frame, offset)
        + _runs_of_curve("mav_relative", rb_finite, rb_moving, rb_curved, offset)
        + degeneracy.runs(usable & ~mav_moving, "zero_speed", "mav", offset)
        + degeneracy.runs(ms_frame & ~regular_angles, "euler_singularity", "mothership", offset)
        + degeneracy.runs(_outside(mothership, t), "extrapolated", "mothership", offset)
        + degeneracy.runs(_outside(mav, t), "extrapolated", "mav_relative", offset)
    )

    return ChunkOutput(
        offset=offset,
        time=t,
        mothership=mothership_kinematics,
        mav_relative=mav_relative_kinematics,
        mav=mav_kinematics,
        frame_motion=frame_motion,
        velocity=velocity,
        acceleration=acceleration,
        angular_velocity=angular,
        position=position,
        mothership_derivatives=ms_derivatives,
        mav_relative_derivatives=rb_derivatives,
        mav_velocity=mav_velocity,
        mav_acceleration=mav_acceleration,
        identities=checks_done,
        orthonormality=orthonormality,
        usable_samples=int(usable.sum()),
        runs=runs,
        unsmooth_samples=unsmooth,
    )
