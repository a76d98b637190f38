"""A body of the request: its position as expressions, or sampled data and how to fit it.

The expression length and data-row limits are in the types, from the environment at import
time; :func:`unsteady_frames.service.inputs.limit_checks.check_limits` checks the app's own.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    StringConstraints,
    ValidationInfo,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from unsteady_frames.core.samples import Samples, validate_samples
from unsteady_frames.service.ops.settings import get_settings
from unsteady_frames.service.schemas.fit_options import FitOptions
from unsteady_frames.service.schemas.frames import FiniteFloat, Vector3, sample_times

_LIMITS = get_settings()
"""The limits in force when the module is imported (the OpenAPI document shows them)."""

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
    _log: dict[str, Any] | None = PrivateAttr(None)

    @classmethod
    def from_file(
        cls, samples: Samples, source: str, log: dict[str, Any] | None = None
    ) -> SamplesInput:
        """Wrap samples already read and checked (an uploaded file), named by ``source``.

        ``source`` is the form field the data came from (``mav_file``); the
        runner names it in data and fit errors.  ``log`` describes the flight log they were
        read from (format, topic, axes, origin: the ``fit`` report's ``log``), if any.
        """
        model = cls.model_construct(t=samples.t.tolist(), position=samples.position.tolist())
        model._validated = samples
        model._source = source
        model._log = log
        return model

    @property
    def log(self) -> dict[str, Any] | None:
        """The flight log the samples were read from, as the ``fit`` report says it; else None."""
        return self._log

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
