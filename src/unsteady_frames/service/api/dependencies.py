"""FastAPI dependencies shared by the routes (all ``async``: no thread-pool hop)."""

from __future__ import annotations

from typing import NamedTuple

from fastapi import Request

from unsteady_frames.service.errors.catalogue import NOT_ACCEPTABLE, UNSUPPORTED_MEDIA_TYPE
from unsteady_frames.service.errors.problem import ApiProblem, FieldError
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.negotiation import OFFERED, choose_media_type


async def app_settings(request: Request) -> Settings:
    """Return the settings the app was built with."""
    settings = request.app.state.settings
    assert isinstance(settings, Settings)
    return settings


async def require_json_body(request: Request) -> None:
    """415 unless the body is declared ``application/json`` (or ``+json``)."""
    declared = request.headers.get("content-type", "")
    media = declared.split(";")[0].strip().lower()
    kind, _, subtype = media.partition("/")
    if kind == "application" and (subtype == "json" or subtype.endswith("+json")):
        return
    what = f"'{declared}'" if declared else "no Content-Type"
    message = f"Expected Content-Type application/json; got {what}."
    raise ApiProblem(UNSUPPORTED_MEDIA_TYPE, message, [FieldError("header.content-type", message)])


async def require_multipart_body(request: Request) -> None:
    """415 unless the body is declared ``multipart/form-data`` (an upload)."""
    declared = request.headers.get("content-type", "")
    if declared.split(";")[0].strip().lower() == "multipart/form-data":
        return
    what = f"'{declared}'" if declared else "no Content-Type"
    message = f"Expected Content-Type multipart/form-data (an upload); got {what}."
    raise ApiProblem(UNSUPPORTED_MEDIA_TYPE, message, [FieldError("header.content-type", message)])


async def response_media_type(request: Request) -> str:
    """JSON, CSV or Arrow, from the ``Accept`` header; 406 when it allows none."""
    accept = request.headers.get("accept")
    media = choose_media_type(accept)
    if media is None:
        message = f"Accept '{accept}' allows none of {', '.join(OFFERED)}."
        raise ApiProblem(NOT_ACCEPTABLE, message, [FieldError("header.accept", message)])
    return media


class JsonAnswerContext(NamedTuple):
    """What a JSON-bodied computing route needs besides its body (:func:`json_answer_context`)."""

    media_type: str
    settings: Settings


async def json_answer_context(request: Request) -> JsonAnswerContext:
    """415 unless the body is JSON, then 406 unless ``Accept`` allows an encoding.

    :func:`require_json_body`, :func:`response_media_type` and
    :func:`app_settings` as one dependency, in that order: FastAPI spends
    about 11 us of CPU on each dependency of a request, and ``POST
    /v1/analyses`` is the route small requests take.
    """
    await require_json_body(request)
    media_type = await response_media_type(request)
    return JsonAnswerContext(media_type, await app_settings(request))
