"""Request bodies: pydantic models with the limits in their types.

The configurable limits (samples, expression length, data rows) come from the
process's environment when this module is imported, so the OpenAPI document shows the
limits in force; :func:`unsteady_frames.service.inputs.limit_checks.check_limits` checks
them again against the app's own :class:`~unsteady_frames.service.ops.settings.Settings`.
The union tags (``TimeRange``, ``DegreeAuto``, ...) are left out of error paths by
:data:`unsteady_frames.service.schemas.validation.UNION_TAGS`.  Response models, declared
for the docs only, are in :mod:`unsteady_frames.service.schemas.responses`.
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PrivateAttr,
    Strict,
    StringConstraints,
    Tag,
    ValidationInfo,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from unsteady_frames.core.columnar import Samples, validate_samples
from unsteady_frames.core.examples import REPORT_SAMPLES
from unsteady_frames.service.ops.limits import MAX_PARAMETERS, MAX_POLYNOMIAL_DEGREE
from unsteady_frames.service.ops.settings import get_settings
from unsteady_frames.service.schemas.frames import (
    FRAME_DESCRIPTION,
    FiniteFloat,
    FrameInput,
    Vector3,
    sample_times,
)

_LIMITS = get_settings()

StrictInt = Annotated[int, Strict()]
"""A JSON integer; never a boolean, a string or a float such as 3.0."""
Expression = Annotated[
    str,
    StringConstraints(min_length=1, max_length=_LIMITS.max_expression_length),
    Field(
        description=(
            "An expression in `t` and the named parameters: numbers, `+ - * / **`, "
            "parentheses and the functions the core allows (sin, cos, exp, sqrt, ...)."
        ),
        examples=["t*cos(t)"],
    ),
]
ParameterName = Annotated[
    str, StringConstraints(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", max_length=32)
]
Group = Literal[
    "time", "mothership", "mav_relative", "mav", "frame_motion", "consistency", "fit", "uncertainty"
]
GROUPS: tuple[Group, ...] = (
    "time",
    "mothership",
    "mav_relative",
    "mav",
    "frame_motion",
    "consistency",
)
"""The groups of every response, in response order."""
DATA_GROUPS: tuple[Group, ...] = ("fit",)
"""Groups present only when a body is given as samples; they come after GROUPS."""
ON_REQUEST_GROUPS: tuple[Group, ...] = ("uncertainty",)
"""Groups returned only when ``include`` names them (they cost more than the analysis)."""

PolynomialDegree = Annotated[int, Strict(), Field(ge=0, le=MAX_POLYNOMIAL_DEGREE)]


def _degree_kind(value: Any) -> str:
    if isinstance(value, list):
        return "DegreeList"
    return "DegreeAuto" if isinstance(value, str) else "DegreeNumber"


def _degree_item_kind(value: Any) -> str:
    return "DegreeAuto" if isinstance(value, str) else "DegreeNumber"


def _smoothing_kind(value: Any) -> str:
    return "SmoothingAuto" if isinstance(value, str) else "SmoothingValue"


DegreeItem = Annotated[
    Annotated[PolynomialDegree, Tag("DegreeNumber")]
    | Annotated[Literal["auto"], Tag("DegreeAuto")],
    Discriminator(_degree_item_kind),
]
Degree = Annotated[
    Annotated[Annotated[list[DegreeItem], Field(min_length=3, max_length=3)], Tag("DegreeList")]
    | Annotated[PolynomialDegree, Tag("DegreeNumber")]
    | Annotated[Literal["auto"], Tag("DegreeAuto")],
    Discriminator(_degree_kind),
]
Smoothing = Annotated[
    Annotated[FiniteFloat, Field(ge=0), Tag("SmoothingValue")]
    | Annotated[Literal["auto"], Tag("SmoothingAuto")],
    Discriminator(_smoothing_kind),
]


_SPLINE = {"required": ["method"], "properties": {"method": {"const": "spline"}}}
FIT_OPTIONS_SCHEMA: dict[str, Any] = {
    "not": {
        "anyOf": [
            *({**_SPLINE, "required": ["method", name]} for name in ("degree", "max_degree")),
            *({"required": [name], "not": _SPLINE} for name in ("smoothing", "spline_degree")),
        ]
    }
}
"""What the validators of :class:`FitOptions` check, in the schema: ``degree`` and
``max_degree`` are for a polynomial, ``smoothing`` and ``spline_degree`` need
``"method": "spline"``."""


METHOD_OPTIONS: dict[str, tuple[str, str]] = {
    "polynomial": ("degree", "max_degree"),
    "spline": ("spline_degree", "smoothing"),
}
"""The options of each fitting method; one given with the other method is refused."""


class FitOptions(BaseModel):
    """How one body's samples are fitted to a smooth trajectory (math.md section 9).

    Each component is fitted on its own.  `polynomial`: least squares in the
    scaled time (the data's range mapped to [-1, 1]), one degree per
    component or `auto` (lowest AICc among 0 .. `max_degree`).  `spline`:
    smoothing B-spline of degree `spline_degree`, `smoothing` the allowed sum
    of squared residuals (`auto`: a penalised spline whose smoothing
    generalised cross-validation chooses, linear in the rows).  A
    fit whose degree is too low for the derivatives the body feeds (the
    mothership's 4th, the MAV's 2nd) is flagged in `consistency.warnings`.
    """

    model_config = ConfigDict(extra="forbid", json_schema_extra=FIT_OPTIONS_SCHEMA)

    method: Literal["polynomial", "spline"] = Field(
        default="polynomial", description="`polynomial` (default) or `spline`."
    )
    degree: Degree = Field(
        default="auto",
        description=(
            "Polynomial only. One degree for all components, `auto`, or three (one per "
            f"component, each a degree or `auto`), e.g. [4, 7, 2]; at most {MAX_POLYNOMIAL_DEGREE}."
        ),
    )
    max_degree: PolynomialDegree = Field(
        default=12, description="Polynomial only: the highest degree `auto` considers."
    )
    smoothing: Smoothing = Field(
        default="auto",
        description=(
            "Spline only: the allowed sum of squared residuals per component (length^2), "
            "0 to interpolate (FITPACK), or `auto` (a penalised spline, its penalty chosen by "
            "generalised cross-validation)."
        ),
    )
    spline_degree: int = Field(
        default=5,
        strict=True,
        ge=3,
        le=5,
        description="Spline only: the degree k, 3 to 5 (a quintic has 4 continuous derivatives).",
    )

    @field_validator("degree", "max_degree", "smoothing", "spline_degree")
    @classmethod
    def _for_its_method(cls, value: Any, info: ValidationInfo) -> Any:
        """Refuse an option of the other method (``degree`` beside ``"method": "spline"``)."""
        own = next(method for method, names in METHOD_OPTIONS.items() if info.field_name in names)
        other = next(method for method in METHOD_OPTIONS if method != own)
        if info.data.get("method") == other:
            raise PydanticCustomError(
                f"{own}_only",
                f"Applies to method '{own}' only; a {other} takes "
                + " and ".join(METHOD_OPTIONS[other]),
            )
        return value


def _without_null(schema: dict[str, Any]) -> None:
    """Document an optional field by its type alone: leaving it out, not null, is the way."""
    branches = schema.pop("anyOf")
    schema.update(next(branch for branch in branches if branch.get("type") != "null"))
    schema.pop("default", None)


class SamplesInput(BaseModel):
    """Sampled positions of one body: times and three components per time.

    The same rules as an uploaded file: at least 2 samples, finite numbers,
    times strictly increasing (never sorted: a time not after the one before
    it is rejected, naming its index).
    """

    model_config = ConfigDict(extra="forbid")

    t: list[FiniteFloat] = sample_times()
    position: list[Vector3] = Field(
        min_length=2,
        max_length=_LIMITS.max_data_rows,
        description=(
            "One [x1, x2, x3] per time (length units): GS x, y, z for the mothership, "
            "components along the mothership's T, N, B for the MAV."
        ),
    )
    _validated: Samples | None = PrivateAttr(None)
    _source: str | None = PrivateAttr(None)

    @classmethod
    def from_file(cls, samples: Samples, source: str) -> SamplesInput:
        """Wrap samples already read and checked (an uploaded file), named by ``source``.

        ``source`` is the form field the data came from (``mav_file``); the
        runner names it in data and fit errors.
        """
        model = cls.model_construct(t=samples.t.tolist(), position=samples.position.tolist())
        model._validated = samples
        model._source = source
        return model

    @property
    def source(self) -> str | None:
        """The form field of an uploaded file; None for samples given inline."""
        return self._source

    def to_samples(self, max_rows: int) -> Samples:
        """Return the checked core :class:`~core.columnar.Samples` (DataError if invalid)."""
        if self._validated is not None:
            return self._validated
        return validate_samples(self.t, self.position, max_rows=max_rows)


BODY_SOURCE_SCHEMA: dict[str, Any] = {
    "minProperties": 1,
    "not": {
        "anyOf": [
            {"required": ["position", "samples"]},
            {"required": ["position", "fit"]},
            {"required": ["fit"], "not": {"required": ["samples"]}},
        ]
    },
}
"""What the validators of :class:`BodyInput` check, in the schema: exactly one of
``position`` and ``samples``, and ``fit`` only beside ``samples``.

Said with ``minProperties`` and ``not`` (no ``oneOf`` at the top), so that client
generators still see one object with three optional properties."""


class BodyInput(BaseModel):
    """One vehicle's trajectory: three expressions in t, or samples and a fit.

    Give exactly one of `position` and `samples`.  Which components they are
    depends on the vehicle: GS x, y, z for the mothership, along the
    mothership's T, N, B for the MAV.
    """

    model_config = ConfigDict(extra="forbid", json_schema_extra=BODY_SOURCE_SCHEMA)

    @model_validator(mode="before")
    @classmethod
    def _no_nulls(cls, data: Any) -> Any:
        """Refuse ``null`` for a field: it is given or left out (as the schema says)."""
        if isinstance(data, dict):
            nulls = [name for name in ("position", "samples", "fit") if name in data
                     and data[name] is None]  # fmt: skip
            if nulls:
                raise PydanticCustomError(
                    "null_field",
                    "Expected {names} left out or given, not null",
                    {"names": " and ".join(nulls)},
                )
        return data

    position: list[Expression] | None = Field(
        None,
        min_length=3,
        max_length=3,
        description="The three position components as expressions in t (length units).",
        json_schema_extra=_without_null,
    )
    samples: SamplesInput | None = Field(
        None,
        description=(
            "Sampled positions instead of expressions; fitted as `fit` says. Outside the "
            "data's time range the fit is extrapolated and those samples are flagged."
        ),
        json_schema_extra=_without_null,
    )
    fit: FitOptions | None = Field(
        None,
        description="How `samples` are fitted; left out, a polynomial of degree `auto`.",
        json_schema_extra=_without_null,
    )

    @field_validator("fit")
    @classmethod
    def _fit_needs_samples(cls, fit: FitOptions | None, info: ValidationInfo) -> Any:
        given = info.data
        if fit is not None and given.get("position") is not None and given.get("samples") is None:
            raise PydanticCustomError(
                "fit_without_samples",
                "A fit applies to samples; this body gives position expressions",
            )
        return fit

    @model_validator(mode="after")
    def _one_source(self) -> BodyInput:
        given = [name for name in ("position", "samples") if getattr(self, name) is not None]
        if len(given) != 1:
            got = "both" if given else "neither"
            raise PydanticCustomError(
                "position_or_samples",
                "Expected exactly one of position (three expressions) or samples (data); got {got}",
                {"got": got},
            )
        return self


class TimeRange(BaseModel):
    """``samples`` equally spaced times from ``start`` to ``stop``, both included."""

    model_config = ConfigDict(extra="forbid")
    count_field: ClassVar[str] = "samples"
    """The field that sets the number of times (error paths name it)."""

    start: FiniteFloat = Field(description="First time (time units).")
    stop: FiniteFloat = Field(description="Last time (time units); greater than start.")
    samples: StrictInt = Field(
        ge=2,
        le=_LIMITS.max_samples,
        description=f"Number of times (UNSTEADY_FRAMES_MAX_SAMPLES, {_LIMITS.max_samples}).",
    )

    @field_validator("stop")
    @classmethod
    def _stop_after_start(cls, stop: float, info: ValidationInfo) -> float:
        start = info.data.get("start")
        if start is not None and not stop > start:
            raise PydanticCustomError(
                "stop_not_after_start",
                "Expected stop greater than start ({start}); got {stop}",
                {"start": start, "stop": stop},
            )
        return stop

    @property
    def sample_count(self) -> int:
        """Return the number of times of the grid."""
        return self.samples


class TimeValues(BaseModel):
    """Explicit sample times, strictly increasing."""

    model_config = ConfigDict(extra="forbid")
    count_field: ClassVar[str] = "values"
    """The field that sets the number of times (error paths name it)."""

    values: list[FiniteFloat] = Field(
        min_length=1,
        max_length=_LIMITS.max_samples,
        description=(
            "Strictly increasing times (time units); at most UNSTEADY_FRAMES_MAX_SAMPLES "
            f"({_LIMITS.max_samples})."
        ),
    )

    @property
    def sample_count(self) -> int:
        """Return the number of times of the grid."""
        return len(self.values)


def _time_kind(value: Any) -> str:
    if isinstance(value, TimeValues) or (isinstance(value, dict) and "values" in value):
        return "TimeValues"
    return "TimeRange"


TimeGrid = Annotated[
    Annotated[TimeRange, Tag("TimeRange")] | Annotated[TimeValues, Tag("TimeValues")],
    Discriminator(_time_kind),
]


class AnalysisRequest(BaseModel):
    """Two trajectories and a time grid: what ``POST /v1/analyses`` analyses."""

    model_config = ConfigDict(extra="forbid")

    mothership: BodyInput = Field(
        description=(
            "The mothership R(t): position components (expressions or samples) are GS x, y, z."
        )
    )
    mav: BodyInput = Field(
        description=(
            "The MAV relative to the mothership, rbar(t): position components (expressions "
            "or samples) are along the mothership's frame (`frame`; left out, its Frenet "
            "frame T, N, B)."
        )
    )
    parameters: dict[ParameterName, FiniteFloat] = Field(
        default_factory=dict,
        max_length=MAX_PARAMETERS,
        description='Named constants the expressions may use, e.g. {"a": 3}.',
        json_schema_extra={"additionalProperties": False},
    )
    time: TimeGrid | None = Field(
        None,
        description=(
            "Either {start, stop, samples} or {values}. Left out: the data's own times "
            "when a body is given as samples (the MAV's if it is, else the mothership's), "
            f"otherwise the report's grid (0 to 2 pi, {REPORT_SAMPLES} samples). Times "
            "outside a fitted body's data range are not rejected: the fit is extrapolated "
            "there and each such run of samples is flagged in `consistency.degenerate` "
            "(reason `extrapolated`) and `consistency.warnings`."
        ),
    )
    include: list[Group] | None = Field(
        None,
        max_length=len(GROUPS) + len(DATA_GROUPS) + len(ON_REQUEST_GROUPS),
        description=(
            "Response groups to return (top-level keys); left out, all of them but "
            "`uncertainty`. `time` is always returned; `fit` only when a body is given as "
            "samples. `uncertainty` (only when named: it costs 13 to 100 analyses) is the "
            "1-sigma of each series of the other groups returned (all series groups when "
            "none is named), propagated linearly from the fits' noise."
        ),
    )
    frame: FrameInput | None = Field(None, description=FRAME_DESCRIPTION)
