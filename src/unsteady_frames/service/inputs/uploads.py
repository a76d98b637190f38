"""Data files uploaded as ``multipart/form-data``, turned into an :class:`AnalysisRequest`.

An upload has up to three parts:

- ``mav_file``, ``mothership_file``: columnar text, one sample a row, the time
  then three components (the MAV's along the mothership's T, N, B; the
  mothership's GS x, y, z).  The format is :mod:`unsteady_frames.core.columnar`'s: whitespace,
  comma, semicolon or tab separated, an optional header row, ``#`` comments,
  UTF-8, times strictly increasing (never sorted).  At least one file (this
  one or ``attitude_file``).
- ``attitude_file``: the mothership's measured attitude for ``"frame":
  "attitude"``, the time then a quaternion (4 columns) or 3-2-1 angles (3),
  with the same rules; read when the analysis runs.
- any of the three may instead hold a flight log (PX4 ULog, DataFlash, tlog, ROS bag, or a gzip
  or zstd of one), recognised by its first bytes (:mod:`~.log_parts`): its positions (m, ground
  axes) for a body, its quaternions for the attitude frame; held to ``max_log_bytes``.
- ``request``: a text field (or a file part) holding the rest of the JSON body of
  ``POST /v1/analyses``: expressions for a body not uploaded, ``time``,
  ``parameters``, ``include``, and ``"mav": {"fit": {...}}`` for an uploaded
  body (no fit given: polynomial, degree ``auto``).  May be left out when
  both bodies are uploaded.  Its ``sources`` (:class:`~.schemas.log_sources.LogSources`),
  taken out before the rest is validated, chooses per log part the topic, fields and window.

:func:`parse_upload` does the work on bytes (a plain function, run in a
worker process); the upload routes' FastAPI dependency, which declares the parts
and reads them, is :func:`unsteady_frames.service.api.upload_form.upload_request`.

Errors name the part: ``mav_file`` with the 1-based ``line`` and ``column``
(the cell: 1 the time, 2 to 4 the components) of the bad cell or row;
``request`` with the line and column of a JSON syntax error, or
``request.<path>`` for a schema error inside it.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.errors import DataError
from unsteady_frames.core.samples import Samples, validate_samples
from unsteady_frames.service.errors.catalogue import INVALID_DATA, MALFORMED_JSON, VALIDATION
from unsteady_frames.service.errors.problem import ApiProblem, FieldError, summarize
from unsteady_frames.service.inputs.frames import ATTITUDE_FILE
from unsteady_frames.service.inputs.json_body import parse_json_field
from unsteady_frames.service.inputs.limit_checks import check_upload_sizes
from unsteady_frames.service.inputs.log_parts import describe, is_log, read_log_part
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.bodies import SamplesInput
from unsteady_frames.service.schemas.frames import AttitudeFrameInput, FrameInput
from unsteady_frames.service.schemas.log_sources import LogSourceInput, LogSources
from unsteady_frames.service.schemas.requests import AnalysisRequest
from unsteady_frames.service.schemas.validation import validation_errors

REQUEST_FIELD = "request"
"""The form field holding the JSON body without the uploaded data."""

SOURCES_FIELD = "sources"
"""The key of ``request`` choosing, per log part, its topic, fields and window."""

UPLOAD_FIELDS: dict[str, str] = {"mav": "mav_file", "mothership": "mothership_file"}
"""Body of the request -> the form field of its data file."""

_KINDS = {"mothership": "mothership's", "mav": "MAV's"}


def parse_upload(
    request_field: str | bytes | None,
    mav_file: bytes | None,
    mothership_file: bytes | None,
    settings: Settings,
    attitude_file: bytes | None = None,
) -> AnalysisRequest:
    """Read the uploaded files and the ``request`` field into one request.

    Parameters
    ----------
    request_field : str, bytes or None
        JSON object: the analysis body without the uploaded bodies' data;
        bytes (a file part) must be UTF-8.  None or blank counts as ``{}``.
    mav_file, mothership_file : bytes or None
        The files' content; None when not uploaded.  Only the first
        ``settings.max_upload_bytes + 1`` bytes are needed to tell a file is
        too large.
    settings : Settings
        ``max_upload_bytes``, ``max_data_rows`` and ``max_body_bytes`` (the
        ``request`` field's size).
    attitude_file : bytes or None
        The mothership's measured attitude (time plus 4 quaternion or 3 angle
        columns), for ``"frame": "attitude"``; read with the data files' rules
        when the analysis runs (:func:`unsteady_frames.service.inputs.frames.frame_spec`).

    Returns
    -------
    AnalysisRequest
        Each uploaded body has ``samples`` (with ``source`` the form field)
        and its ``fit`` from ``request`` (or none: the default fit).

    Raises
    ------
    ApiProblem
        413 ``file-too-large`` naming the file; 400 ``malformed-json`` naming
        ``request`` with the line and column; 422 ``invalid-data`` naming each
        bad file with the line and column; 422 ``validation-error`` for no
        file, a body given both ways, or a schema error (``request.<path>``).
    """
    files = {
        body: data
        for body, data in (("mothership", mothership_file), ("mav", mav_file))
        if data is not None
    }
    sized = {UPLOAD_FIELDS[body]: len(data) for body, data in files.items()}
    if attitude_file is not None:
        sized[ATTITUDE_FILE] = len(attitude_file)
    logs = {name: data for name, data in _parts(files, attitude_file).items() if is_log(data)}
    request_size = None if request_field is None else len(request_field)
    check_upload_sizes(sized, REQUEST_FIELD, request_size, settings, frozenset(logs))
    payload = _request_object(request_field)
    sources = _sources(payload.pop(SOURCES_FIELD, None), logs)
    issues = _conflicts(payload, files, attitude=attitude_file is not None)
    if issues:
        raise ApiProblem(VALIDATION, summarize(issues), issues)
    merged = dict(payload)
    bad: list[FieldError] = []
    for body, data in files.items():
        name = UPLOAD_FIELDS[body]
        try:
            samples, log = _body_samples(data, name, name in logs, sources.get(name), settings)
        except DataError as exc:
            bad.append(FieldError(name, exc.message, exc.column, exc.line))
            continue
        given = payload.get(body) or {}
        merged[body] = {**given, "samples": SamplesInput.from_file(samples, name, log)}
    if bad:
        raise ApiProblem(INVALID_DATA, summarize(bad), bad)
    try:
        request = AnalysisRequest.model_validate(merged)
    except ValidationError as exc:
        issues = validation_errors(exc.errors(), prefix=(REQUEST_FIELD,))
        raise ApiProblem(VALIDATION, summarize(issues), issues) from None
    if attitude_file is None:
        return request
    frame = _with_attitude(request.frame, attitude_file)
    if ATTITUDE_FILE in logs:
        frame = _attitude_log(frame, attitude_file, sources.get(ATTITUDE_FILE), settings)
    return request.model_copy(update={"frame": frame})


def _parts(files: dict[str, bytes], attitude_file: bytes | None) -> dict[str, bytes]:
    """Return every uploaded file by its form field."""
    parts = {UPLOAD_FIELDS[body]: data for body, data in files.items()}
    if attitude_file is not None:
        parts[ATTITUDE_FILE] = attitude_file
    return parts


def _sources(value: Any, logs: dict[str, bytes]) -> dict[str, LogSourceInput]:
    """Validate ``request.sources``; 422 naming ``request.sources.<part>...`` when wrong."""
    if value is None:
        return {}
    try:
        given = LogSources.model_validate(value).given()
    except ValidationError as exc:
        issues = validation_errors(exc.errors(), prefix=(REQUEST_FIELD, SOURCES_FIELD))
        raise ApiProblem(VALIDATION, summarize(issues), issues) from None
    issues = [
        FieldError(
            f"{REQUEST_FIELD}.{SOURCES_FIELD}.{name}",
            f"{name} is not a flight log (or not uploaded); a source applies to a log part only",
        )
        for name in given
        if name not in logs
    ]
    if issues:
        raise ApiProblem(VALIDATION, summarize(issues), issues)
    return given


def _body_samples(
    data: bytes, name: str, log: bool, source: LogSourceInput | None, settings: Settings
) -> tuple[Samples, dict[str, Any] | None]:
    """Read a body's file: a flight log's positions (m, ground axes) and origin, else text."""
    if not log:
        samples = read_columnar(
            data, max_bytes=settings.max_upload_bytes, max_rows=settings.max_data_rows
        )
        return samples, None
    series = read_log_part(data, name, "position", source, max_bytes=settings.max_log_bytes)
    samples = validate_samples(series.t, series.values, max_rows=settings.max_data_rows)
    return samples, describe(series)


def _attitude_log(
    frame: AttitudeFrameInput, data: bytes, source: LogSourceInput | None, settings: Settings
) -> AttitudeFrameInput:
    """Return the frame holding the log's quaternions (``wxyz``, body to ground); 422 if unread."""
    try:
        series = read_log_part(
            data, ATTITUDE_FILE, "attitude", source, max_bytes=settings.max_log_bytes
        )
    except DataError as exc:
        issue = FieldError(ATTITUDE_FILE, exc.message, exc.column, exc.line)
        raise ApiProblem(INVALID_DATA, summarize([issue]), [issue]) from None
    return frame.with_log(series)


