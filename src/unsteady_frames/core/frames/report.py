"""What the consistency report says about a frame other than Frenet."""

from __future__ import annotations

from dataclasses import dataclass, field

_OMIT = {"omit_none": True}
"""Left out of the plain (JSON) form when None (:func:`unsteady_frames.core.plain.to_plain`)."""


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
        Angle between the spline and the samples at their times (rounding).
    interpolation_error : float or None
        Estimated largest angle error between samples (every-other-sample
        spline); None with fewer than 5 samples.
    largest_step : float
        Largest turn between consecutive samples.
    """

    samples: int
    time_range: tuple[float, float]
    max_residual_angle: float
    rms_residual_angle: float
    interpolation_error: float | None
    largest_step: float


@dataclass(frozen=True)
class FrameReport:
    """The frame the analysis used, and how its two derivative paths were compared.

    Attributes
    ----------
    kind : str
        ``flight_path``, ``bishop`` or ``attitude``.
    direct_method : str
        ``jets``: the direct path differentiates the frame's closed form by jets
        (exact: the comparison's tolerance is the exact one); ``central_stencil``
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
