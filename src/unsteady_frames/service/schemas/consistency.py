"""The consistency report's models (``consistency`` of an analysis), for the OpenAPI document."""

from __future__ import annotations

from typing import Literal

from pydantic import Field
from pydantic.json_schema import SkipJsonSchema

from unsteady_frames.service.schemas.fits import LogOrigin
from unsteady_frames.service.schemas.json_types import ResponseModel


class Comparison(ResponseModel):
    """Agreement of a series with its reference over the samples where both are defined."""

    max_abs: float | None = Field(description="max |x - y| (Euclidean norm per sample).")
    max_rel: float | None = Field(
        description="max |x - y| / max |y|; null when the reference is zero and x is not."
    )
    rms: float | None = Field(description="Root mean square of |x - y|.")
    at_time: float | None = Field(description="Time of the largest |x - y|; null if none.")
    tolerance: float | None = Field(description="Bound on max_rel for the verdict.")
    passed: bool = Field(description="max_rel <= tolerance.")
    samples: int = Field(description="Number of samples compared.")


class Orthonormality(ResponseModel):
    """How far Q = [T N B] is from a rotation over the defined samples."""

    max_deviation: float | None = Field(description="max |Q^T Q - I|, entrywise.")
    det_min: float | None = Field(description="Smallest det Q (must be 1).")
    det_max: float | None = Field(description="Largest det Q (must be 1).")
    tolerance: float | None = Field(description="Bound on the deviation and on |det Q - 1|.")
    passed: bool = Field(description="Both within the tolerance.")


class DegenerateInterval(ResponseModel):
    """A run of consecutive samples where something is undefined, or extrapolated."""

    start: float | None = Field(description="Time of the first affected sample.")
    stop: float | None = Field(description="Time of the last affected sample (inclusive).")
    reason: str = Field(
        description=(
            "zero_speed, zero_curvature, euler_singularity, not_finite, vertical_track (the "
            "flight-path frame's track along its up vector); or extrapolated: the samples lie "
            "outside a fitted body's data time range, so its fit is extrapolated there (the "
            "values are computed, not null); attitude_extrapolated: the same for the measured "
            "attitude's spline."
        )
    )
    body: str = Field(description="mothership, mav_relative or mav.")
    samples: int = Field(description="Number of affected samples.")


class OrderComparison(Comparison):
    """One consumed derivative X^(k) against its reference from X^(k-1)."""

    order: int = Field(description="k: the derivative compared (1 = X').")


class BodyDerivatives(ResponseModel):
    """The derivatives of one body the analysis consumed, against the trajectory itself."""

    method: str = Field(
        description=(
            "How the references were computed: complex_step (Im X^(k-1)(t + ih) / h, h = "
            "1e-20 T: exact to rounding, for expressions without abs/sign/atan2/cbrt and "
            "polynomial fits), central_difference (the 5-point stencil at t +- h, t +- 2h, "
            "h = eps^(1/5) T) or one_sided_difference (5 points inside one spline piece). T "
            "is the sample's own time scale."
        )
    )
    orders: list[OrderComparison] = Field(
        description=(
            "X' .. X'''' (mothership) or X' .. X''' (mav_relative); tolerance 1e-9 plus 10 "
            "times the stencil's error bound relative to the largest reference."
        )
    )


class DerivativeChecks(ResponseModel):
    """Every input derivative the analysis consumed, and the MAV's v and a, checked."""

    mothership: BodyDerivatives = Field(description="R' to R'''' (GS components).")
    mav_relative: BodyDerivatives = Field(description="rbar' to rbar''' (Frenet components).")
    mav_velocity: Comparison = Field(
        description=(
            "Direct v against central differences of r(t +- h), r(t +- 2h) (r composed from "
            "R, R', R'' and rbar there; h = eps^(1/6) T); tolerance 1e-7 plus 10 times the "
            "stencil's error bound."
        )
    )
    mav_acceleration: Comparison = Field(
        description="Direct a against the 5-point second difference of the same r values."
    )


class BodyIdentity(ResponseModel):
    """An identity checked for every body."""

    mothership: Comparison
    mav_relative: Comparison
    mav_transport: Comparison = Field(description="The MAV's GS motion, transport-theorem v, a.")
    mav_direct: Comparison = Field(description="The MAV's GS motion, direct v, a.")


class CurveIdentity(ResponseModel):
    """An identity checked for each curve with a Frenet frame."""

    mothership: Comparison
    mav_relative: Comparison


class Identities(ResponseModel):
    """Returned fields against each other and against independent jets (tolerance 1e-9)."""

    frenet_serret: CurveIdentity = Field(
        description=(
            "T' = s kappa N, N' = -s kappa T + s tau B, B' = -s tau N with the returned s, "
            "kappa, tau, T, N, B and the primes from jets of the frame."
        )
    )
    speed: BodyIdentity = Field(description="Returned speed against |returned velocity|.")
    acceleration_components: BodyIdentity = Field(
        description="hypot(a_T, a_N) against |returned acceleration| (a_T^2 + a_N^2 = |a|^2)."
    )
    relative_position: Comparison = Field(
        description="Returned rho against G^T rbar from the returned G and rbar."
    )
    euler_rotation: Comparison = Field(
        description="R3(psi) R1(theta) R3(phi) from the returned angles against the returned G."
    )
    euler_body_rates: Comparison = Field(
        description=(
            "The 3-1-3 body rates from the returned angles and rates, and the returned "
            "euler_body_rates, against angular_velocity_frenet."
        )
    )


