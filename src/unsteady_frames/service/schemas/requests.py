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

from typing import Annotated, Literal, NamedTuple

from pydantic import BaseModel, ConfigDict, Field, StringConstraints

from unsteady_frames.core.examples import REPORT_SAMPLES
from unsteady_frames.service.ops.limits import MAX_PARAMETERS
from unsteady_frames.service.schemas.bodies import BodyInput
from unsteady_frames.service.schemas.frames import FRAME_DESCRIPTION, FiniteFloat, FrameInput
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


class GridSize(NamedTuple):
    """How many samples a request's time grid has, which field sets them, and what it is."""

    samples: int
    field: str
    """``time.samples`` or ``time.values``; ``time`` when it is left out."""
    source: str
    """The grid, for a message: ``the time grid``, ``the mav data's times``, ``the report's
    grid``."""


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

    def grid_size(self) -> GridSize:
        """Return the size of the time grid the analysis will use.

        Left out, ``time`` is the data's own times (the MAV's when it is given as
        samples, else the mothership's), else the report's grid, as
        :func:`unsteady_frames.service.compute.analysis.time_grid` builds it.
        """
        if self.time is not None:
            return GridSize(
                self.time.sample_count, f"time.{self.time.count_field}", "the time grid"
            )
        for name in ("mav", "mothership"):
            samples = getattr(self, name).samples
            if samples is not None:
                return GridSize(len(samples.t), "time", f"the {name} data's times")
        return GridSize(REPORT_SAMPLES, "time", "the report's grid")
