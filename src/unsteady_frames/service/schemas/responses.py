"""Response models, for the OpenAPI document only.

The series models are generated from the catalogue (:mod:`unsteady_frames.core.catalogue`):
each series is a field with the series' meaning as its description, each
group and subgroup a model named in :data:`_MODEL_NAMES`.  The routes never
build these: :mod:`unsteady_frames.service.outputs.to_json` writes the JSON straight from numpy.
The tests validate real responses against these models
(``extra="forbid"``), so the documentation cannot drift from the output.

Units are the user's: lengths and times as the expressions use them,
velocities length/time, accelerations length/time^2, angles rad, angular rates
rad/time.  ``null`` marks a value undefined at that sample (a vector or matrix
is ``null`` as a whole).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal, TypeAlias

from pydantic import BaseModel, ConfigDict, Field, create_model
from pydantic.json_schema import SkipJsonSchema

from unsteady_frames.core.catalogue import CATALOGUE, GROUPS, SERIES_GROUPS, SeriesSpec

Vector = Annotated[list[float], Field(min_length=3, max_length=3)]
Vectors = list[Vector | None]
Scalars = list[float | None]
Matrix = Annotated[list[Vector], Field(min_length=3, max_length=3)]


class _Doc(BaseModel):
    model_config = ConfigDict(extra="forbid")


_TWO_WAY_DOCS = {
    "TwoWayVectors": (
        "One vector computed both ways, GS components; the two must agree to rounding."
    ),
    "TwoWayScalars": "One scalar from each approach's v and a.",
}
"""Models shared by several subgroups of the same layout (their meaning is the field's)."""

_MODEL_NAMES: dict[tuple[str, ...], str] = {
    ("mothership",): "MothershipKinematics",
    ("mothership", "frame"): "MothershipFrame",
    ("mav_relative",): "RelativeKinematics",
    ("mav_relative", "frame"): "RelativeFrame",
    ("mav",): "MavKinematics",
    ("frame_motion",): "FrameMotion",
    ("frame_motion", "angular_velocity"): "AngularVelocity",
    ("frame_motion", "euler_angles"): "EulerAngles",
    ("frame_motion", "euler_rates"): "EulerRates",
}
"""The OpenAPI schema name of each group and subgroup of :data:`core.catalogue.GROUPS`."""

_SERIES_TYPES: dict[str, Any] = {
    "gs": Vectors,
    "frenet": Vectors,
    "rotation_g": list[Matrix | None],
    "scalar": Scalars,
}
"""The JSON type of a series by the frame of its components (null: undefined there)."""


def _children(prefix: tuple[str, ...]) -> list[tuple[str, SeriesSpec | tuple[str, ...]]]:
    """Return the direct children of ``prefix``: a series or a subgroup path.

    Scalar series come first, then the others in catalogue (response) order:
    the order the documentation has always listed a curve's fields in.
    """
    children: dict[str, SeriesSpec | tuple[str, ...]] = {}
    for spec in CATALOGUE:
        if spec.path[: len(prefix)] != prefix:
            continue
        key = spec.path[len(prefix)]
        children.setdefault(
            key, spec if len(spec.path) == len(prefix) + 1 else spec.path[: len(prefix) + 1]
        )
    items = list(children.items())
    return sorted(items, key=lambda item: not _is_scalar(item[1]))  # a stable sort


def _is_scalar(child: SeriesSpec | tuple[str, ...]) -> bool:
    return isinstance(child, SeriesSpec) and child.components == "scalar"


def _model(prefix: tuple[str, ...]) -> type[BaseModel]:
    """Build the response model of one group or subgroup from the catalogue."""
    fields: dict[str, Any] = {}
    for key, child in _children(prefix):
        if isinstance(child, SeriesSpec):
            fields[key] = (_SERIES_TYPES[child.components], Field(description=child.meaning))
        elif child in _MODEL_NAMES:
            fields[key] = (_MODELS[child], ...)
        else:  # a two-way subgroup: a shared model, the subgroup's meaning on the field
            leaf = next(spec for spec in CATALOGUE if spec.path[:-1] == child)
            shared = "TwoWayScalars" if leaf.components == "scalar" else "TwoWayVectors"
            fields[key] = (_shared(shared, child), Field(description=GROUPS[child]))
    return create_model(
        _MODEL_NAMES[prefix], __base__=_Doc, __doc__=GROUPS[prefix], __module__=__name__, **fields
    )


def _shared(name: str, example: tuple[str, ...]) -> type[BaseModel]:
    """Return the shared two-way model ``name``, built from the first subgroup that uses it."""
    if name not in _MODELS_BY_NAME:
        fields: dict[str, Any] = {
            spec.path[-1]: (_SERIES_TYPES[spec.components], Field(description=spec.meaning))
            for spec in CATALOGUE
            if spec.path[:-1] == example
        }
        _MODELS_BY_NAME[name] = create_model(
            name, __base__=_Doc, __doc__=_TWO_WAY_DOCS[name], __module__=__name__, **fields
        )
    return _MODELS_BY_NAME[name]


_MODELS: dict[tuple[str, ...], type[BaseModel]] = {}
_MODELS_BY_NAME: dict[str, type[BaseModel]] = {}
for _prefix in sorted(_MODEL_NAMES, key=len, reverse=True):  # subgroups before their groups
    _MODELS[_prefix] = _model(_prefix)

SERIES_MODELS: dict[str, type[BaseModel]] = {group: _MODELS[(group,)] for group in SERIES_GROUPS}
"""The response model of each series group, generated from :data:`core.catalogue.CATALOGUE`."""

if TYPE_CHECKING:  # to a type checker the generated models are plain response models
    MothershipKinematics: TypeAlias = _Doc
    RelativeKinematics: TypeAlias = _Doc
    MavKinematics: TypeAlias = _Doc
    FrameMotion: TypeAlias = _Doc
else:
    MothershipKinematics = SERIES_MODELS["mothership"]
    RelativeKinematics = SERIES_MODELS["mav_relative"]
    MavKinematics = SERIES_MODELS["mav"]
    FrameMotion = SERIES_MODELS["frame_motion"]


class Comparison(_Doc):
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


class Orthonormality(_Doc):
    """How far Q = [T N B] is from a rotation over the defined samples."""

    max_deviation: float | None = Field(description="max |Q^T Q - I|, entrywise.")
    det_min: float | None = Field(description="Smallest det Q (must be 1).")
    det_max: float | None = Field(description="Largest det Q (must be 1).")
    tolerance: float | None = Field(description="Bound on the deviation and on |det Q - 1|.")
    passed: bool = Field(description="Both within the tolerance.")


class DegenerateInterval(_Doc):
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


class BodyDerivatives(_Doc):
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


class DerivativeChecks(_Doc):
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


class BodyIdentity(_Doc):
    """An identity checked for every body."""

    mothership: Comparison
    mav_relative: Comparison
    mav_transport: Comparison = Field(description="The MAV's GS motion, transport-theorem v, a.")
    mav_direct: Comparison = Field(description="The MAV's GS motion, direct v, a.")


class CurveIdentity(_Doc):
    """An identity checked for each curve with a Frenet frame."""

    mothership: Comparison
    mav_relative: Comparison


class Identities(_Doc):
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


class AttitudeSmoothing(_Doc):
    """What GCV chose for one quaternion component's penalised spline."""

    component: Literal["x", "y", "z", "w"] = Field(description="The component (scalar last).")
    penalty: float = Field(description="lambda (time^10: the squared 5th derivative's weight).")
    effective_parameters: float = Field(description="Trace of the smoother's hat matrix.")
    sigma: float = Field(description="The component's residual noise (about half the angle's).")


class AttitudeFit(_Doc):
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


class FrameReport(_Doc):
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


class Consistency(_Doc):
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


class DegreeSelection(_Doc):
    """How an automatic polynomial degree was chosen."""

    criterion: Literal["AICc"] = Field(description="The corrected Akaike information criterion.")
    scores: dict[str, float] = Field(
        description="The criterion for each candidate degree (keys are the degrees); lower wins."
    )
    chosen: int = Field(description="The degree with the lowest score.")


class ComponentFit(_Doc):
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


class FitReport(_Doc):
    """The fits of one body's three components."""

    components: list[ComponentFit] = Field(description="One per component, in order 0, 1, 2.")


class Fits(_Doc):
    """The fit of each body given as samples (a body given as expressions is absent)."""

    mothership: FitReport | SkipJsonSchema[None] = Field(
        None, description="The mothership's fit, GS x, y, z components."
    )
    mav: FitReport | SkipJsonSchema[None] = Field(
        None, description="The MAV's fit, components along the mothership's T, N, B."
    )


class Uncertainty(_Doc):
    """The 1-sigma of each series, at the same paths and in the same units.

    `uncertainty.mav.acceleration.direct` is the standard deviation of
    `mav.acceleration.direct`, component by component, from the fitted
    bodies' noise (and a smoothed attitude's) propagated linearly through the
    analysis; `null` where the series is. Model error (a degree too low, a
    smoothing too strong) is not included. Zero for a body given as
    expressions; `null` for the frame and every series built on it when the
    attitude is interpolated (`consistency.frame.attitude.bands` says so).
    """

    mothership: MothershipKinematics | SkipJsonSchema[None] = None
    mav_relative: RelativeKinematics | SkipJsonSchema[None] = None
    mav: MavKinematics | SkipJsonSchema[None] = None
    frame_motion: FrameMotion | SkipJsonSchema[None] = None


class AnalysisResponse(_Doc):
    """Every series on the time grid, and the consistency report.

    All lists of series have one entry per sample of ``time``.  A group left
    out by ``include`` is absent; ``fit`` is present only when a body is given
    as samples.
    """

    time: list[float] = Field(description="Sample times (time units).")
    mothership: MothershipKinematics | SkipJsonSchema[None] = None
    mav_relative: RelativeKinematics | SkipJsonSchema[None] = None
    mav: MavKinematics | SkipJsonSchema[None] = None
    frame_motion: FrameMotion | SkipJsonSchema[None] = None
    consistency: Consistency | SkipJsonSchema[None] = None
    fit: Fits | SkipJsonSchema[None] = None
    uncertainty: Uncertainty | SkipJsonSchema[None] = None


class ProblemField(_Doc):
    """One problem with one field of the request."""

    field: str = Field(
        description=(
            "Path into the body, e.g. mav.position[1], time.samples, mav.samples.t[9]; body "
            "for the whole body; header.<name> for a header; for an upload, the form field "
            "(mav_file, mothership_file, request, or request.<path> inside it)."
        )
    )
    message: str = Field(description="What is wrong with it.")
    line: int | SkipJsonSchema[None] = Field(
        None, description="1-based line in the field's text (an uploaded file, the request field)."
    )
    column: int | SkipJsonSchema[None] = Field(
        None,
        description=(
            "1-based position in the field's text: the character of an expression, the "
            "cell of a file's row (1 the time, 2 to 4 the components)."
        ),
    )


class Problem(_Doc):
    """RFC 9457 problem details, ``application/problem+json``: every 4xx and 5xx."""

    type: str = Field(
        description="https://unsteady-frames.dev/problems/<slug>, or about:blank for plain HTTP."
    )
    title: str = Field(description="Short summary of the problem type.")
    status: int = Field(description="The HTTP status code.")
    detail: str = Field(description="What went wrong in this request, for a person.")
    instance: str | None = Field(description="The request path.")
    request_id: str | None = Field(description="Also in the X-Request-ID header; quote it.")
    errors: list[ProblemField] = Field(description="Field-level problems; may be empty.")


class Health(_Doc):
    """Liveness: the process answers."""

    status: Literal["ok"]


class Readiness(_Doc):
    """Readiness: the warm-up analysis ran, the service can analyse."""

    status: Literal["ready"]
