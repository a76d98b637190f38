"""Log lines, as uvicorn writes them or as JSON (``UNSTEADY_FRAMES_LOG_FORMAT=json``).

The request id of the request being served lives in :data:`REQUEST_ID` (set by
:class:`~unsteady_frames.service.api.middleware.RequestContextMiddleware`); :class:`RequestIdFilter`
puts it on every log record as ``request_id`` (``None`` outside a request), so
that every line of a request, uvicorn's access line included, names it.  In
JSON, an access line also carries ``method``, ``path``, ``status`` and
``client`` as fields.
"""

from __future__ import annotations

import copy
import logging
from contextvars import ContextVar
from typing import Any

from pythonjsonlogger.core import RESERVED_ATTRS
from pythonjsonlogger.json import JsonFormatter
from uvicorn.config import LOG_LEVELS, LOGGING_CONFIG

REQUEST_ID: ContextVar[str | None] = ContextVar("unsteady_frames_request_id", default=None)
"""The id of the request this task or thread serves."""

APP_LOGGER = "unsteady_frames"
JSON_FIELDS = "%(levelname)s %(name)s %(message)s"
"""The fields of every JSON line, after ``time`` (ISO 8601, UTC), plus
``request_id`` and any ``extra``."""


class JsonLineFormatter(JsonFormatter):
    """python-json-logger's formatter, without uvicorn's ``color_message`` duplicate."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("reserved_attrs", [*RESERVED_ATTRS, "color_message"])
        super().__init__(*args, **kwargs)


class RequestIdFilter(logging.Filter):
    """Adds ``request_id`` to each record, and an access line's parts as fields."""

    def filter(self, record: logging.LogRecord) -> bool:
        """Add the request id and an access line's fields to ``record``; keep it."""
        if not hasattr(record, "request_id"):
            record.request_id = REQUEST_ID.get()
        if record.name == "uvicorn.access" and isinstance(record.args, tuple):
            if len(record.args) == 5:
                client, method, path, _version, status = record.args
                record.client = client
                record.method = method
                record.path = path
                record.status = status
        return True


def log_config(level: str, fmt: str = "text") -> dict[str, Any]:
    """Uvicorn's logging configuration plus the service's logger, text or JSON.

    Every handler gets :class:`RequestIdFilter`; with ``fmt="json"`` both of
    uvicorn's formatters become :class:`JsonLineFormatter`, one object per line.
    """
    config = copy.deepcopy(LOGGING_CONFIG)
    config["filters"] = {"request_id": {"()": f"{__name__}.RequestIdFilter"}}
    for handler in config["handlers"].values():
        handler["filters"] = ["request_id"]
    config["loggers"][APP_LOGGER] = {
        "handlers": ["default"],
        "level": LOG_LEVELS[level],
        "propagate": False,
    }
    if fmt == "json":
        json_formatter = {
            "()": f"{__name__}.JsonLineFormatter",
            "fmt": JSON_FIELDS,
            "rename_fields": {"levelname": "level", "name": "logger"},
            "timestamp": "time",
        }
        config["formatters"] = {"default": json_formatter, "access": dict(json_formatter)}
    return config
