"""Response models of ``POST /v1/errata``, for the OpenAPI document only.

:mod:`unsteady_frames.service.outputs.errata` writes the JSON straight from numpy; the tests
validate real answers against these models (``extra="forbid"``), so the
documentation cannot drift.  Every series of ``published`` reproduces the
course report's errors on purpose; ``corrected`` is the answer of
``POST /v1/analyses``.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from unsteady_frames.service.schemas.json_types import Scalars, Vectors
from unsteady_frames.service.schemas.responses import AnalysisResponse


class _Doc(BaseModel):
    model_config = ConfigDict(extra="forbid")


class PublishedTwoWayVectors(_Doc):
    """A vector series from the report's two approaches, as it computes them."""

    transport: Vectors = Field(
        description="The report's section V (its transport theorem, errors included)."
    )
    direct: Vectors = Field(description="The report's section VI: d/dt of r = R + G rbar.")


class PublishedTwoWayScalars(_Doc):
    """A scalar of the report's Fig. 5 from its two approaches."""

    transport: Scalars = Field(description="From the report's section V v and a.")
    direct: Scalars = Field(description="From the report's section VI v and a.")


class PublishedEulerAngles(_Doc):
    """The report's angles: atan of quotients, read from the wrong elements (error 3)."""

    phi: Scalars = Field(description="atan(G13 / -G23), rad.")
    theta: Scalars = Field(description="atan(sqrt(1 - G33^2) / G33), rad.")
    psi: Scalars = Field(description="atan(G31 / G32), rad.")


class PublishedEulerRates(_Doc):
    """Exact time derivatives of the report's angles."""

    phi: Scalars = Field(description="phi', rad/time.")
    theta: Scalars = Field(description="theta', rad/time.")
    psi: Scalars = Field(description="psi', rad/time.")


class UndefinedRun(_Doc):
    """A run of samples where the report's formulas are undefined (null there)."""

    start: float = Field(description="Time of the first sample (the published grid's).")
    stop: float = Field(description="Time of the last sample (inclusive).")
    samples: int = Field(description="Number of samples.")


class Published(_Doc):
    """The series as the course report computes them; its errors are reproduced on purpose.

    Every list has one entry per sample of `published.time`; `null` where the
    report's formulas (or the mothership's frame) are undefined.  Components
    are what the report takes for GS components.
    """

    time: list[float] = Field(
        description="The report's grid: `time`, with a first sample of 0 moved to 1e-4."
    )
    first_sample_moved: bool = Field(description="Whether the first sample was moved.")
    errors: list[str] = Field(description="The errors in play, all left in here.")
    data_reading: Literal["published", "corrected"] | None = Field(
        description="How an uploaded MAV file was read; null when the MAV is not a file."
    )
    position: Vectors = Field(description="r = R + G rbar (error 1).")
    relative_position: Vectors = Field(description="G rbar.")
    euler_angles: PublishedEulerAngles
    euler_rates: PublishedEulerRates
    body_rates: Vectors = Field(description="wbf, the body-rate formula fed with those angles.")
    angular_velocity: Vectors = Field(description="w = wbf, used as GS components (error 4).")
    angular_acceleration: Vectors = Field(description="alpha = w'.")
    velocity: PublishedTwoWayVectors = Field(
        description="v = R' + G rbar' + w x G rbar, and d/dt(R + G rbar)."
    )
    acceleration: PublishedTwoWayVectors = Field(
        description=(
            "a = R'' + G rbar'' + alpha x r + 2 w x G rbar' + w x (w x r) (error 2), and "
            "d^2/dt^2 (R + G rbar)."
        )
    )
    speed: PublishedTwoWayScalars = Field(description="|v| (the report's Fig. 5).")
    tangential_acceleration: PublishedTwoWayScalars = Field(description="(v . a)/|v|.")
    normal_acceleration: PublishedTwoWayScalars = Field(description="|v x a|/|v|.")
    undefined: list[UndefinedRun] = Field(
        description="Where the published series are null (atan of x/0, B parallel to k)."
    )


class Discrepancy(_Doc):
    """The largest difference of two vector series, and where it is."""

    max_rel: float | None = Field(
        description="max |x - y| / max |truth| over the compared samples; null if none."
    )
    max_abs: float | None = Field(description="max |x - y|, in the quantity's units.")
    at_time: float | None = Field(description="Time of the peak (the variant's grid).")
    at_index: int | None = Field(description="0-based sample index of the peak.")


class QuantityDiscrepancies(_Doc):
    """One quantity (v or a) of one variant."""

    approaches: Discrepancy = Field(description="The variant's transport against its direct.")
    transport_vs_truth: Discrepancy = Field(description="Its transport against the truth.")
    direct_vs_truth: Discrepancy = Field(description="Its direct against the truth.")


class AblationRow(_Doc):
    """One variant of the report's method: which errors are left in, and how far off it is."""

    label: str = Field(description="published, fixed: <error>, only: <error>, or corrected.")
    kind: Literal["published", "fixed_alone", "left_in_alone", "corrected"]
    error: str | None = Field(description="The error fixed alone or left in alone.")
    errors_in: list[str] = Field(description="The errors left in.")
    first_sample_moved: bool = Field(description="Run on the grid with t = 0 moved to 1e-4.")
    samples: int = Field(description="Samples compared.")
    velocity: QuantityDiscrepancies
    acceleration: QuantityDiscrepancies


class ErrorDescription(_Doc):
    """One error of the report (math.md section 8)."""

    name: str = Field(
        description="transpose, full_position, euler_atan, omega_components or data_column."
    )
    number: int = Field(description="Its number in math.md section 8.")
    title: str
    published: str = Field(description="The formula as the report has it.")
    corrected: str = Field(description="The formula the service uses.")
    why: str


class Ablation(_Doc):
    """Which error does what: every variant against the corrected truth."""

    metric: str = Field(description="What max_rel measures, in words.")
    errors: list[ErrorDescription]
    rows: list[AblationRow] = Field(
        description="published, each error fixed alone, each left in alone, corrected."
    )


class ErrataResponse(_Doc):
    """The report's method as published, the corrected one, and the ablation table."""

    time: list[float] = Field(description="The grid as given (the corrected series' times).")
    published: Published
    corrected: AnalysisResponse = Field(
        description="The answer of POST /v1/analyses for the same body (`include` applies)."
    )
    ablation: Ablation
