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

from collections.abc import Callable
from dataclasses import replace
from typing import Protocol

import numpy as np

from unsteady_frames.core import jets, stencils, thresholds, vec
from unsteady_frames.core.frames.attitude import AttitudeFrame
from unsteady_frames.core.frames.attitude_fit import (
    ATTITUDE_ORDER,
    AttitudeFitChoice,
    SmoothAttitude,
)
from unsteady_frames.core.frames.bishop import BishopFrame, bishop_frame
from unsteady_frames.core.frames.flight_path import (
    flight_path_derivatives,
    flight_path_frame,
    flight_path_orientation,
    level_stand_in,
    unit_up,
)
from unsteady_frames.core.frames.kinds import AttitudeSpec, BishopSpec, FlightPathSpec, FrameSpec
from unsteady_frames.core.frames.quaternion_motion import quaternion_motion
from unsteady_frames.core.frames.report import AttitudeReport, AttitudeSmoothing, FrameReport
from unsteady_frames.core.frames.solution import FrameSolution
from unsteady_frames.core.kinematics.direct_dense import frame_derivatives
from unsteady_frames.core.kinematics.direct_reference import FrameJet
from unsteady_frames.core.kinematics.frenet_reference import CurveState
from unsteady_frames.core.moving_frame import FrameOutput, frenet
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.time_range import outside
from unsteady_frames.core.trajectory import FloatArray, Trajectory

