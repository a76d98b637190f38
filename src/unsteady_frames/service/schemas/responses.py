"""Response models, for the OpenAPI document only: the analysis, a problem, health.

The parts of an analysis are in :mod:`~unsteady_frames.service.schemas.series` (generated
from the catalogue), :mod:`~unsteady_frames.service.schemas.consistency` and
:mod:`~unsteady_frames.service.schemas.fits`.  The routes never build these:
:mod:`unsteady_frames.service.outputs.to_json` writes the JSON straight from numpy.  The
tests validate real responses against them (``extra="forbid"``), so the documentation
cannot drift from the output.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field
from pydantic.json_schema import SkipJsonSchema

from unsteady_frames.service.schemas.consistency import Consistency
from unsteady_frames.service.schemas.fits import Fits
from unsteady_frames.service.schemas.json_types import ResponseModel
from unsteady_frames.service.schemas.series import (
    FrameMotion,
    MavKinematics,
    MothershipKinematics,
    RelativeKinematics,
)


class Uncertainty(ResponseModel):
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


class AnalysisResponse(ResponseModel):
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


class ProblemField(ResponseModel):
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


class Problem(ResponseModel):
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


class Health(ResponseModel):
    """Liveness: the process answers."""

    status: Literal["ok"]


class Readiness(ResponseModel):
    """Readiness: the warm-up analysis ran, the service can analyse."""

    status: Literal["ready"]
