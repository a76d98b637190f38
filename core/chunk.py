"""One chunk of the analysis: every series on a slice of the grid.

The two derivative approaches share their inputs here (the derivatives of
R and rbar) and nothing else: :mod:`core.rotating` and :mod:`core.direct`
never call each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from core import degeneracy, vec
from core.consistency import ComparisonAccumulator, OrthonormalityAccumulator
from core.degeneracy import BoolArray
from core.direct import (
    MIN_FINITE_DIFFERENCE_SAMPLES,
    direct_kinematics,
    finite_difference_error_bound,
    finite_difference_velocity,
    frame_jet,
)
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
    finite: BoolArray = np.asarray(np.isfinite(values).all(axis=(0, 2)))
    if not finite.all():
        values = np.where(finite[None, :, None], values, 0.0)
    return values, finite


def _outside(trajectory: Trajectory, t: FloatArray) -> BoolArray:
    if trajectory.time_range is None:
        return np.zeros(t.shape, dtype=bool)
    lo, hi = trajectory.time_range
    slack = 1e-9 * max(hi - lo, abs(lo), abs(hi), 1e-300)
    return (t < lo - slack) | (t > hi + slack)


@dataclass(frozen=True)
class CurveScale:
    """Typical (RMS) speed and acceleration of a curve over the grid."""

    speed: float
    acceleration: float

    @classmethod
    def of(cls, d: FloatArray, finite: BoolArray) -> CurveScale:
        """Scale of a curve from its derivatives (>= 3, N, 3) at the finite samples."""
        return cls(
            degeneracy.typical_magnitude(d[1], finite),
            degeneracy.typical_magnitude(d[2], finite),
        )


@dataclass(frozen=True)
class Scales:
    """Typical magnitudes over the grid, for the scale-aware degeneracy tests.

    ``mav`` is the typical speed of the MAV's GS motion r(t).
    """

    mothership: CurveScale
    mav_relative: CurveScale
    mav: float

    @classmethod
    def from_samples(cls, mothership: Trajectory, mav: Trajectory, t: FloatArray) -> Scales:
        """Scales from a sub-sample ``t`` (shape (M,)) of the grid."""
        ms, ms_finite = _evaluate(mothership, t, MOTHERSHIP_ORDER)
        rb, rb_finite = _evaluate(mav, t, 2)
        ms_scale = CurveScale.of(ms, ms_finite)
        _, frame_ok = _classify(ms, ms_finite, ms_scale)
        usable = frame_ok & rb_finite
        mav_scale = 0.0
        if usable.any():
            direct = direct_kinematics(substitute_benign(ms, ~frame_ok), rb)
            mav_scale = degeneracy.typical_magnitude(direct.velocity_gs, usable)
        return cls(ms_scale, CurveScale.of(rb, rb_finite), mav_scale)


def _classify(d: FloatArray, finite: BoolArray, scale: CurveScale) -> tuple[BoolArray, BoolArray]:
    """(moving, curved): where T is defined, and where N and B are too."""
    moving = finite & ~degeneracy.zero_speed(vec.norm(d[1]), scale.speed)
    curved = moving & ~degeneracy.collinear(d[1], d[2], scale.acceleration)
    return moving, curved


def _curve(
    d: FloatArray,
    finite: BoolArray,
    moving: BoolArray,
    curved: BoolArray,
    state: FrenetState | None = None,
) -> CurveKinematics:
    """Masked intrinsic kinematics of a curve from its derivatives (4, N, 3).

    ``state`` is ``frenet_state(d[1], d[2], d[3], moving, curved)`` when the
    caller has it already.
    """
    if state is None:
        state = frenet_state(d[1], d[2], d[3], moving, curved)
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
    velocity: FloatArray, acceleration: FloatArray, valid: BoolArray, scale: float
) -> tuple[MotionKinematics, BoolArray]:
    """Speed, a_T, a_N of (v, a), each shape (N,), and where the speed is nonzero."""
    speed = vec.norm(velocity)
    moving = valid & ~degeneracy.zero_speed(speed, scale)
    safe_speed = np.where(moving, speed, 1.0)
    a_t = vec.dot(velocity, acceleration) / safe_speed
    a_n = vec.norm(vec.cross(velocity, acceleration)) / safe_speed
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


def _finite_difference_valid(valid: BoolArray) -> BoolArray:
    """Samples whose finite-difference stencil (neighbours, or 3 at an end) is all valid."""
    ok = valid.copy()
    ok[1:-1] &= valid[:-2] & valid[2:]
    ok[0] &= valid[1] & valid[2]
    ok[-1] &= valid[-2] & valid[-3]
    return ok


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
    finite_difference: ComparisonAccumulator
    orthonormality: OrthonormalityAccumulator
    usable_samples: int
    runs: list[degeneracy.Run] = field(default_factory=list)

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
    scales: Scales | None,
    *,
    offset: int = 0,
) -> ChunkOutput:
    """Every series of math.md on the times ``t`` (shape (N,)).

    ``scales`` are the grid's typical speeds (None: ``t`` is the whole grid,
    take them from it); ``offset`` is the index of ``t[0]`` in the whole grid
    (for the reported runs).
    """
    ms, ms_finite = _evaluate(mothership, t, MOTHERSHIP_ORDER)
    rb, rb_finite = _evaluate(mav, t, MAV_ORDER)
    if scales is None:  # the chunk is the whole grid: its own typical magnitudes
        ms_scale, rb_scale = CurveScale.of(ms, ms_finite), CurveScale.of(rb, rb_finite)
    else:
        ms_scale, rb_scale = scales.mothership, scales.mav_relative

    ms_moving, ms_frame = _classify(ms, ms_finite, ms_scale)
    rb_moving, rb_curved = _classify(rb, rb_finite, rb_scale)
    usable = ms_frame & rb_finite  # where the MAV's GS kinematics are defined

    # Rotating-frame approach (math.md section 4) on a copy of R's derivatives in
    # which samples without a frame are replaced by a regular one (masked below).
    ms_state = frenet_state(ms[1], ms[2], ms[3], ms_moving, ms_frame)
    if ms_frame.all():  # the usual case: nothing to replace, the state is the frame's
        ms_regular, frame = ms, ms_state
    else:
        ms_regular = substitute_benign(ms, ~ms_frame)
        everywhere = np.ones(t.shape, dtype=bool)
        frame = frenet_state(ms_regular[1], ms_regular[2], ms_regular[3], everywhere, everywhere)
    frame_q = frame.frame_q
    rotation = darboux_rotation(frame, *ms_regular[1:5])
    transport = transport_kinematics(ms_regular[:3], frame_q, rb[:3], rotation)

    # Direct approach (math.md section 5): jets of T, N, B and of r = R + Q rbar.
    frame_jets = frame_jet(ms_regular, order=2)
    direct = direct_kinematics(ms_regular, rb[:3], frame_jets)

    # Euler angles (math.md section 6) from the exact G and G' of the frame's jet.
    q_jet = frame_jets.derivatives_q()
    angles = euler_angles_313(np.swapaxes(q_jet[0], -1, -2), np.swapaxes(q_jet[1], -1, -2))
    regular_angles = ms_frame & (angles.sin_theta > degeneracy.EULER_SINE_TOL)
    omega_euler_frenet = body_rates_313(angles)
    omega_euler_gs = frenet_to_gs(q_jet[0], omega_euler_frenet)

    mav_scale = (
        degeneracy.typical_magnitude(direct.velocity_gs, usable) if scales is None else scales.mav
    )
    transport_motion, _ = _motion(
        transport.velocity_gs, transport.acceleration_gs, usable, mav_scale
    )
    direct_motion, mav_moving = _motion(
        direct.velocity_gs, direct.acceleration_gs, usable, mav_scale
    )

    velocity = ComparisonAccumulator()
    velocity.add(t, transport.velocity_gs, direct.velocity_gs, usable)
    acceleration = ComparisonAccumulator()
    acceleration.add(t, transport.acceleration_gs, direct.acceleration_gs, usable)
    angular = ComparisonAccumulator()
    angular.add(t, omega_euler_gs, rotation.omega_gs, regular_angles)
    orthonormality = OrthonormalityAccumulator()
    orthonormality.add(frame_q, ms_frame)
    finite_difference = ComparisonAccumulator()
    if t.size >= MIN_FINITE_DIFFERENCE_SAMPLES:
        fd_valid = _finite_difference_valid(usable)
        finite_difference.add(
            t,
            finite_difference_velocity(t, transport.position_gs),
            direct.velocity_gs,
            fd_valid,
            bound=finite_difference_error_bound(t, direct.acceleration_gs),
        )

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
        mothership=_curve(ms, ms_finite, ms_moving, ms_frame, ms_state),
        mav_relative=_curve(rb, rb_finite, rb_moving, rb_curved),
        mav=MavKinematics(
            position_gs=masked(transport.position_gs, usable),
            relative_position_gs=masked(transport.relative_position_gs, usable),
            velocity_transport_gs=masked(transport.velocity_gs, usable),
            velocity_direct_gs=masked(direct.velocity_gs, usable),
            acceleration_transport_gs=masked(transport.acceleration_gs, usable),
            acceleration_direct_gs=masked(direct.acceleration_gs, usable),
            intrinsic_transport=transport_motion,
            intrinsic_direct=direct_motion,
        ),
        frame_motion=FrameMotion(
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
        ),
        velocity=velocity,
        acceleration=acceleration,
        angular_velocity=angular,
        finite_difference=finite_difference,
        orthonormality=orthonormality,
        usable_samples=int(usable.sum()),
        runs=runs,
    )
