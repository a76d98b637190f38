"""The request schema, one job a module.

- :mod:`~unsteady_frames.service.schemas.requests`: the pydantic models of a request body, limits in
  their types (the numbers: :mod:`unsteady_frames.service.ops.limits`).
- :mod:`~unsteady_frames.service.schemas.examples`: example bodies (the report's, a helix).

Response models, declared for the docs only, are in
:mod:`unsteady_frames.service.schemas.responses`;
how a validation error's location becomes a field path, in
:mod:`unsteady_frames.service.schemas.validation`.
"""

from unsteady_frames.service.schemas.examples import (
    ANALYSIS_EXAMPLES,
    HELIX_EXAMPLE,
    REPORT_EXAMPLE,
)
from unsteady_frames.service.schemas.requests import (
    DATA_GROUPS,
    GROUPS,
    ON_REQUEST_GROUPS,
    AnalysisRequest,
    BodyInput,
    FitOptions,
    Group,
    SamplesInput,
    TimeGrid,
    TimeRange,
    TimeValues,
)

__all__ = [
    "ANALYSIS_EXAMPLES",
    "DATA_GROUPS",
    "GROUPS",
    "HELIX_EXAMPLE",
    "ON_REQUEST_GROUPS",
    "REPORT_EXAMPLE",
    "AnalysisRequest",
    "BodyInput",
    "FitOptions",
    "Group",
    "SamplesInput",
    "TimeGrid",
    "TimeRange",
    "TimeValues",
]
