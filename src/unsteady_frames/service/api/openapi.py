"""The OpenAPI document: FastAPI's, with problem bodies under their media type.

FastAPI files every documented response model under ``application/json``;
error responses here are ``application/problem+json``, so their content is
moved there (beside the examples the routes give), the problem types are
listed in the ``Problem`` schema, and the upload routes' form is the
``UploadForm`` component (:data:`unsteady_frames.service.api.upload_form.UPLOAD_FORM_SCHEMA`).
"""

from __future__ import annotations

import json
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi

from unsteady_frames.service.api.upload_form import UPLOAD_FORM_SCHEMA
from unsteady_frames.service.errors.catalogue import PROBLEM_KINDS
from unsteady_frames.service.errors.response import PROBLEM_MEDIA_TYPE


def build_openapi(app: FastAPI) -> dict[str, Any]:
    """Return the app's OpenAPI document (computed once, then cached on the app)."""
    if app.openapi_schema is not None:
        return app.openapi_schema
    document = get_openapi(
        title=app.title,
        version=app.version,
        summary=app.summary,
        description=app.description,
        routes=app.routes,
        tags=app.openapi_tags,
    )
    for path in document.get("paths", {}).values():
        for operation in path.values():
            for status, response in operation.get("responses", {}).items():
                content = response.get("content", {})
                if status[0] in "45" and "application/json" in content:
                    moved = content.pop("application/json")
                    content[PROBLEM_MEDIA_TYPE] = {**moved, **content.get(PROBLEM_MEDIA_TYPE, {})}
    schemas = document.setdefault("components", {}).setdefault("schemas", {})
    schemas["UploadForm"] = UPLOAD_FORM_SCHEMA
    _drop_unreferenced(schemas, document, prefix="Body_")
    problem = schemas.get("Problem")
    if problem is not None:
        kinds = "\n".join(
            f"- `{kind.type}` ({kind.status}): {kind.meaning}" for kind in PROBLEM_KINDS
        )
        problem["description"] = (
            f"{problem.get('description', '')}\n\nProblem types:\n\n{kinds}\n"
            "- `about:blank`: plain HTTP errors (404, 405, 500); the title is the status phrase."
        )
    app.openapi_schema = document
    return document


def _drop_unreferenced(schemas: dict[str, Any], document: dict[str, Any], prefix: str) -> None:
    """Remove the components named ``prefix...`` that nothing refers to any more.

    FastAPI makes a ``Body_<operation>`` schema of an upload route's form
    parameters; the routes describe their form as ``UploadForm`` instead.
    """
    text = json.dumps(document)
    for name in [name for name in schemas if name.startswith(prefix)]:
        if f'"#/components/schemas/{name}"' not in text:
            del schemas[name]


def openapi_text(app: FastAPI) -> str:
    """Format the document as committed in ``openapi/openapi.json``: sorted keys, indent 2."""
    return json.dumps(build_openapi(app), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
