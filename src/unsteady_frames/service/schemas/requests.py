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

from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StringConstraints,
)

from unsteady_frames.core.examples import REPORT_SAMPLES
from unsteady_frames.service.ops.limits import MAX_PARAMETERS
from unsteady_frames.service.schemas.bodies import BodyInput
from unsteady_frames.service.schemas.frames import (
    FRAME_DESCRIPTION,
    FiniteFloat,
    FrameInput,
)
from unsteady_frames.service.schemas.time_grid import TimeGrid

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
