"""The request schema, one job a module.

- :mod:`~service.schemas.requests`: the pydantic models of a request body, limits in
  their types (the numbers: :mod:`service.limits`).
- :mod:`~service.schemas.examples`: example bodies (the report's, a helix).

Response models, declared for the docs only, are in :mod:`service.responses`;
how a validation error's location becomes a field path, in
:mod:`service.errors.validation`.
"""

from service.schemas.examples import ANALYSIS_EXAMPLES, HELIX_EXAMPLE, REPORT_EXAMPLE
from service.schemas.requests import (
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
