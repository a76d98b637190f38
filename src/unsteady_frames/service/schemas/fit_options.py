"""The ``fit`` of a body given as samples: polynomial degrees or a smoothing spline."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Strict, Tag, field_validator
from pydantic_core import PydanticCustomError
from pydantic_core.core_schema import ValidationInfo

from unsteady_frames.service.ops.limits import MAX_POLYNOMIAL_DEGREE
from unsteady_frames.service.schemas.frames import FiniteFloat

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
