"""The fit report's models (``fit`` of an analysis of sampled data), for the OpenAPI document."""

from __future__ import annotations

from typing import Literal

from pydantic import Field
from pydantic.json_schema import SkipJsonSchema

from unsteady_frames.service.schemas.json_types import ResponseModel


class DegreeSelection(ResponseModel):
    """How an automatic polynomial degree was chosen."""

    criterion: Literal["AICc"] = Field(description="The corrected Akaike information criterion.")
    scores: dict[str, float] = Field(
        description="The criterion for each candidate degree (keys are the degrees); lower wins."
    )
    chosen: int = Field(description="The degree with the lowest score.")


class ComponentFit(ResponseModel):
    """What was fitted to one component and how well it fits.

    Rebuild a polynomial with `numpy.polynomial.Polynomial(coefficients,
    domain=domain, window=window)`, a spline with
    `scipy.interpolate.BSpline(knots, coefficients, degree)`.
    """

    component: int = Field(description="0, 1 or 2: x, y, z (mothership) or T, N, B (MAV).")
    method: Literal["polynomial", "spline"] = Field(description="How it was fitted.")
    degree: int = Field(description="The polynomial's degree, or the spline's degree k.")
    smoothing: float | None = Field(
        description=(
            "Spline: the smoothing factor s (allowed sum of squared residuals, length^2; for "
            "automatic smoothing the sum the fit leaves)."
        )
    )
    noise_sigma: float | None = Field(
        description=(
            "Spline with automatic smoothing: the noise level its fit implies, "
            "sqrt(RSS / (n - effective_parameters)) (length)."
        )
    )
    coefficients: list[float] = Field(
        description="Polynomial coefficients in the window variable (lowest order first), "
        "or B-spline coefficients."
    )
    domain: list[float] | None = Field(
        description="Polynomial: the time interval mapped onto the window (time)."
    )
    window: list[float] | None = Field(description="Polynomial: the scaled variable's interval.")
    knots: list[float] | None = Field(description="Spline: the full knot vector (time).")
    n_knots: int | None = Field(description="Spline: number of knots.")
    rms_residual: float = Field(description="Root mean square of y - fit(t) (length).")
    max_residual: float = Field(description="Largest |y - fit(t)| (length).")
    r_squared: float | None = Field(description="1 - RSS/TSS; null when the component is constant.")
    n_points: int = Field(description="Number of samples fitted.")
    time_range: list[float] = Field(description="[t_min, t_max] of the samples (time).")
    selection: DegreeSelection | None = Field(
        description="For an automatic degree, the scores of all candidates; else null."
    )
    notes: list[str] = Field(description="What the fitting routine warned about.")
    penalty: float | None = Field(
        description=(
            "Automatic spline: lambda, the weight of the roughness penalty (integral of the "
            "squared k-th derivative) chosen by generalised cross-validation; else null."
        )
    )
    effective_parameters: float | None = Field(
        description="Automatic spline: the trace of the hat matrix; else null."
    )


class LogOrigin(ResponseModel):
    """Where samples came from when their file part was a flight log, and its conventions."""

    format: Literal["ulog", "dataflash", "tlog", "rosbag1", "rosbag2"] = Field(
        description="The log format, recognised from the content."
    )
    topic: str = Field(description="The topic or message read.")
    instance: int | None = Field(description="Its instance (MAVLink: system id); else null.")
    fields: list[str] = Field(description="The fields the values came from, in order.")
    ground_axes: Literal["NED", "ENU"] = Field(description="The log's ground axes.")
    body_axes: Literal["FRD", "FLU"] = Field(description="The log's body axes.")
    unit: str = Field(
        description="Unit of the values (m; 1 for quaternions); time is s of the log's clock."
    )
    origin: list[float] | None = Field(
        description=(
            "Latitude (deg), longitude (deg), altitude (m) of the local tangent plane, for "
            "geodetic positions or a PX4 reference; else null."
        )
    )
    duplicates_dropped: int = Field(description="Records dropped for repeating a time.")


class FitReport(ResponseModel):
    """The fits of one body's three components."""

    components: list[ComponentFit] = Field(description="One per component, in order 0, 1, 2.")
    log: LogOrigin | SkipJsonSchema[None] = Field(
        None, description="The flight log the samples were read from (an uploaded log only)."
    )


class Fits(ResponseModel):
    """The fit of each body given as samples (a body given as expressions is absent)."""

    mothership: FitReport | SkipJsonSchema[None] = Field(
        None, description="The mothership's fit, GS x, y, z components."
    )
    mav: FitReport | SkipJsonSchema[None] = Field(
        None, description="The MAV's fit, components along the mothership's T, N, B."
    )
