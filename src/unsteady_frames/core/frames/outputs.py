"""The frame kinds as the pipeline's frame step (:data:`core.moving_frame.FrameKind`).

:func:`frame_step` builds, once per grid, a callable ``(CurveState, t) ->
FrameOutput`` for a :data:`~unsteady_frames.core.frames.kinds.FrameSpec`, and the
:class:`~unsteady_frames.core.frames.report.FrameReport` the consistency report carries.
Each output's ``jet`` is the direct approach's view of the frame, made
without omega or alpha: jets of the closed form (Frenet, flight path) or
stencils on the dense representation (Bishop, attitude), then with
``rate_bounds``.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from unsteady_frames.core import jets, stencils, thresholds, vec
from unsteady_frames.core.frames.attitude import AttitudeFrame
from unsteady_frames.core.frames.bishop import BishopFrame, bishop_frame
from unsteady_frames.core.frames.flight_path import (
    flight_path_derivatives,
    flight_path_frame,
    flight_path_orientation,
    unit_up,
)
from unsteady_frames.core.frames.kinds import (
    AttitudeSpec,
    BishopSpec,
    FlightPathMovingFrame,
    FlightPathSpec,
    FrameSpec,
)
from unsteady_frames.core.frames.report import AttitudeReport, FrameReport
from unsteady_frames.core.kinematics.direct_dense import frame_derivatives
from unsteady_frames.core.kinematics.direct_reference import FrameJet
from unsteady_frames.core.kinematics.frenet_reference import CurveState
from unsteady_frames.core.moving_frame import FrameOutput, frenet
from unsteady_frames.core.trajectory import FloatArray, Trajectory

_EXACT = (
    "transport theorem (the frame's closed-form omega and alpha) against direct "
    "differentiation of r = R + Q rbar by jets of the frame's closed form: both exact, "
    "compared at the exact tolerance"
)
_STENCIL = (
    "transport theorem (the frame's omega and alpha) against direct differentiation of "
    "r = R + Q rbar with Q' and Q'' by 5-point {how} stencils on the frame's {what}: "
    "tolerances add 10 times the stencils' error bounds"
)


class FrameStep(Protocol):
    """A frame kind ready for every chunk of one grid."""

    def __call__(self, mothership: CurveState, t: FloatArray) -> FrameOutput:
        """Return the frame at the chunk's times ``t`` (N,) from R's :class:`CurveState`."""
        ...

    def report(self) -> FrameReport | None:
        """Describe the frame for the consistency report (None for Frenet)."""
        ...


def _jet(q: FloatArray, first: FloatArray, second: FloatArray) -> FrameJet:
    """FrameJet (Taylor coefficients of each column) from Q, Q', Q'' (each (N, 3, 3))."""
    stacked = jets.from_derivatives(np.stack([q, first, second]))
    return FrameJet(stacked[..., 0], stacked[..., 1], stacked[..., 2])


def _time_scale(mothership: CurveState, omega: FloatArray, t: FloatArray) -> FloatArray:
    """Return the frame's time scale per sample: the smaller of R's own and 1 / |omega| (T)."""
    with np.errstate(divide="ignore"):
        rotation = 1.0 / vec.norm(omega)
    own = stencils.time_scale(mothership.derivatives)
    return stencils.with_fallback(np.minimum(own, rotation), thresholds.local_step(t))


class FrenetStep:
    """Frenet: the pipeline's own step, unchanged."""

    def __call__(self, mothership: CurveState, t: FloatArray) -> FrameOutput:
        """Return :func:`unsteady_frames.core.moving_frame.frenet`."""
        return frenet(mothership)

    def report(self) -> FrameReport | None:
        """Return None: Frenet is the report's default."""
        return None


class FlightPathStep:
    """Flight path: closed form, direct path by jets of e1, e2, e3."""

    def __init__(self, up: FloatArray | None) -> None:
        self.up = unit_up(up)
        self._stand_in = FlightPathMovingFrame(self.up)

    def __call__(self, mothership: CurveState, t: FloatArray) -> FrameOutput:
        """Return the flight-path frame on the chunk."""
        d = mothership.derivatives
        solution = flight_path_frame(
            d,
            thresholds.local_step(t),
            up=self.up,
            finite=mothership.finite,
            moving=mothership.moving,
        )
        regular = self._stand_in.stand_in(d, solution.valid)
        q = flight_path_derivatives(regular, 2, up=self.up)
        vertical = dict(solution.reasons).get("vertical_track", np.zeros(t.shape, dtype=bool))
        up = self.up
        return FrameOutput(
            q=solution.frame_q,
            jet=_jet(q[0], q[1], q[2]),
            omega_gs=solution.omega_gs,
            alpha_gs=solution.alpha_gs,
            omega_frame=solution.omega_frame,
            rotation_rate=vec.norm(solution.omega_gs),
            valid=solution.valid,
            mothership=regular,
            kind="flight_path",
            reasons=(("vertical_track", vertical),),
            orientation=lambda times, ms: flight_path_orientation(ms[1], up),
        )

    def report(self) -> FrameReport | None:
        """Describe the flight-path frame."""
        x, y, z = (float(c) for c in self.up)
        return FrameReport("flight_path", "jets", _EXACT, up=(x, y, z))


