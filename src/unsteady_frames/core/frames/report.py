"""What the consistency report says about a frame other than Frenet."""

from __future__ import annotations

from dataclasses import dataclass, field

_OMIT = {"omit_none": True}
"""Left out of the plain (JSON) form when None (:func:`unsteady_frames.core.plain.to_plain`)."""


@dataclass(frozen=True)
class AttitudeSmoothing:
    """What GCV chose for one quaternion component's penalised spline.

    Attributes
    ----------
    component : str
        ``x``, ``y``, ``z`` or ``w`` (scalar last).
    penalty : float
        lambda, in T^10 (the quintic's penalty integrates the squared 5th derivative).
    effective_parameters : float
        Trace of the hat matrix.
    sigma : float
        The component's residual noise estimate (about half the angle noise).
    """

    component: str
    penalty: float
    effective_parameters: float
    sigma: float


@dataclass(frozen=True)
class AttitudeReport:
    """How the attitude spline meets its samples (angles in rad, times in T).

    Attributes
    ----------
    samples : int
        Number of attitude samples.
    time_range : tuple of float
        First and last sample time; outside it the spline is extrapolated.
    max_residual_angle, rms_residual_angle : float
        Angle between the spline and the samples at their times (rounding
        when interpolated, the noise removed when smoothed).
    interpolation_error : float or None
        Estimated largest angle error between samples (every-other-sample
        spline); None with fewer than 5 samples, or smoothed.
    largest_step : float
        Largest turn between consecutive samples.
    fit_method : str
        ``interpolate`` (the exact RotationSpline) or ``smooth`` (penalised
        splines of the quaternion components, GCV).
    requested_fit : str
        The request's method: ``interpolate``, ``smooth`` or ``auto``.
    noise : tuple of 3 float, or None
        The samples' noise about the body x, y, z axes, rad, from their
        8th differences; None with 8 samples or fewer.
    noise_above_rounding : bool
        Whether that noise dominates the differences above rounding (``auto`` then smooths).
    smoothing : tuple of AttitudeSmoothing, or None
        Per quaternion component, what GCV chose; None when interpolated.
    bands : str
        Where the frame's bands (``uncertainty``) come from, or why they are null.
    """

    samples: int
    time_range: tuple[float, float]
    max_residual_angle: float
    rms_residual_angle: float
    interpolation_error: float | None
    largest_step: float
    fit_method: str
    requested_fit: str
    noise: tuple[float, float, float] | None
    noise_above_rounding: bool
    bands: str
    smoothing: tuple[AttitudeSmoothing, ...] | None = field(default=None, metadata=_OMIT)


@dataclass(frozen=True)
class FrameReport:
    """The frame the analysis used, and how its two derivative paths were compared.

    Attributes
    ----------
    kind : str
        ``flight_path``, ``bishop`` or ``attitude``.
    direct_method : str
        ``jets``: the direct path differentiates the frame's closed form (or
        the smoothed attitude's quaternion) by jets (exact: the comparison's
        tolerance is the exact one); ``central_stencil``
        or ``one_sided_stencil``: it differentiates the frame's dense
        representation (the integrated Bishop frame, the attitude spline) by
        5-point stencils, and the tolerances add 10 times their error bounds.
    comparison : str
        The same, for a person.
    start : float or None
        Bishop: the time the integration starts from (the grid's first moving sample).
    initial_normal : tuple of float or None
        Bishop: e2 at ``start``, GS components.
    normal_source : str or None
        Bishop: ``initial_normal``, ``frenet_normal``, ``gs_z`` or ``gs_x``.
    integration_error : float or None
        Bishop: bound of the angle (rad) the integration may have turned the frame by.
    integration_steps : int or None
        Bishop: steps of the integrator (DOP853, rtol 1e-12).
    up : tuple of float or None
        Flight path: the unit up vector, GS components.
    attitude : AttitudeReport or None
        Attitude: the spline's fit.
    """

    kind: str
    direct_method: str
    comparison: str
    start: float | None = field(default=None, metadata=_OMIT)
    initial_normal: tuple[float, float, float] | None = field(default=None, metadata=_OMIT)
    normal_source: str | None = field(default=None, metadata=_OMIT)
    integration_error: float | None = field(default=None, metadata=_OMIT)
    integration_steps: int | None = field(default=None, metadata=_OMIT)
    up: tuple[float, float, float] | None = field(default=None, metadata=_OMIT)
    attitude: AttitudeReport | None = field(default=None, metadata=_OMIT)
