"""Pure ASGI middleware: request ids, the body-size limit and decoding, the last-resort 500.

Order (outermost first): :class:`RequestContextMiddleware`, then
:class:`BodySizeLimitMiddleware`, then the FastAPI app.  So a 413 or 500 also
carries the ``X-Request-ID`` header, and the body limit holds before FastAPI
parses anything.
"""

from __future__ import annotations

import re
import time
import uuid

from starlette.datastructures import MutableHeaders
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from unsteady_frames.service.api.body_encoding import (
    DecodedTooLargeError,
    UndecodableBodyError,
    UnsupportedEncodingError,
    content_coding,
    decode_body,
)
from unsteady_frames.service.errors.catalogue import (
    BODY_TOO_LARGE,
    INTERNAL,
    UNDECODABLE_BODY,
    UNSUPPORTED_MEDIA_TYPE,
    ProblemKind,
)
from unsteady_frames.service.errors.problem import FieldError
from unsteady_frames.service.errors.response import REQUEST_ID_KEY, problem_response
from unsteady_frames.service.execution.governed import STARTED_KEY
from unsteady_frames.service.ops.asgi import HttpMiddleware
from unsteady_frames.service.ops.log_format import REQUEST_ID
from unsteady_frames.service.ops.logger import logger
from unsteady_frames.service.ops.settings import MULTIPART_OVERHEAD_BYTES

REQUEST_ID_HEADER = "X-Request-ID"
_CLIENT_ID = re.compile(r"[A-Za-z0-9._:-]{1,128}")


def _header(scope: Scope, name: bytes) -> str | None:
    for key, value in scope.get("headers", ()):
        if key.lower() == name:
            return str(value.decode("latin-1"))
    return None


