"""Request bodies: pydantic models with the limits in their types.

The configurable limits (samples, expression length) come from the process's
environment when this module is imported, so the OpenAPI document shows the
limits in force; :func:`service.runner.run_analysis` checks them again against
the app's own :class:`~service.settings.Settings`.  Response models, declared
for the docs only, are in :mod:`service.responses`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    StringConstraints,
    Tag,
    ValidationInfo,
    field_validator,
)
from pydantic_core import PydanticCustomError

from core.examples import (
    REPORT_MAV,
    REPORT_MOTHERSHIP,
    REPORT_SAMPLES,
    REPORT_TIME_START,
    REPORT_TIME_STOP,
)
from service.settings import get_settings

_LIMITS = get_settings()
MAX_PARAMETERS = 32

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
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
Group = Literal["time", "mothership", "mav_relative", "mav", "frame_motion", "consistency"]
GROUPS: tuple[Group, ...] = (
    "time",
    "mothership",
    "mav_relative",
    "mav",
    "frame_motion",
    "consistency",
)


class BodyInput(BaseModel):
    """One vehicle's trajectory: three expressions in t.

    Which components they are depends on the vehicle: GS x, y, z for the
    mothership, along the mothership's T, N, B for the MAV.
    """

    model_config = ConfigDict(extra="forbid")

    position: list[Expression] = Field(
        min_length=3,
        max_length=3,
        description="The three position components as expressions in t (length units).",
    )


class TimeRange(BaseModel):
    """``samples`` equally spaced times from ``start`` to ``stop``, both included."""

    model_config = ConfigDict(extra="forbid")

    start: FiniteFloat = Field(description="First time (time units).")
    stop: FiniteFloat = Field(description="Last time (time units); greater than start.")
    samples: int = Field(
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


class TimeValues(BaseModel):
    """Explicit sample times, strictly increasing."""

    model_config = ConfigDict(extra="forbid")

    values: list[FiniteFloat] = Field(
        min_length=1,
        max_length=_LIMITS.max_samples,
        description=(
            "Strictly increasing times (time units); at most UNSTEADY_FRAMES_MAX_SAMPLES "
            f"({_LIMITS.max_samples})."
        ),
    )


def _time_kind(value: Any) -> str:
    if isinstance(value, TimeValues) or (isinstance(value, dict) and "values" in value):
        return "TimeValues"
    return "TimeRange"


UNION_TAGS = frozenset({"TimeRange", "TimeValues"})
"""Tags of the discriminated unions; left out of error field paths."""

LIMIT_SETTINGS: dict[tuple[str, str], str] = {
    ("samples", "less_than_equal"): "UNSTEADY_FRAMES_MAX_SAMPLES",
    ("values", "too_long"): "UNSTEADY_FRAMES_MAX_SAMPLES",
    ("position", "string_too_long"): "UNSTEADY_FRAMES_MAX_EXPRESSION_LENGTH",
}
"""(field name, pydantic error type) of a configurable limit -> its variable."""

TimeGrid = Annotated[
    Annotated[TimeRange, Tag("TimeRange")] | Annotated[TimeValues, Tag("TimeValues")],
    Discriminator(_time_kind),
]


class AnalysisRequest(BaseModel):
    """Two trajectories and a time grid: what ``POST /v1/analyses`` analyses."""

    model_config = ConfigDict(extra="forbid")

    mothership: BodyInput = Field(
        description="The mothership R(t): position components are GS x, y, z."
    )
    mav: BodyInput = Field(
        description=(
            "The MAV relative to the mothership, rbar(t): position components are "
            "along the mothership's Frenet frame T, N, B."
        )
    )
    parameters: dict[ParameterName, FiniteFloat] = Field(
        default_factory=dict,
        max_length=MAX_PARAMETERS,
        description='Named constants the expressions may use, e.g. {"a": 3}.',
    )
    time: TimeGrid | None = Field(
        None,
        description=(
            "Either {start, stop, samples} or {values}; left out, the report's grid "
            f"(0 to 2 pi, {REPORT_SAMPLES} samples)."
        ),
    )
    include: list[Group] | None = Field(
        None,
        max_length=len(GROUPS),
        description=(
            "Response groups to return (top-level keys); left out, all of them. "
            "`time` is always returned."
        ),
    )


REPORT_EXAMPLE: dict[str, Any] = {
    "mothership": {"position": list(REPORT_MOTHERSHIP)},
    "mav": {"position": list(REPORT_MAV)},
    "parameters": {},
    "time": {"start": REPORT_TIME_START, "stop": REPORT_TIME_STOP, "samples": REPORT_SAMPLES},
}
"""The report's example as a request body (``GET /v1/examples/report``)."""

HELIX_EXAMPLE: dict[str, Any] = {
    "mothership": {"position": ["a*cos(t)", "a*sin(t)", "b*t"]},
    "mav": {"position": ["0", "1", "0"]},
    "parameters": {"a": 3.0, "b": 4.0},
    "time": {"start": 0.0, "stop": 6.283185307179586, "samples": 9},
    "include": ["mothership", "consistency"],
}
"""A helix (curvature a/(a^2+b^2), torsion b/(a^2+b^2), speed sqrt(a^2+b^2))."""

ANALYSIS_EXAMPLES: dict[str, dict[str, Any]] = {
    "report": {
        "summary": "The report's example",
        "description": "R = (t cos t, t sin 2t, t), rbar = (cos t, sin 2t, cos 2t), 100 samples.",
        "value": REPORT_EXAMPLE,
    },
    "helix": {
        "summary": "A helix with parameters",
        "description": "Closed form: curvature 3/25, torsion 4/25, speed 5; two groups only.",
        "value": HELIX_EXAMPLE,
    },
}
