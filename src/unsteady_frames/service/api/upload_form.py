"""The upload routes' multipart form: the dependency that reads it, and its OpenAPI document.

:func:`upload_request` is the FastAPI dependency of an upload route: it checks the
form's fields, reads the parts (each at most one byte over its limit) and parses them
with :func:`unsteady_frames.service.inputs.uploads.parse_upload` in a worker process,
under the budget of reading them.  :data:`UPLOAD_FORM_SCHEMA` and
:data:`UPLOAD_REQUEST_BODY` document the form (OpenAPI component ``UploadForm``).
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from fastapi import Depends, File, Form, Request, UploadFile

from unsteady_frames.service.api.dependencies import app_settings, require_multipart_body
from unsteady_frames.service.errors.catalogue import VALIDATION
from unsteady_frames.service.errors.problem import ApiProblem, FieldError, summarize
from unsteady_frames.service.execution.cost import upload_cost
from unsteady_frames.service.execution.governed import run_governed
from unsteady_frames.service.inputs.frames import ATTITUDE_FILE
from unsteady_frames.service.inputs.uploads import REQUEST_FIELD, UPLOAD_FIELDS, parse_upload
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.requests import AnalysisRequest

FORM_FIELDS = (REQUEST_FIELD, *UPLOAD_FIELDS.values(), ATTITUDE_FILE)
"""Every form field an upload may have; others are rejected."""


def check_form_fields(keys: list[str]) -> None:
    """422 for a form field an upload does not have, or one given more than once."""
    issues = []
    for key in dict.fromkeys(keys):
        count = keys.count(key)
        if key not in FORM_FIELDS:
            issues.append(FieldError(key, f"Unknown form field; expected {', '.join(FORM_FIELDS)}"))
        elif count > 1:
            issues.append(FieldError(key, f"Given {count} times; expected once"))
    if issues:
        raise ApiProblem(VALIDATION, summarize(issues), issues)


async def _read(upload: UploadFile | None, limit: int) -> bytes | None:
    """At most ``limit + 1`` bytes of an uploaded file (enough to tell it is too large)."""
    if upload is None:
        return None
    return await upload.read(limit + 1)


async def _read_field(value: str | UploadFile | None, limit: int) -> str | bytes | None:
    """Read a text field as it is; a file part's first ``limit + 1`` bytes."""
    if value is None or isinstance(value, str):
        return value
    return await _read(value, limit)


async def upload_request(
    http_request: Request,
    settings: Annotated[Settings, Depends(app_settings)],
    _multipart: Annotated[None, Depends(require_multipart_body)],
    mav_file: Annotated[UploadFile | None, File()] = None,
    mothership_file: Annotated[UploadFile | None, File()] = None,
    request: Annotated[str | UploadFile | None, Form()] = None,
    attitude_file: Annotated[UploadFile | None, File()] = None,
) -> AnalysisRequest:
    """Read an upload's parts, then parse them in a worker process under the request's budget.

    This is the dependency of an upload route.

    The parts are documented by :data:`UPLOAD_FORM_SCHEMA` (the route's
    ``openapi_extra={"requestBody": UPLOAD_REQUEST_BODY}``), not by these parameters.
    """
    form = await http_request.form()
    check_form_fields([key for key, _ in form.multi_items()])
    limit = max(settings.max_upload_bytes, settings.max_log_bytes)  # a part may be a log
    mav = await _read(mav_file, limit)
    mothership = await _read(mothership_file, limit)
    attitude = await _read(attitude_file, limit)
    text = await _read_field(request, settings.max_body_bytes)
    sizes = [len(data) for data in (mav, mothership, attitude, text) if data is not None]
    return await run_governed(  # type: ignore[no-any-return]
        http_request, upload_cost(sizes), parse_upload, text, mav, mothership, settings, attitude
    )


