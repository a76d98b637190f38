"""The analysis of one chunk of the grid, as named steps (math.md sections 1 to 7, 11).

``run_chunk`` is the whole pipeline; each step is a function of plain arrays:

1. :func:`evaluate`  -- the trajectories' derivative stacks (section 1).
2. :func:`classify`  -- the Frenet state of each curve, where it is defined (2, 7).
3. ``frame``         -- the moving frame Q, omega, alpha (2, 4, 10): a
   :data:`unsteady_frames.core.moving_frame.FrameKind`, Frenet by default.
4. :func:`transport` -- r, v, a from the transport theorem (4).
5. :func:`direct`    -- r, v, a by differentiating r = R + Q rbar (5).
6. :func:`euler`     -- 3-1-3 angles, rates and body rates of G (6).
7. :func:`checks`    -- the consistency report's statistics (11).
8. :func:`assemble`  -- every catalogue series and mask of the chunk (catalogue order).

The transport and direct steps share their inputs (the derivative stacks
and the frame) and nothing else: :mod:`unsteady_frames.core.rotating` and
:mod:`unsteady_frames.core.direct`
never call each other.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from unsteady_frames.core import (
    degeneracy,
    identities,
    kernels,
    stencils,
    thresholds,
    time_range,
    vec,
)
from unsteady_frames.core.catalogue import MaskName
from unsteady_frames.core.consistency import ComparisonAccumulator, OrthonormalityAccumulator
from unsteady_frames.core.direct import DirectKinematics, direct_kinematics, frame_jet
from unsteady_frames.core.euler import EulerAngles313, body_rates_313, euler_angles_313
from unsteady_frames.core.frenet import frenet_state, substitute_benign
from unsteady_frames.core.moving_frame import CurveState, FrameKind, FrameOutput, frenet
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
    Reason,
)
from unsteady_frames.core.rotating import (
    FrameRotation,
    TransportKinematics,
    frenet_to_gs,
    transport_kinematics,
)
from unsteady_frames.core.rounding import frenet_rate_bounds
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray, Trajectory


class Classified(Protocol):
    """What the checks read of a classified curve (:class:`core.moving_frame.CurveState`)."""

    @property
    def derivatives(self) -> FloatArray:
        """X, X', ..., X^(K), shape (K + 1, N, 3)."""
        ...

    @property
    def finite(self) -> BoolArray:
        """Where every derivative is finite, shape (N,)."""
        ...

    @property
    def moving(self) -> BoolArray:
        """Where T is defined, shape (N,)."""
        ...

    @property
    def curved(self) -> BoolArray:
        """Where N and B are defined too, shape (N,)."""
        ...

    @property
    def scaled(self) -> bool:
        """Whether vectors are unit-scaled before squaring."""
        ...


class FrameOnGrid(Protocol):
    """What the checks read of the frame (:class:`core.moving_frame.FrameOutput`)."""

    @property
    def q(self) -> FloatArray:
        """Q = [e1 e2 e3] as columns, shape (N, 3, 3)."""
        ...

    @property
    def omega_gs(self) -> FloatArray:
        """Angular velocity, GS components (rad/T), shape (N, 3)."""
        ...

    @property
    def valid(self) -> BoolArray:
        """Where the frame is defined, shape (N,)."""
        ...

    @property
    def rotation_rate(self) -> FloatArray:
        """|omega| (rad/T), shape (N,)."""
        ...

    @property
    def mothership(self) -> FloatArray:
        """R to R'''' with a regular stand-in where the frame is undefined."""
        ...

    @property
    def kind(self) -> str:
        """The frame kind's name (``frenet``, ``flight_path``, ``bishop``, ``attitude``)."""
        ...

    @property
    def rate_bounds(self) -> tuple[FloatArray, FloatArray] | None:
        """Bounds of the errors of Q' (1/T) and Q'' (1/T^2), each (N,); None when exact."""
        ...

    @property
    def reasons(self) -> tuple[tuple[Reason, BoolArray], ...]:
        """Flags of the frame beyond the mothership's own, each (N,)."""
        ...

    @property
    def orientation(self) -> Callable[[FloatArray, FloatArray], FloatArray] | None:
        """Q (M, 3, 3) at times (M,) given R, R', R'' (3, M, 3); None for Frenet."""
        ...

    @property
    def knots(self) -> FloatArray | None:
        """Times where ``orientation`` is only piecewise smooth; None if smooth."""
        ...


