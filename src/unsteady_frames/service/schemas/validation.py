"""Pydantic's validation errors on the request models as field errors (``mav.position[1]``).

:func:`validation_errors` is the one translation, used for a JSON body (the
handler), for the ``request`` field of an upload and by the command line.
A message about a configurable limit names its variable (the table
:data:`unsteady_frames.service.ops.limits.LIMIT_SETTINGS`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from unsteady_frames.service.errors.problem import FieldError
from unsteady_frames.service.ops.limits import LIMIT_SETTINGS
from unsteady_frames.service.schemas.frames import FRAME_TAGS

UNION_TAGS = frozenset(
    {
        "TimeRange",
        "TimeValues",
        "DegreeList",
        "DegreeNumber",
        "DegreeAuto",
        "SmoothingValue",
        "SmoothingAuto",
        *FRAME_TAGS,
    }
)
"""Tags of the discriminated unions of :mod:`service.schemas.requests`; left out of paths."""


def field_path(loc: Sequence[int | str], skip: frozenset[str] = frozenset()) -> str:
    """Return the field path of a pydantic location.

    ``("body", "mav", "position", 1)`` -> ``"mav.position[1]"``: a leading
    ``"body"`` is dropped, parts in ``skip`` (union tags) are left out.
    """
    parts = list(loc[1:]) if loc and loc[0] == "body" else list(loc)
    text = ""
    for part in parts:
        if isinstance(part, int):
            text += f"[{part}]"
        elif part in skip:
            continue
        elif part == "[key]":
            text += " (key)"
        else:
            text += f".{part}" if text else str(part)
    return text or "body"


def validation_errors(
    errors: Iterable[Mapping[str, Any]], prefix: tuple[str, ...] = ()
) -> list[FieldError]:
    """Return pydantic / FastAPI error dicts as :class:`FieldError` items.

    ``prefix`` goes before each location: ``("request",)`` for a body that
    came in the ``request`` form field of an upload.
    """
    issues = []
    for error in errors:
        loc = prefix + tuple(error.get("loc", ()))
        message = str(error.get("msg"))
        setting = _limit_setting(loc, str(error.get("type")))
        if setting is not None:
            message += f" (the limit {setting})"
        issues.append(FieldError(field_path(loc, UNION_TAGS), message))
    return issues


def _limit_setting(loc: Sequence[int | str], kind: str) -> str | None:
    """Return the variable of a configurable limit the error is about, if any."""
    names = [part for part in loc if isinstance(part, str) and part not in UNION_TAGS]
    if not names:
        return None
    if len(names) >= 2 and isinstance(loc[-1], str):  # the field itself, not one of its items
        setting = LIMIT_SETTINGS.get((".".join(names[-2:]), kind))
        if setting is not None:
            return setting
    return LIMIT_SETTINGS.get((names[-1], kind))
