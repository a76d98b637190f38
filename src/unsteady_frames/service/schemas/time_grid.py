"""The ``time`` grid of a request: a range of equally spaced times, or the times themselves.

The sample limit (``UNSTEADY_FRAMES_MAX_SAMPLES``) is in the types, from the environment at
import time; :func:`unsteady_frames.service.inputs.limit_checks.check_limits` checks the
app's own.
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Strict, Tag, field_validator
from pydantic_core import PydanticCustomError
from pydantic_core.core_schema import ValidationInfo

from unsteady_frames.service.ops.settings import get_settings
from unsteady_frames.service.schemas.frames import FiniteFloat

_LIMITS = get_settings()
"""The limits in force when the module is imported (the OpenAPI document shows them)."""

StrictInt = Annotated[int, Strict()]
"""A JSON integer; never a boolean, a string or a float such as 3.0."""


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