_EXACT = (
    "transport theorem (the frame's closed-form omega and alpha) against direct "
    "differentiation of r = R + Q rbar by jets of the frame's closed form: both exact, "
    "compared at the exact tolerance"
)
_SMOOTHED = (
    "transport theorem (omega and alpha from q' and q'' of the smoothed attitude) against "
    "direct differentiation of r = R + Q rbar with Q' and Q'' by the product rule on the same "
    "smoothed quaternion: both exact for the fitted curve, compared at the exact tolerance"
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


def _from_solution(
    solution: FrameSolution,
    jet: FrameJet,
    mothership: FloatArray,
    kind: str,
    orientation: Callable[[FloatArray, FloatArray], FloatArray],
) -> FrameOutput:
    """Return ``solution`` as a :class:`FrameOutput` with the direct path's ``jet``.

    ``mothership`` (5, N, 3): R and its derivatives as the later steps use them.
    The other fields keep their defaults (exact jets, no reasons): the caller
    sets them with :func:`dataclasses.replace`.
    """
    return FrameOutput(
        q=solution.frame_q,
        jet=jet,
        omega_gs=solution.omega_gs,
        alpha_gs=solution.alpha_gs,
        omega_frame=solution.omega_frame,
        rotation_rate=vec.norm(solution.omega_gs),
        valid=solution.valid,
        mothership=mothership,
        kind=kind,
        orientation=orientation,
    )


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
        regular = level_stand_in(d, solution.valid, self.up)
        q = flight_path_derivatives(regular, 2, up=self.up)
        vertical = dict(solution.reasons).get("vertical_track", np.zeros(t.shape, dtype=bool))
        up = self.up
        output = _from_solution(
            solution,
            _jet(q[0], q[1], q[2]),
            regular,
            "flight_path",
            lambda times, ms: flight_path_orientation(ms[1], up),
        )
        return replace(output, reasons=(("vertical_track", vertical),))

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
        output = _from_solution(
            solution,
            _jet(solution.frame_q, found.first, found.second),
            d,
            "bishop",
            lambda times, ms: frame.orientation(times, ms[1]),
        )
        bounds = (found.first_bound, found.second_bound)
        return replace(output, direct_method="central_stencil", rate_bounds=bounds)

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


INTERPOLATED_BANDS = (
    "null: the attitude is interpolated exactly (RotationSpline), so its noise is not "
    "modelled; the frame's series and those built on it have no band (fit method smooth "
    "gives them one)"
)
SMOOTHED_BANDS = "from the covariance of the quaternion components' penalised splines"


class AttitudeStep:
    """Measured attitude: a rotation spline; direct path by one-sided stencils in its pieces."""

    def __init__(self, attitude: AttitudeFrame, choice: AttitudeFitChoice) -> None:
        self.attitude = attitude
        self.choice = choice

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
        return _attitude_output(
            mothership,
            solution,
            (found.first, found.second),
            attitude.outside(t),
            attitude.orientation,
            attitude.knots,
            rate_bounds=(found.first_bound, found.second_bound),
        )

    def report(self) -> FrameReport | None:
        """Describe the attitude frame and its spline's fit."""
        fit = self.attitude.fit
        error = fit.interpolation_error
        return FrameReport(
            "attitude",
            "one_sided_stencil",
            _STENCIL.format(how="one-sided", what="attitude spline, inside one interval"),
            attitude=_attitude_report(
                self.attitude,
                self.choice,
                (fit.max_residual, fit.rms_residual),
                error if np.isfinite(error) else None,
            ),
        )


class SmoothAttitudeStep:
    """Measured attitude smoothed (:mod:`core.frames.attitude_fit`); direct path by exact jets.

    The transport theorem takes omega and alpha from q' and q'' of the
    normalised fit, the direct path Q' and Q'' from the same derivatives by
    the product rule (:mod:`core.frames.quaternion_motion`): both exact for
    the fitted curve, compared at the exact tolerance.

    ``source`` gives the four components' derivatives p, p', p'' (3, N, 4)
    on a chunk: the smoother itself, or (for the bands) a shifted copy
    (:meth:`with_derivatives`).
    """

    def __init__(
        self,
        attitude: AttitudeFrame,
        choice: AttitudeFitChoice,
        smoothed: SmoothAttitude,
        source: Trajectory | SmoothAttitude | None = None,
    ) -> None:
        self.attitude = attitude
        self.choice = choice
        self.smoothed = smoothed
        self._source = smoothed if source is None else source

    def with_derivatives(self, source: Trajectory) -> SmoothAttitudeStep:
        """Return this step taking p, p', p'' from ``source`` (its ``derivatives(t, 2)``)."""
        return SmoothAttitudeStep(self.attitude, self.choice, self.smoothed, source)

    def __call__(self, mothership: CurveState, t: FloatArray) -> FrameOutput:
        """Return the smoothed attitude frame on the chunk (defined wherever R is finite)."""
        smoothed = self.smoothed
        motion = quaternion_motion(self._source.derivatives(t, ATTITUDE_ORDER))
        solution = FrameSolution(
            motion.frame_q, motion.omega_gs, motion.alpha_gs, mothership.finite, ()
        )
        return _attitude_output(
            mothership,
            solution,
            (motion.frame_rate, motion.frame_acceleration),
            outside(smoothed.time_range, t),
            smoothed.orientation,
            smoothed.knots,
        )

    def report(self) -> FrameReport | None:
        """Describe the smoothed attitude: its residuals, noise and smoothing."""
        attitude, smoothed = self.attitude, self.smoothed
        residual = (smoothed.rotation(attitude.times) * attitude.rotations.inv()).magnitude()
        angles = (float(residual.max()), float(np.sqrt(np.mean(residual**2))))
        return FrameReport(
            "attitude",
            "jets",
            _SMOOTHED,
            attitude=_attitude_report(attitude, self.choice, angles, None),
        )


def _attitude_output(
    mothership: CurveState,
    solution: FrameSolution,
    rates: tuple[FloatArray, FloatArray],
    extrapolated: BoolArray,
    orientation: Callable[[FloatArray], FloatArray],
    knots: FloatArray,
    rate_bounds: tuple[FloatArray, FloatArray] | None = None,
) -> FrameOutput:
    """Return an attitude frame's output: Q, omega, alpha and Q', Q'' (``rates``) on a chunk.

    Defined wherever R is finite; ``rate_bounds`` None means Q', Q'' are exact (jets).
    """
    output = _from_solution(
        solution,
        _jet(solution.frame_q, *rates),
        mothership.derivatives,
        "attitude",
        lambda times, ms: orientation(times),
    )
    return replace(
        output,
        valid=mothership.finite.copy(),
        direct_method="jets" if rate_bounds is None else "one_sided_stencil",
        rate_bounds=rate_bounds,
        reasons=(("attitude_extrapolated", extrapolated),),
        knots=knots,
    )


def _attitude_report(
    attitude: AttitudeFrame,
    choice: AttitudeFitChoice,
    residual: tuple[float, float],
    interpolation_error: float | None,
) -> AttitudeReport:
    """Return the consistency report's attitude part: residual angles (max, rms), fit, noise."""
    noise = choice.noise.per_axis
    smoothing = None
    if choice.smoothed is not None:
        smoothing = tuple(
            AttitudeSmoothing(name, fit.penalty, fit.effective_parameters, fit.sigma)
            for name, fit in zip("xyzw", choice.smoothed.fits, strict=True)
        )
    return AttitudeReport(
        samples=int(attitude.times.size),
        time_range=attitude.time_range,
        max_residual_angle=residual[0],
        rms_residual_angle=residual[1],
        interpolation_error=interpolation_error,
        largest_step=attitude.fit.largest_step,
        fit_method=choice.method,
        requested_fit=choice.requested,
        noise=noise if all(np.isfinite(noise)) else None,
        noise_above_rounding=choice.noise.above_rounding,
        bands=INTERPOLATED_BANDS if choice.smoothed is None else SMOOTHED_BANDS,
        smoothing=smoothing,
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
        choice = spec.choice
        if choice.smoothed is None:
            return AttitudeStep(spec.attitude, choice)
        return SmoothAttitudeStep(spec.attitude, choice, choice.smoothed)
    return FrenetStep()
