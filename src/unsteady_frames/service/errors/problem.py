"""A problem raised inside the service: :class:`ApiProblem` and its :class:`FieldError` items."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from unsteady_frames.service.errors.catalogue import ProblemKind


@dataclass(frozen=True)
class FieldError:
    """One problem with one field of the request.

    ``field`` is a path into the body (``mav.position[1]``, ``time.samples``)
    or a form field (``mav_file``, ``request.mav.fit``); ``line`` and
    ``column`` the 1-based position inside the field's text, when known.
    """

    field: str
    message: str
    column: int | None = None
    line: int | None = None

    def as_json(self) -> dict[str, Any]:
        """Return the item of the body's ``errors`` (``line``, ``column`` only when known)."""
        item: dict[str, Any] = {"field": self.field}
        if self.line is not None:
            item["line"] = self.line
        if self.column is not None:
            item["column"] = self.column
        item["message"] = self.message
        return item

    def where(self) -> str:
        """Return ``" (line 7, column 3)"``, or the part of it that is known, or ``""``."""
        parts = [
            f"{name} {value}"
            for name, value in (("line", self.line), ("column", self.column))
            if value is not None
        ]
        return f" ({', '.join(parts)})" if parts else ""


class ApiProblem(Exception):
    """Raise anywhere in ``src/unsteady_frames/service/`` to answer with a problem body."""

    def __init__(
        self,
        kind: ProblemKind,
        detail: str,
        errors: Sequence[FieldError] = (),
        headers: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(detail)
        self.kind = kind
        self.detail = detail
        self.errors = tuple(errors)
        self.headers = dict(headers or {})

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickle across the worker-process boundary (:mod:`service.execution.pool`)."""
        return (ApiProblem, (self.kind, self.detail, self.errors, self.headers))


def summarize(errors: Sequence[FieldError]) -> str:
    """Return a one-line ``detail`` naming the first of the field errors."""
    if not errors:
        return "The request is invalid."
    first = errors[0]
    text = f"{first.field}: {first.message}{first.where()}"
    return text if len(errors) == 1 else f"{len(errors)} problems; the first: {text}"


def field_problem(kind: ProblemKind, issues: Sequence[FieldError]) -> ApiProblem:
    """Return the problem ``kind`` about ``issues``, its detail naming the first."""
    return ApiProblem(kind, summarize(issues), issues)