class EulerOnGrid(Protocol):
    """What the checks read of the Euler step (:class:`EulerOutput`)."""

    @property
    def omega_gs(self) -> FloatArray:
        """Angular velocity from the Euler rates, GS components (rad/T), shape (N, 3)."""
        ...

    @property
    def regular(self) -> BoolArray:
        """Where the Euler angles are regular, shape (N,)."""
        ...

    @property
    def frame_rate(self) -> FloatArray:
        """Q', exact, shape (N, 3, 3)."""
        ...


MOTHERSHIP_ORDER = 4
"""Derivatives of R consumed: alpha needs tau', hence R''''."""
MAV_RELATIVE_ORDER = 3
"""Derivatives of rbar consumed: rbar'' for the transport theorem, rbar''' for its torsion."""
MAV_ORDER = MAV_RELATIVE_ORDER
"""Old name of :data:`MAV_RELATIVE_ORDER`."""


def evaluate(trajectory: Trajectory, t: FloatArray, order: int) -> tuple[FloatArray, BoolArray]:
    """Evaluate a trajectory's derivatives, non-finite samples zeroed (math.md section 1).

    Returns
    -------
    values : ndarray, shape (order + 1, N, 3)
        X, X', ..., X^(order) at the times ``t`` (shape (N,), T).
    finite : ndarray of bool, shape (N,)
        Where every derivative is finite.
    """
    with np.errstate(all="ignore"):
        values = np.asarray(trajectory.derivatives(t, order), dtype=np.float64)
    # all(axis=0).all(axis=1): 3x faster than all(axis=(0, 2)) on (K + 1, N, 3)
    finite: BoolArray = np.asarray(np.asarray(np.isfinite(values).all(axis=0)).all(axis=1))
    if not finite.all():
        values = np.where(finite[None, :, None], values, 0.0)
    return values, finite


def classify(derivatives: FloatArray, finite: BoolArray, dt: FloatArray) -> CurveState:
    """Build a curve's Frenet state and where T, and N and B, are defined (sections 2, 7).

    Parameters
    ----------
    derivatives : ndarray, shape (K + 1, N, 3), K >= 3
        X to X^(K) (:func:`evaluate`).
    finite : ndarray of bool, shape (N,)
    dt : ndarray, shape (N,)
        The local grid step (:func:`unsteady_frames.core.thresholds.local_step`, T).
    """
    norms = [vec.norm(x) for x in derivatives[1:]]  # |X'| .. |X^(K)|
    # Scale before squaring only where some magnitude is extreme (math.md section 7).
    scaled = not vec.in_safe_range(*norms)
    state = frenet_state(derivatives[1], derivatives[2], derivatives[3], scale=scaled)
    m1, m2 = state.scales
    speed_change = thresholds.change_over_step(norms[1:2], dt)  # |X''| dt
    moving = finite & ~thresholds.zero_speed(state.speed, speed_change, m1)
    floor = thresholds.ACCELERATION_RTOL * thresholds.change_over_step(norms[2:3], dt) / m2
    curved = moving & ~thresholds.collinear(
        state.scaled_cross_norm, state.scaled_speed, state.scaled_acceleration_norm, floor
    )
    return CurveState(derivatives, finite, moving, curved, state, scaled)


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


@dataclass(frozen=True)
class Motion:
    """Speed (L/T), a_T and a_N (L/T^2) of a motion, each (N,), and where it moves."""

    speed: FloatArray
    tangential_acceleration: FloatArray
    normal_acceleration: FloatArray
    moving: BoolArray


def motion(
    velocity: FloatArray, acceleration: FloatArray, valid: BoolArray, dt: FloatArray
) -> Motion:
    """Compute speed, a_T and a_N of (v, a), each (N, 3), GS (math.md section 2)."""
    speed = vec.norm(velocity)
    magnitude = vec.norm(acceleration)
    moving = valid & ~thresholds.zero_speed(speed, magnitude * dt)
    if float(speed.max(initial=0.0)) * float(magnitude.max(initial=0.0)) < thresholds.PRODUCT_SAFE:
        safe = np.where(moving, speed, 1.0)
        a_t = vec.dot(velocity, acceleration) / safe
        a_n = vec.norm(vec.cross(velocity, acceleration)) / safe
    else:  # products beyond the float range: from the unit-scaled velocity
        unit_velocity, scale = vec.scaled(velocity)
        safe = np.where(moving, speed / scale, 1.0)
        a_t = vec.dot(unit_velocity, acceleration) / safe
        a_n = vec.norm(vec.cross(unit_velocity, acceleration)) / safe
    return Motion(speed, a_t, a_n, moving)