def _example_rows(body: str, count: int = 16) -> str:
    """Format the report's trajectories as a data file, on [0, 2 pi], 6 digits.

    ``body`` ``"mav"``: rbar = (cos t, sin 2t, cos 2t) along T, N, B;
    ``"mothership"``: R = (t cos t, t sin 2t, t) in GS x, y, z.
    """
    lines = ["# t T N B" if body == "mav" else "# t x y z"]
    for i in range(count):
        t = 2 * math.pi * i / (count - 1)
        scale = 1.0 if body == "mav" else t
        last = math.cos(2 * t) if body == "mav" else t
        values = (t, scale * math.cos(t), scale * math.sin(2 * t), last)
        lines.append(" ".join(f"{value:.6g}" for value in values))
    return "\n".join(lines) + "\n"


UPLOAD_FORM_SCHEMA: dict[str, Any] = {
    "type": "object",
    "title": "UploadForm",
    "description": (
        "The parts of an upload: at least one data file, and `request` unless both "
        "files are given (it then holds the other body's expressions)."
    ),
    "properties": {
        "mav_file": {
            "type": "string",
            "format": "binary",
            "description": (
                "The MAV's samples: a time column then its T, N, B components (along the "
                "mothership's Frenet frame). Whitespace, comma, semicolon or tab separated; "
                "optional header row; `#` comments; UTF-8; ASCII digits; times strictly "
                "increasing. Or a flight log (PX4 ULog, ArduPilot DataFlash, MAVLink telemetry, "
                "ROS 1 or ROS 2 bag, possibly gzip or zstd), recognised by content: its position."
            ),
        },
        "mothership_file": {
            "type": "string",
            "format": "binary",
            "description": "The mothership's samples: a time column then GS x, y, z; same format.",
        },
        ATTITUDE_FILE: {
            "type": "string",
            "format": "binary",
            "description": (
                'The mothership\'s measured attitude, with "frame": "attitude" in `request`: a '
                "time column then a quaternion (x, y, z, w, body to GS; w first with "
                '"scalar_first": true) or 3-2-1 angles (yaw, pitch, roll, rad); same format '
                "as the data files; or a flight log: its attitude quaternions."
            ),
        },
        REQUEST_FIELD: {
            "type": "string",
            "contentMediaType": "application/json",
            "description": (
                "JSON object: the rest of the `POST /v1/analyses` body (expressions for a "
                'body not uploaded, time, parameters, include, and `"mav": {"fit": ...}` for '
                "an uploaded body; no fit: polynomial, degree auto). A text field (at most "
                "1 MiB) or a file part (UTF-8). May be left out when both files are uploaded. "
                '`"sources": {"attitude_file": {"topic": ..., "start": ..., "stop": ...}}` '
                "chooses what each flight-log part reads."
            ),
            "examples": ['{"mothership": {"position": ["t*cos(t)", "t*sin(2*t)", "t"]}}'],
        },
    },
    "additionalProperties": False,
    # Any two of the three parts: both files, or one file and `request` (a lone
    # file, a lone `request` and an empty form are refused).
    "minProperties": 2,
}
"""The form of the upload routes, as strict as :func:`parse_upload` (OpenAPI component
``UploadForm``): no other field, at least one file, ``request`` unless both files."""

UPLOAD_REQUEST_BODY: dict[str, Any] = {
    "required": True,
    "content": {
        "multipart/form-data": {
            "schema": {"$ref": "#/components/schemas/UploadForm"},
            "encoding": {
                "mav_file": {"contentType": "text/plain"},
                "mothership_file": {"contentType": "text/plain"},
                ATTITUDE_FILE: {"contentType": "text/plain"},
            },
            "examples": {
                "report": {
                    "summary": "The report's MAV as data, fitted with the report's degrees",
                    "value": {
                        "mav_file": _example_rows("mav"),
                        REQUEST_FIELD: (
                            '{"mothership": {"position": ["t*cos(t)", "t*sin(2*t)", "t"]}, '
                            '"mav": {"fit": {"degree": [4, 7, 2]}}}'
                        ),
                    },
                },
                "both_files": {
                    "summary": "Both bodies as data, no request field",
                    "value": {
                        "mav_file": _example_rows("mav"),
                        "mothership_file": _example_rows("mothership"),
                    },
                },
            },
        }
    },
}
"""The request body of the upload routes (their ``openapi_extra``), with examples."""