class BishopStep:
    """Bishop: integrated once from the grid's start; direct path by central stencils."""

    def __init__(self, frame: BishopFrame) -> None:
        self.frame = frame

    def __call__(self, mothership: CurveState, t: FloatArray) -> FrameOutput:
        """Return the Bishop frame on the chunk."""
        d = mothership.derivatives
        frame = self.frame
        solution = frame.frame(
            t, d, thresholds.local_step(t), finite=mothership.finite, moving=mothership.moving
        )
        found = frame_derivatives(
            frame.orientation,
            t,
            _time_scale(mothership, solution.omega_gs, t),
            drift_rate=frame.drift_rate,
            omega_norm=vec.norm(solution.omega_gs),
        )
        return FrameOutput(
            q=solution.frame_q,
            jet=_jet(solution.frame_q, found.first, found.second),
            omega_gs=solution.omega_gs,
            alpha_gs=solution.alpha_gs,
            omega_frame=solution.omega_frame,
            rotation_rate=vec.norm(solution.omega_gs),
            valid=solution.valid,
            mothership=d,
            kind="bishop",
            direct_method="central_stencil",
            rate_bounds=(found.first_bound, found.second_bound),
            orientation=lambda times, ms: frame.orientation(times, ms[1]),
        )

    def report(self) -> FrameReport | None:
        """Describe the Bishop frame: its start and the integration's error bound."""
        frame = self.frame
        x, y, z = (float(c) for c in frame.initial_normal_gs)
        return FrameReport(
            "bishop",
            "central_stencil",
            _STENCIL.format(how="central", what="integrated dense output"),
            start=frame.start,
            initial_normal=(x, y, z),
            normal_source=frame.normal_source,
            integration_error=frame.integration_error,
            integration_steps=frame.steps,
        )


class AttitudeStep:
    """Measured attitude: a rotation spline; direct path by one-sided stencils in its pieces."""

    def __init__(self, attitude: AttitudeFrame) -> None:
        self.attitude = attitude

    def __call__(self, mothership: CurveState, t: FloatArray) -> FrameOutput:
        """Return the attitude frame on the chunk (defined wherever R is finite)."""
        attitude = self.attitude
        solution = attitude.frame(t)
        found = frame_derivatives(
            attitude.orientation,
            t,
            _time_scale(mothership, solution.omega_gs, t),
            knots=attitude.knots,
        )
        return FrameOutput(
            q=solution.frame_q,
            jet=_jet(solution.frame_q, found.first, found.second),
            omega_gs=solution.omega_gs,
            alpha_gs=solution.alpha_gs,
            omega_frame=solution.omega_frame,
            rotation_rate=vec.norm(solution.omega_gs),
            valid=mothership.finite.copy(),
            mothership=mothership.derivatives,
            kind="attitude",
            direct_method="one_sided_stencil",
            rate_bounds=(found.first_bound, found.second_bound),
            reasons=(("attitude_extrapolated", attitude.outside(t)),),
            orientation=lambda times, ms: attitude.orientation(times),
            knots=attitude.knots,
        )

    def report(self) -> FrameReport | None:
        """Describe the attitude frame and its spline's fit."""
        fit = self.attitude.fit
        error = fit.interpolation_error
        return FrameReport(
            "attitude",
            "one_sided_stencil",
            _STENCIL.format(how="one-sided", what="attitude spline, inside one interval"),
            attitude=AttitudeReport(
                samples=int(self.attitude.times.size),
                time_range=self.attitude.time_range,
                max_residual_angle=fit.max_residual,
                rms_residual_angle=fit.rms_residual,
                interpolation_error=error if np.isfinite(error) else None,
                largest_step=fit.largest_step,
            ),
        )


def frame_step(spec: FrameSpec | None, mothership: Trajectory, t: FloatArray) -> FrameStep:
    """Build the frame step of ``spec`` (None: Frenet) for the validated grid ``t``.

    Raises
    ------
    FrameError
        An up vector or initial normal that cannot be used.
    """
    if isinstance(spec, FlightPathSpec):
        return FlightPathStep(None if spec.up is None else np.asarray(spec.up))
    if isinstance(spec, BishopSpec):
        normal = None if spec.initial_normal is None else np.asarray(spec.initial_normal)
        return BishopStep(bishop_frame(mothership, t, normal))
    if isinstance(spec, AttitudeSpec):
        return AttitudeStep(spec.attitude)
    return FrenetStep()