class RequestContextMiddleware(HttpMiddleware):
    """Give each request an id and its start time, and answer crashes.

    The id is echoed in ``X-Request-ID``; every answer gets
    ``X-Content-Type-Options: nosniff``.

    A client-sent ``X-Request-ID`` (up to 128 characters of ``[A-Za-z0-9._:-]``)
    is kept, so ids can be traced across services; otherwise a random one is
    made.  An exception no handler caught is logged with the id and answered
    with a 500 problem body that names only the id.
    """

    async def serve(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve the request with its id and start time, and answer a crash with a 500 problem."""
        sent = _header(scope, b"x-request-id")
        request_id = sent if sent and _CLIENT_ID.fullmatch(sent) else uuid.uuid4().hex
        scope[REQUEST_ID_KEY] = request_id
        scope[STARTED_KEY] = time.monotonic()
        token = REQUEST_ID.set(request_id)  # on every log line of this request
        started = False

        async def send_with_id(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
                headers = MutableHeaders(scope=message)
                headers[REQUEST_ID_HEADER] = request_id
                headers["X-Content-Type-Options"] = "nosniff"
            await send(message)

        try:
            await self.app(scope, receive, send_with_id)
        except Exception:
            logger.exception(
                "unexpected error, request_id=%s %s %s",
                request_id,
                scope.get("method"),
                scope.get("path"),
            )
            if started:  # too late for a problem body; the server drops the connection
                raise
            response = problem_response(
                scope,
                INTERNAL,
                f"An unexpected error occurred. Quote request id {request_id} to report it.",
            )
            await response(scope, receive, send_with_id)
        finally:
            REQUEST_ID.reset(token)


def is_multipart(scope: Scope) -> bool:
    """Whether the request declares a ``multipart/form-data`` body (an upload)."""
    declared = _header(scope, b"content-type") or ""
    return declared.split(";")[0].strip().lower() == "multipart/form-data"


class BodySizeLimitMiddleware(HttpMiddleware):
    """Reject bodies over the limit with 413, before anything parses them.

    The limit is ``max_body_bytes``, or ``max_multipart_bytes`` for a
    ``multipart/form-data`` upload (large enough for its files to reach the
    route, which checks each against its own limit and names the file).  A
    declared ``Content-Length`` over the limit is answered at once, without
    reading; otherwise the body is read chunk by chunk, counting, and the
    request is refused as soon as the count passes the limit (chunked uploads
    and lying clients included).  An accepted body is handed on unchanged,
    or decoded when sent with ``Content-Encoding: gzip`` or ``zstd``
    (:mod:`unsteady_frames.service.api.body_encoding`): the same limit holds for the
    decoded size (413), an undecodable stream is 400 ``undecodable-body``,
    another coding 415 before the body is read (if the headers
    announce one; without a body the header is moot).
    """

    def __init__(
        self, app: ASGIApp, max_body_bytes: int, max_multipart_bytes: int | None = None
    ) -> None:
        super().__init__(app)
        self.max_body_bytes = max_body_bytes
        self.max_multipart_bytes = max_multipart_bytes or max_body_bytes

    async def serve(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve the request if its body fits the limit, else answer 413."""
        multipart = is_multipart(scope)
        limit = self.max_multipart_bytes if multipart else self.max_body_bytes
        try:
            coding = content_coding(_header(scope, b"content-encoding"))
        except UnsupportedEncodingError as exc:
            if _declares_body(scope):
                await _refuse(scope, receive, send, UNSUPPORTED_MEDIA_TYPE, str(exc))
                return
            coding = None  # nothing is encoded: the header is moot
        declared = _header(scope, b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > limit:
            what = f"The body is {int(declared)} bytes"
            await self._reject(scope, receive, send, what, multipart)
            return
        body = bytearray()
        while True:
            message = await receive()
            if message["type"] != "http.request":  # the client went away
                return
            body += message.get("body", b"")
            if len(body) > limit:
                what = f"The body is over {limit} bytes"
                await self._reject(scope, receive, send, what, multipart)
                return
            if not message.get("more_body", False):
                break
        if coding is not None and body:
            try:
                body = bytearray(decode_body(bytes(body), coding, limit))
            except DecodedTooLargeError as exc:
                await self._reject(scope, receive, send, str(exc), multipart)
                return
            except UndecodableBodyError as exc:
                await _refuse(scope, receive, send, UNDECODABLE_BODY, str(exc))
                return
            _declare_decoded(scope, len(body))
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if replayed:
                return await receive()
            replayed = True
            return {"type": "http.request", "body": bytes(body), "more_body": False}

        await self.app(scope, replay, send)

    async def _reject(
        self, scope: Scope, receive: Receive, send: Send, what: str, multipart: bool
    ) -> None:
        if multipart:
            message = (
                f"{what}; the limit of a multipart upload is {self.max_multipart_bytes} "
                "(twice the larger of UNSTEADY_FRAMES_MAX_UPLOAD_BYTES and "
                "UNSTEADY_FRAMES_MAX_LOG_BYTES, plus UNSTEADY_FRAMES_MAX_BODY_BYTES "
                f"and {MULTIPART_OVERHEAD_BYTES} bytes for the framing)."
            )
        else:
            message = (
                f"{what}; the limit is {self.max_body_bytes} (UNSTEADY_FRAMES_MAX_BODY_BYTES)."
            )
        await _refuse(scope, receive, send, BODY_TOO_LARGE, message)


async def _refuse(
    scope: Scope, receive: Receive, send: Send, kind: ProblemKind, message: str
) -> None:
    """Answer a body the middleware refuses, and close the connection (the rest is unread)."""
    field = "header.content-encoding" if kind is UNSUPPORTED_MEDIA_TYPE else "body"
    response = problem_response(
        scope, kind, message, [FieldError(field, message)], headers={"Connection": "close"}
    )
    await response(scope, receive, send)


def _declares_body(scope: Scope) -> bool:
    """Tell whether the request's headers announce a body (a length over 0, or chunks)."""
    length = _header(scope, b"content-length")
    chunked = _header(scope, b"transfer-encoding") is not None
    return chunked or (length is not None and length.strip() not in ("", "0"))


def _declare_decoded(scope: Scope, size: int) -> None:
    """Make the headers describe the decoded body: no ``Content-Encoding``, its length."""
    kept = [
        (key, value)
        for key, value in scope["headers"]
        if key.lower() not in (b"content-encoding", b"content-length")
    ]
    scope["headers"] = [*kept, (b"content-length", str(size).encode("ascii"))]
