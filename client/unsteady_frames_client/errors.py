"""The one exception the client raises for an error answer: RFC 9457 problem details."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import httpx

PROBLEM_TYPE_BASE = "https://unsteady-frames.dev/problems/"


@dataclass(frozen=True)
class ProblemField:
    """One problem with one field of the request.

    ``field`` is a path into the body (``mav.position[1]``, ``time.samples``)
    or an upload's form field (``mav_file``, ``request.mav.fit``); ``line``
    and ``column`` are 1-based positions inside the field's text, when known.
    """

    field: str
    message: str
    line: int | None = None
    column: int | None = None

    @classmethod
    def from_json(cls, item: Mapping[str, Any]) -> ProblemField:
        """Read one item of a problem's ``errors`` list; missing parts are empty or None."""
        line, column = item.get("line"), item.get("column")
        return cls(
            field=str(item.get("field", "")),
            message=str(item.get("message", "")),
            line=line if isinstance(line, int) else None,
            column=column if isinstance(column, int) else None,
        )


class ProblemError(Exception):
    """An error answer of the service (any 4xx or 5xx), as problem details.

    Attributes
    ----------
    type : str
        ``https://unsteady-frames.dev/problems/<slug>`` or ``about:blank``.
    status : int
        The HTTP status code.
    title, detail : str
        The problem type's summary; what went wrong in this request.
    errors : tuple of ProblemField
        The field-level problems (may be empty).
    instance, request_id : str or None
        The request path; the server's request id (quote it in a bug report).
    headers : httpx.Headers
        The answer's headers (``Retry-After`` of a 503, ...).

    An error answer that is not problem details (a proxy's HTML page) is
    raised as one too: ``type`` ``about:blank``, ``detail`` the start of the
    body.
    """

    def __init__(
        self,
        *,
        type: str,
        status: int,
        title: str,
        detail: str,
        errors: tuple[ProblemField, ...] = (),
        instance: str | None = None,
        request_id: str | None = None,
        headers: httpx.Headers | None = None,
    ) -> None:
        super().__init__(f"{status} {title}: {detail}")
        self.type = type
        self.status = status
        self.title = title
        self.detail = detail
        self.errors = errors
        self.instance = instance
        self.request_id = request_id
        self.headers = headers if headers is not None else httpx.Headers()

    @property
    def slug(self) -> str | None:
        """The last part of ``type`` (``invalid-expression``); None for ``about:blank``."""
        if self.type.startswith(PROBLEM_TYPE_BASE):
            return self.type[len(PROBLEM_TYPE_BASE) :]
        return None

    @classmethod
    def from_response(cls, response: httpx.Response) -> ProblemError:
        """Read the problem an error answer carries (the body read: call after ``read()``)."""
        document: Any = None
        try:
            document = json.loads(response.content)
        except ValueError:
            pass
        if not isinstance(document, dict) or "status" not in document:
            text = response.content[:500].decode("utf-8", errors="replace").strip()
            return cls(
                type="about:blank",
                status=response.status_code,
                title=response.reason_phrase or "Error",
                detail=text or response.reason_phrase or "",
                headers=response.headers,
            )
        items = document.get("errors") or []
        return cls(
            type=str(document.get("type", "about:blank")),
            status=int(document.get("status", response.status_code)),
            title=str(document.get("title", response.reason_phrase)),
            detail=str(document.get("detail", "")),
            errors=tuple(ProblemField.from_json(item) for item in items if isinstance(item, dict)),
            instance=document.get("instance"),
            request_id=document.get("request_id") or response.headers.get("x-request-id"),
            headers=response.headers,
        )