class AttitudeSmoothing(ResponseModel):
    """What GCV chose for one quaternion component's penalised spline."""

    component: Literal["x", "y", "z", "w"] = Field(description="The component (scalar last).")
    penalty: float = Field(description="lambda (time^10: the squared 5th derivative's weight).")
    effective_parameters: float = Field(description="Trace of the smoother's hat matrix.")
    sigma: float = Field(description="The component's residual noise (about half the angle's).")


class AttitudeFit(ResponseModel):
    """How the attitude spline meets its samples (angles in rad)."""

    samples: int = Field(description="Number of attitude samples.")
    time_range: list[float] = Field(
        description="First and last sample time; outside, the spline is extrapolated."
    )
    max_residual_angle: float = Field(
        description=(
            "Largest angle between the spline and a sample at its time (rounding when "
            "interpolated; the noise the smoothing removed when smoothed)."
        )
    )
    rms_residual_angle: float = Field(description="Root mean square of those angles.")
    interpolation_error: float | None = Field(
        description=(
            "Estimated largest angle error between samples (from a spline through every "
            "other sample); null with fewer than 5 samples or when smoothed."
        )
    )
    largest_step: float = Field(
        description="Largest turn between consecutive samples (keep it well below pi)."
    )
    fit_method: Literal["interpolate", "smooth"] = Field(
        description=(
            "`interpolate`: the exact RotationSpline through the samples; `smooth`: penalised "
            "splines of the four quaternion components, smoothing by GCV, then normalised."
        )
    )
    requested_fit: Literal["interpolate", "smooth", "auto"] = Field(
        description="The request's `frame.fit.method` (`auto` when left out)."
    )
    noise: list[float] | None = Field(
        description=(
            "The samples' noise about the body x, y, z axes (rad), from their 8th differences; "
            "null with 8 samples or fewer."
        )
    )
    noise_above_rounding: bool = Field(
        description="That noise dominates the high differences above rounding: `auto` smooths."
    )
    bands: str = Field(
        description="Where the frame's bands in `uncertainty` come from, or why they are null."
    )
    smoothing: list[AttitudeSmoothing] | SkipJsonSchema[None] = Field(
        None, description="Per quaternion component x, y, z, w, when smoothed."
    )
    log: LogOrigin | SkipJsonSchema[None] = Field(
        None,
        description=(
            "The flight log the samples were read from (an uploaded attitude_file log only); "
            "its quaternions are w, x, y, z, body to ground."
        ),
    )


class FrameReport(ResponseModel):
    """The mothership's frame, when the request's `frame` is not Frenet."""

    kind: Literal["flight_path", "bishop", "attitude"] = Field(description="The frame kind.")
    direct_method: Literal["jets", "central_stencil", "one_sided_stencil"] = Field(
        description=(
            "How the direct path differentiated the frame: jets of its closed form or of the "
            "smoothed attitude's quaternion (exact; the comparisons use the exact tolerance) "
            "or 5-point stencils on its dense "
            "representation (the tolerances of velocity, acceleration, angular_velocity and "
            "euler_body_rates add 10 times the stencils' error bounds)."
        )
    )
    comparison: str = Field(description="The same, for a person.")
    start: float | SkipJsonSchema[None] = Field(
        None, description="Bishop: the time the integration starts from."
    )
    initial_normal: list[float] | SkipJsonSchema[None] = Field(
        None, description="Bishop: e2 at start, GS components."
    )
    normal_source: (
        Literal["initial_normal", "frenet_normal", "gs_z", "gs_x"] | SkipJsonSchema[None]
    ) = Field(None, description="Bishop: where e2 at start came from.")
    integration_error: float | SkipJsonSchema[None] = Field(
        None, description="Bishop: bound of the angle (rad) the integration may turn the frame by."
    )
    integration_steps: int | SkipJsonSchema[None] = Field(
        None, description="Bishop: steps of the integrator (DOP853, rtol 1e-12)."
    )
    up: list[float] | SkipJsonSchema[None] = Field(
        None, description="Flight path: the unit up vector, GS components."
    )
    attitude: AttitudeFit | SkipJsonSchema[None] = Field(
        None, description="Attitude: the spline's fit to its samples."
    )


class Consistency(ResponseModel):
    """The evidence that the numbers are right."""

    velocity: Comparison = Field(description="Transport-theorem v against direct v.")
    acceleration: Comparison = Field(description="Transport-theorem a against direct a.")
    angular_velocity: Comparison = Field(description="Euler-rate omega against Darboux omega.")
    position: Comparison = Field(
        description="Returned r against the position of the direct path's own jet (exact)."
    )
    derivatives: DerivativeChecks
    identities: Identities
    orthonormality: Orthonormality
    tolerance: float | None = Field(
        description=(
            "Relative tolerance of the exact comparisons: the floor to which velocity, "
            "acceleration and angular_velocity add 10 times their error bound (Frenet: the "
            "jets' rounding, which matters only near an inflection; bishop, attitude: the "
            "stencils')."
        )
    )
    consistent: bool = Field(description="Every comparison passed.")
    degenerate: list[DegenerateInterval] = Field(
        description=(
            "Where something is undefined (those samples are null and not compared) or a "
            "fit is extrapolated (reason extrapolated; those samples keep their values)."
        )
    )
    warnings: list[str] = Field(
        description=(
            "Checks skipped or caveats, for a person: extrapolated fits, fits whose degree "
            "is too low for the derivatives they feed."
        )
    )
    frame: FrameReport | SkipJsonSchema[None] = Field(
        None,
        description=(
            "The frame used and how its two derivative paths were compared; present when "
            "the request's `frame` is not Frenet."
        ),
    )