@dataclass(frozen=True)
class DerivativeAccumulators:
    """Per-chunk statistics of one body's derivative checks (orders 1 .. K)."""

    method: str
    orders: list[ComparisonAccumulator]
    unsmooth: int = 0


@dataclass
class ChunkChecks:
    """The consistency report's statistics of one chunk (math.md section 11)."""

    velocity: ComparisonAccumulator
    acceleration: ComparisonAccumulator
    angular_velocity: ComparisonAccumulator
    position: ComparisonAccumulator
    orthonormality: OrthonormalityAccumulator
    mothership_derivatives: DerivativeAccumulators = field(
        default_factory=lambda: DerivativeAccumulators("none", [])
    )
    mav_relative_derivatives: DerivativeAccumulators = field(
        default_factory=lambda: DerivativeAccumulators("none", [])
    )
    mav_velocity: ComparisonAccumulator = field(default_factory=ComparisonAccumulator)
    mav_acceleration: ComparisonAccumulator = field(default_factory=ComparisonAccumulator)
    identities: dict[str, ComparisonAccumulator] = field(default_factory=dict)
    unsmooth_samples: int = 0
    """Samples left out of a stencil check: not smooth within t +- 2h."""


@dataclass(frozen=True)
class ChunkOutput:
    """One chunk's series (written into ``store`` at ``offset``) and statistics."""

    offset: int
    time: FloatArray
    checks: ChunkChecks
    usable_samples: int
    runs: list[degeneracy.Run]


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
    (:func:`unsteady_frames.core.rounding.frenet_rate_bounds`), which matters only near an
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

    :meth:`unsteady_frames.core.result.SeriesStore.write` then zeroes the undefined samples and
    records any defined sample that is not finite.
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


def _is_frenet(frame_kind: FrameKind) -> bool:
    """Tell whether ``frame_kind`` is the Frenet frame, which the kernels compute."""
    from unsteady_frames.core.frames.outputs import (
        FrenetStep,  # unsteady_frames.core.frames builds on this module's peers
    )

    return frame_kind is frenet or type(frame_kind) is FrenetStep


def run_chunk(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    dt: FloatArray,
    store: SeriesStore,
    *,
    offset: int = 0,
    with_checks: bool = True,
    frame_kind: FrameKind = frenet,
) -> ChunkOutput:
    """Run every step on the times ``t`` (shape (N,)) and write the series into ``store``.

    Parameters
    ----------
    mothership, mav_relative : Trajectory
        R(t) (GS components) and rbar(t) (frame components).
    t, dt : ndarray, shape (N,)
        The chunk's times and the whole grid's local steps there (T).
    store : SeriesStore
        The grid's series; this chunk is written at ``offset``.
    with_checks : bool
        False leaves out the stencil checks and the identities (they evaluate
        the trajectories at other times): for callers that want the series only.
    frame_kind : FrameKind
        The moving frame (:data:`unsteady_frames.core.moving_frame.FRAME_KINDS`): Frenet
        (:func:`unsteady_frames.core.moving_frame.frenet` or the analysis's
        :class:`unsteady_frames.core.frames.outputs.FrenetStep`) runs on the compiled kernels
        when numba is the backend, every other kind on numpy.
    """
    if _is_frenet(frame_kind) and kernels.backend() == "numba":
        from unsteady_frames.core.kernels.chunk import run_chunk as run_compiled

        return run_compiled(
            mothership, mav_relative, t, dt, store, offset=offset, with_checks=with_checks
        )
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
    trajectories = (mothership, mav_relative)
    store.write(offset, series, masks)
    if with_checks:
        window = store.window(offset, t.size)
        stencil_checks(found, trajectories, t, dt, ms, rb, frame, differentiated, angles, window)
    runs = flagged_runs(trajectories, t, ms, rb, frame, angles, masks["mav.moving_direct"], offset)
    return ChunkOutput(offset, t, found, int((frame.valid & rb.finite).sum()), runs)
