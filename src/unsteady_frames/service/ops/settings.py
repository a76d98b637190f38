"""Service configuration, read from environment variables.

Every setting is an environment variable with the prefix ``UNSTEADY_FRAMES_``
(``UNSTEADY_FRAMES_MAX_SAMPLES=5000``).  The README's configuration table
lists them; keep the two in step.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path
from typing import Literal

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

LogLevel = Literal["critical", "error", "warning", "info", "debug", "trace"]
LogFormat = Literal["text", "json"]


class Settings(BaseSettings):
    """Limits of one request and how the server runs.

    The limits are checked before any array is allocated: the body size by a
    middleware (413), samples, expression length and data rows by the request
    schema and again by :func:`unsteady_frames.service.compute.analysis.run_analysis` (422), the
    size of
    an uploaded file by :func:`unsteady_frames.service.inputs.uploads.parse_upload` (413) before it
    is decoded.  A multipart upload may be up to :attr:`max_multipart_bytes`.
    """

    model_config = SettingsConfigDict(env_prefix="UNSTEADY_FRAMES_", frozen=True)

    max_samples: int = Field(
        default=100_000, ge=1, description="Most time samples one request may ask for."
    )
    max_expression_length: int = Field(
        default=1000, ge=1, description="Most characters in one trajectory expression."
    )
    max_body_bytes: int = Field(
        default=2_000_000, ge=1, description="Largest request body accepted, in bytes."
    )
    max_upload_bytes: int = Field(
        default=2_000_000, ge=1, description="Largest uploaded data file accepted, in bytes."
    )
    max_log_bytes: int = Field(
        default=64 * 1024 * 1024,
        ge=1,
        description="Largest uploaded flight log accepted (compressed or not), in bytes.",
    )
    max_data_rows: int = Field(
        default=100_000,
        ge=2,
        description="Most samples of one body's data (file rows or inline samples).",
    )
    host: str = Field(default="127.0.0.1", description="Interface the console script binds.")
    port: int = Field(
        default=8000, ge=0, le=65535, description="TCP port the console script binds."
    )
    port_file: Path | None = Field(
        default=None,
        description="File where the console script records the host and port it serves "
        "(read by the container's health check, "
        "python -m unsteady_frames.service.cli.healthcheck).",
    )
    workers: int = Field(default=1, ge=1, description="Uvicorn worker processes.")
    log_level: LogLevel = Field(default="info", description="Uvicorn and application log level.")
    access_log: bool = Field(
        default=True, description="Write one uvicorn access-log line per request."
    )
    request_timeout_s: float = Field(
        default=10.0,
        gt=0,
        description=(
            "Wall-clock budget of one request, from its arrival to its answer's body "
            "(queue, parse, differentiation, fits, analysis, figure); past it the work is "
            "stopped and the answer is 503 computation-timeout."
        ),
    )
    max_request_memory_mb: float = Field(
        default=512.0,
        gt=0,
        description="Largest estimated memory of one request (MB); above it 422.",
    )
    max_concurrent: int | None = Field(
        default=None,
        ge=1,
        description=(
            "Heavy requests computed at once per uvicorn worker (default: the cores divided "
            "by the uvicorn workers, at least 1)."
        ),
    )
    queue_size: int = Field(
        default=16,
        ge=0,
        description=(
            "Heavy requests waiting for a computation slot (light ones: four times as many); "
            "beyond it 503 server-busy."
        ),
    )
    max_spool_mb: float = Field(
        default=512.0,
        gt=0,
        description=(
            "Most bytes (MB) of spooled answers on disk at once, being written or streamed; "
            "beyond it a request whose answer would be spooled is 503 server-busy."
        ),
    )
    min_send_bytes_per_s: float = Field(
        default=262_144.0,
        ge=0,
        description=(
            "Slowest a client may read a spooled answer, in bytes per second on average after "
            "the grace period; a slower one is disconnected and its spool file freed (0: off)."
        ),
    )
    send_grace_s: float = Field(
        default=10.0,
        ge=0,
        description="Seconds a spooled answer may take before the minimum send rate applies.",
    )
    max_header_bytes: int = Field(
        default=16_384,
        ge=1024,
        description="Largest request line plus headers, in bytes; above it 431.",
    )
    header_timeout_s: float = Field(
        default=10.0,
        gt=0,
        description="Time a client has to send a request's line and headers; then 408.",
    )
    body_timeout_s: float = Field(
        default=5.0,
        gt=0,
        description=(
            "Time a client has to send a request's body after its headers, plus one second "
            "for every UNSTEADY_FRAMES_BODY_MIN_BYTES_PER_S bytes sent; then 408 and the "
            "connection is closed."
        ),
    )
    body_min_bytes_per_s: int = Field(
        default=65_536,
        ge=1,
        description=(
            "Slowest rate at which a body may arrive (bytes per second) once its "
            "UNSTEADY_FRAMES_BODY_TIMEOUT_S is spent."
        ),
    )
    shutdown_timeout_s: float = Field(
        default=10.0,
        ge=0,
        description="On SIGTERM, how long in-flight requests may finish before they are stopped.",
    )

    @property
    def concurrency(self) -> int:
        """Heavy requests at once: ``max_concurrent``, or the cores per uvicorn worker."""
        if self.max_concurrent is not None:
            return self.max_concurrent
        return max(1, (os.cpu_count() or 1) // self.workers)

    cors_origins: str = Field(
        default="",
        description=(
            "Origins allowed to call the API from a browser, comma-separated "
            "(https://app.example.org,http://localhost:3000; * for any); empty: none."
        ),
    )
    log_format: LogFormat = Field(
        default="text",
        description="text (uvicorn's lines) or json (one JSON object per line, with request_id).",
    )

    @property
    def cors_origin_list(self) -> list[str]:
        """:attr:`cors_origins` split at commas, blanks dropped."""
        return [origin.strip() for origin in self.cors_origins.split(",") if origin.strip()]

    @property
    def max_multipart_bytes(self) -> int:
        """Largest multipart body: two files, the ``request`` field and the framing.

        ``2 * max(max_upload_bytes, max_log_bytes) + max_body_bytes +
        MULTIPART_OVERHEAD_BYTES``, so that a file (a data file or a flight log) over its own
        limit reaches the route, which names it.
        """
        largest = max(self.max_upload_bytes, self.max_log_bytes)
        return 2 * largest + self.max_body_bytes + MULTIPART_OVERHEAD_BYTES


MULTIPART_OVERHEAD_BYTES = 65_536
"""Allowance for the boundaries and part headers of a multipart upload."""


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """Return the settings of this process, read from the environment once."""
    return Settings()
