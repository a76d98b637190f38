"""The tables the error paths rely on agree with the models and the settings they describe."""

from __future__ import annotations

from typing import Any

from unsteady_frames.service.ops.limits import LIMIT_SETTINGS
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.requests import AnalysisRequest
from unsteady_frames.service.schemas.validation import UNION_TAGS


def _tags(schema: Any) -> set[str]:
    """Return the tags of every tagged union in a pydantic core schema."""
    found: set[str] = set()
    if isinstance(schema, dict):
        if schema.get("type") == "tagged-union":
            found.update(schema["choices"])
        for value in schema.values():
            found |= _tags(value)
    elif isinstance(schema, list | tuple):
        for value in schema:
            found |= _tags(value)
    return found


def test_union_tags_are_the_request_models_tags() -> None:
    """A tag added to the request models is left out of error paths too."""
    assert _tags(AnalysisRequest.__pydantic_core_schema__) == UNION_TAGS


def test_every_limit_variable_is_a_setting() -> None:
    """Each variable an error message names sets a field of Settings."""
    prefix = "UNSTEADY_FRAMES_"
    for variable in LIMIT_SETTINGS.values():
        assert variable.startswith(prefix)
        assert variable.removeprefix(prefix).lower() in Settings.model_fields
