"""Every fixed limit of one request, and the variable of each configurable one.

The configurable numbers are fields of :class:`~unsteady_frames.service.ops.settings.Settings`
(each one the variable ``UNSTEADY_FRAMES_<NAME>``); the fixed ones are the
constants below.  The request schema (:mod:`unsteady_frames.service.schemas.requests`) puts
them in its types, from the environment at import time, so that the OpenAPI
document shows the limits in force.  The checks against the app's own settings are in
:mod:`unsteady_frames.service.inputs.limit_checks`; what a request will cost, in
:mod:`unsteady_frames.service.execution.cost`; the body size of an HTTP request, as it
streams in, in :class:`unsteady_frames.service.api.middleware.BodySizeLimitMiddleware`.

This module imports nothing: the schema, the checks and the error translation read it.
"""

from __future__ import annotations

MAX_PARAMETERS = 32
"""Most named parameters one request may give."""
MAX_POLYNOMIAL_DEGREE = 20
"""Highest polynomial degree a fit may ask for (``degree`` and ``max_degree``)."""
MAX_UNCERTAINTY_SAMPLES = 10_000
"""Largest grid for which ``include: ["uncertainty"]`` is computed (about 2 s of CPU)."""
MAX_FIT_WORK = 2_000_000_000
"""Largest fit work (rows x candidates x basis size x 3 components, ~1 ns each).

Checked with the request's other costs by
:func:`unsteady_frames.service.execution.cost.analysis_cost`."""

LIMIT_SETTINGS: dict[tuple[str, str], str] = {
    ("samples", "less_than_equal"): "UNSTEADY_FRAMES_MAX_SAMPLES",
    ("values", "too_long"): "UNSTEADY_FRAMES_MAX_SAMPLES",
    ("position", "string_too_long"): "UNSTEADY_FRAMES_MAX_EXPRESSION_LENGTH",
    ("samples.t", "too_long"): "UNSTEADY_FRAMES_MAX_DATA_ROWS",
    ("samples.position", "too_long"): "UNSTEADY_FRAMES_MAX_DATA_ROWS",
}
"""(field name, pydantic error type) of a configurable limit -> its variable.

The name is the field's own, or, for an error on the field itself (not on
one of its items), its parent's and its own joined by a dot where the own
name alone is ambiguous (``samples.position``)."""