def _with_attitude(frame: FrameInput | None, data: bytes) -> AttitudeFrameInput:
    """Return the request's attitude frame holding the uploaded samples; 422 for another kind."""
    if frame == "attitude":
        return AttitudeFrameInput.model_validate({"kind": "attitude"}).with_file(data)
    if isinstance(frame, AttitudeFrameInput):
        if frame.quaternions is not None or frame.euler_321 is not None:
            issue = FieldError(
                f"{REQUEST_FIELD}.frame",
                f"{ATTITUDE_FILE} gives the attitude samples; leave quaternions and "
                f"euler_321 out of {REQUEST_FIELD} (or the file out of the upload)",
            )
            raise ApiProblem(VALIDATION, summarize([issue]), [issue])
        return frame.with_file(data)
    issue = FieldError(
        f"{REQUEST_FIELD}.frame",
        f'{ATTITUDE_FILE} needs "frame": "attitude" (or {{"kind": "attitude", ...}}) in '
        f"{REQUEST_FIELD}",
    )
    raise ApiProblem(VALIDATION, summarize([issue]), [issue])


def _request_object(field: str | bytes | None) -> dict[str, Any]:
    """Parse the ``request`` field as a dict; 400 with line and column when it is not JSON."""
    text = _decode_request(field) if isinstance(field, bytes) else field
    if text is None or not text.strip():
        return {}
    value = parse_json_field(text, REQUEST_FIELD)
    if not isinstance(value, dict):
        issue = FieldError(
            REQUEST_FIELD, f"Expected a JSON object; got {_json_kind(value)}", column=1, line=1
        )
        raise ApiProblem(VALIDATION, summarize([issue]), [issue])
    return value


