"""The catalogue of problem types: every ``type`` URI the service answers.

Each :class:`ProblemKind` is declared once here with its status, title and
meaning; :data:`PROBLEM_KINDS` lists those with their own URI, for the
OpenAPI document.  Which core error becomes which kind is decided in
:mod:`unsteady_frames.service.errors.table`.
"""

from __future__ import annotations

from dataclasses import dataclass

PROBLEM_TYPE_BASE = "https://unsteady-frames.dev/problems/"
"""Prefix of every problem ``type`` URI (the slug follows it)."""


@dataclass(frozen=True)
class ProblemKind:
    """One documented problem type: its URI slug, HTTP status, title and meaning.

    ``slug`` is None for plain HTTP errors (``about:blank``); ``meaning`` is the
    sentence the OpenAPI document shows for the type.
    """

    slug: str | None
    status: int
    title: str
    meaning: str

    @property
    def type(self) -> str:
        """Return the problem's ``type`` URI (``about:blank`` for plain HTTP errors)."""
        return "about:blank" if self.slug is None else PROBLEM_TYPE_BASE + self.slug


MALFORMED_JSON = ProblemKind(
    "malformed-json",
    400,
    "Malformed JSON body",
    "JSON that does not parse (the body, or an upload's `request` field): a syntax error, "
    "invalid UTF-8, nesting deeper than 1024, a number beyond a double; `line` and `column`.",
)
EMPTY_BODY = ProblemKind(
    "empty-body",
    400,
    "Empty request body",
    "The request has no body (after decoding its Content-Encoding); the operation needs one.",
)
UNDECODABLE_BODY = ProblemKind(
    "undecodable-body",
    400,
    "Undecodable request body",
    "The body is not a valid stream of its Content-Encoding (gzip or zstd): corrupt, cut "
    "short or followed by other data.",
)
VALIDATION = ProblemKind(
    "validation-error",
    422,
    "Request validation failed",
    "The body does not match the schema or exceeds a limit (samples, expression length).",
)
INVALID_EXPRESSION = ProblemKind(
    "invalid-expression",
    422,
    "Invalid trajectory expression",
    "An expression could not be parsed or uses something not allowed; `column` points at it.",
)
INVALID_TIME_GRID = ProblemKind(
    "invalid-time-grid",
    422,
    "Invalid time grid",
    "The times are not finite or not strictly increasing.",
)
NO_USABLE_SAMPLE = ProblemKind(
    "no-usable-sample",
    422,
    "No usable sample",
    "The mothership's frame is undefined at every sample (it stops or moves straight).",
)
INVALID_DATA = ProblemKind(
    "invalid-data",
    422,
    "Invalid trajectory data",
    "Sampled trajectory data could not be read or fitted; `line` and `column` point at it.",
)
INVALID_FRAME = ProblemKind(
    "invalid-frame",
    422,
    "Unusable frame",
    "The request's `frame` cannot be built: an up vector or initial normal of zero or "
    "along the track, attitude samples missing or given twice, an integration over budget.",
)
NON_FINITE_RESULT = ProblemKind(
    "non-finite-result",
    422,
    "Non-finite result",
    "The trajectories are not finite at any sample of the grid (they overflow, e.g. "
    "exp(1000), divide by zero or leave a function's domain), or a result overflows.",
)
UNPROCESSABLE = ProblemKind(
    "analysis-failed", 422, "Analysis failed", "The core rejected the input for another reason."
)
BODY_TOO_LARGE = ProblemKind(
    "body-too-large",
    413,
    "Request body too large",
    "The body exceeds UNSTEADY_FRAMES_MAX_BODY_BYTES (a multipart upload: twice the larger "
    "of UNSTEADY_FRAMES_MAX_UPLOAD_BYTES and UNSTEADY_FRAMES_MAX_LOG_BYTES, plus "
    "UNSTEADY_FRAMES_MAX_BODY_BYTES), sent or once "
    "decoded from gzip or zstd; nothing was parsed.",
)
FILE_TOO_LARGE = ProblemKind(
    "file-too-large",
    413,
    "Uploaded file too large",
    "An uploaded file exceeds UNSTEADY_FRAMES_MAX_UPLOAD_BYTES (a flight log: "
    "UNSTEADY_FRAMES_MAX_LOG_BYTES); `field` names it.",
)
UNSUPPORTED_MEDIA_TYPE = ProblemKind(
    "unsupported-media-type",
    415,
    "Unsupported media type",
    "The body is not sent as application/json (uploads: multipart/form-data), its JSON "
    "declares a charset other than UTF-8, or its Content-Encoding is not gzip or zstd.",
)
NOT_ACCEPTABLE = ProblemKind(
    "not-acceptable",
    406,
    "Not acceptable",
    "The Accept header allows none of the offered media types (an analysis: "
    "application/json, text/csv, application/vnd.apache.arrow.stream; a figure without "
    "`format`: image/png, image/svg+xml).",
)
FIGURE_NEEDS_DATA = ProblemKind(
    "figure-needs-data",
    422,
    "Figure needs data input",
    "The `fit` figure draws data and its fit; an analysis of expressions has neither.",
)
COMPUTATION_TOO_LARGE = ProblemKind(
    "computation-too-large",
    422,
    "Computation too large",
    "The request's cost, known before the work, is over a limit (estimated memory "
    "against UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB, the size of an expression's "
    "derivatives, the work of a fit); `field` names what to reduce.",
)
COMPUTATION_TIMEOUT = ProblemKind(
    "computation-timeout",
    503,
    "Computation timed out",
    "The request's work ran past UNSTEADY_FRAMES_REQUEST_TIMEOUT_S and was stopped; "
    "`Retry-After` says when to try again (or ask for less).",
)
SERVER_BUSY = ProblemKind(
    "server-busy",
    503,
    "Server busy",
    "Every computation slot and queue place is taken (UNSTEADY_FRAMES_MAX_CONCURRENT, "
    "UNSTEADY_FRAMES_QUEUE_SIZE), or the server is shutting down; retry after `Retry-After`.",
)
NOT_READY = ProblemKind(
    "not-ready", 503, "Service not ready", "The warm-up analysis has not finished (or failed)."
)
INTERNAL = ProblemKind(
    None, 500, "Internal Server Error", "A bug; the body hides it, the log has the request id."
)
HTTP_ERROR = ProblemKind(
    None, 400, "HTTP error", "Plain HTTP errors (404, 405); the title is the status phrase."
)

PROBLEM_KINDS: tuple[ProblemKind, ...] = (
    MALFORMED_JSON,
    EMPTY_BODY,
    UNDECODABLE_BODY,
    VALIDATION,
    INVALID_EXPRESSION,
    INVALID_TIME_GRID,
    NO_USABLE_SAMPLE,
    INVALID_DATA,
    INVALID_FRAME,
    NON_FINITE_RESULT,
    UNPROCESSABLE,
    BODY_TOO_LARGE,
    FILE_TOO_LARGE,
    UNSUPPORTED_MEDIA_TYPE,
    NOT_ACCEPTABLE,
    FIGURE_NEEDS_DATA,
    COMPUTATION_TOO_LARGE,
    COMPUTATION_TIMEOUT,
    SERVER_BUSY,
    NOT_READY,
)
"""Every problem type with its own URI (``about:blank`` ones are plain HTTP)."""
