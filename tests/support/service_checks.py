"""Shared checks of service answers: a documented 200, or a problem of a given type."""

from __future__ import annotations

from typing import Any

import httpx

from unsteady_frames.service.errors.catalogue import PROBLEM_TYPE_BASE
from unsteady_frames.service.schemas.responses import AnalysisResponse, Problem


def ok(response: httpx.Response) -> dict[str, Any]:
    """Check a 200 whose body the documented response schema describes; return the body."""
    assert response.status_code == 200, response.text
    data = response.json()
    AnalysisResponse.model_validate(data)
    return dict(data)


def problem(
    response: httpx.Response, status: int, slug: str, instance: str | None = None
) -> list[dict[str, Any]]:
    """Check the problem shape (and ``instance`` when given); return its errors."""
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == "application/problem+json"
    body = response.json()
    Problem.model_validate(body)
    assert body["type"] == PROBLEM_TYPE_BASE + slug
    if instance is not None:
        assert body["instance"] == instance
    return list(body["errors"])