def _decode_request(raw: bytes) -> str:
    """Decode a ``request`` sent as a file part (UTF-8, a BOM allowed)."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        issue = FieldError(
            REQUEST_FIELD,
            f"expected UTF-8 JSON, got byte 0x{raw[exc.start]:02x} at byte offset {exc.start}",
            line=line,
        )
        raise ApiProblem(MALFORMED_JSON, summarize([issue]), [issue]) from None


def _json_kind(value: Any) -> str:
    kinds = {list: "an array", str: "a string", bool: "a boolean", type(None): "null"}
    return kinds.get(type(value), "a number")


def _conflicts(
    payload: dict[str, Any], files: dict[str, bytes], *, attitude: bool = False
) -> list[FieldError]:
    """List what the ``request`` field and the files disagree on, as field errors."""
    if not files and not attitude:
        fields = " or ".join(UPLOAD_FIELDS.values())
        return [
            FieldError(
                "body",
                f"Expected a data file ({fields}); for expressions only, POST the JSON "
                "body to /v1/analyses",
            )
        ]
    issues = []
    for body, name in UPLOAD_FIELDS.items():
        given = payload.get(body)
        if body in files:
            if given is not None and not isinstance(given, dict):
                issues.append(
                    FieldError(
                        f"{REQUEST_FIELD}.{body}",
                        f"Expected an object (the fit for {name}); got {_json_kind(given)}",
                    )
                )
                continue
            for key in ("position", "samples"):
                if isinstance(given, dict) and key in given:
                    issues.append(
                        FieldError(
                            f"{REQUEST_FIELD}.{body}.{key}",
                            f"{name} gives the {_KINDS[body]} data; leave {key} out of "
                            f"{REQUEST_FIELD} (or the file out of the upload)",
                        )
                    )
        elif given is None:
            issues.append(
                FieldError(
                    f"{REQUEST_FIELD}.{body}",
                    f"Field required: give the {_KINDS[body]} position expressions in "
                    f"{REQUEST_FIELD}, or upload {name}",
                )
            )
    return issues
