"""The checks of a request's sizes against the app's limits, before anything is allocated.

The schema's limits come from the environment at import time
(:mod:`unsteady_frames.service.ops.limits`); an app built in code may have
others, so these checks read the app's own
:class:`~unsteady_frames.service.ops.settings.Settings`: :func:`check_limits` (a
validated request), :func:`check_upload_sizes` (an upload's files and ``request``
field) and :func:`check_body_size` (a body read by the command line).
"""

from __future__ import annotations

from unsteady_frames.service.errors.catalogue import (
    BODY_TOO_LARGE,
    COMPUTATION_TOO_LARGE,
    FILE_TOO_LARGE,
    VALIDATION,
)
from unsteady_frames.service.errors.problem import FieldError, field_problem
from unsteady_frames.service.ops.limits import MAX_UNCERTAINTY_SAMPLES
from unsteady_frames.service.ops.refusals import refuse
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.requests import AnalysisRequest


def check_limits(request: AnalysisRequest, settings: Settings) -> None:
    """Refuse (422 ``validation-error``) a request over ``settings``' limits.

    Checked before any allocation: the grid's samples (given, or those of the
    grid used when ``time`` is left out), each expression's length, the rows
    of samples given inline; then the grid of an ``uncertainty`` request
    (:func:`refuse_large_bands`).

    Raises
    ------
    ApiProblem
        422 ``validation-error`` naming every field over its limit, or 422
        ``computation-too-large`` naming ``include``.
    """
    issues: list[FieldError] = []
    grid = request.grid_size()
    if grid.samples > settings.max_samples:
        message = f"At most {settings.max_samples} samples; got {grid.samples}"
        if request.time is None:
            message = (
                f"Left out, the grid is {grid.source} with {grid.samples} samples; "
                f"at most {settings.max_samples} are allowed"
            )
        issues.append(FieldError(grid.field, message))
    for name, body in (("mothership", request.mothership), ("mav", request.mav)):
        for index, text in enumerate(body.position or ()):
            if len(text) > settings.max_expression_length:
                issues.append(
                    FieldError(
                        f"{name}.position[{index}]",
                        f"At most {settings.max_expression_length} characters; got {len(text)}",
                    )
                )
        if body.samples is not None and body.samples.source is None:
            for part in ("t", "position"):
                rows = len(getattr(body.samples, part))
                if rows > settings.max_data_rows:
                    issues.append(
                        FieldError(
                            f"{name}.samples.{part}",
                            f"At most {settings.max_data_rows} samples "
                            f"(the limit UNSTEADY_FRAMES_MAX_DATA_ROWS); got {rows}",
                        )
                    )
    if issues:
        raise field_problem(VALIDATION, issues)
    refuse_large_bands(request, grid.samples, grid.field)


def refuse_large_bands(request: AnalysisRequest, samples: int, grid_field: str) -> None:
    """Refuse (422 ``computation-too-large`` naming ``include``) bands on too long a grid.

    The bands re-run the analysis once per direction of the fits' noise (12
    to 27 times), so they are computed on at most ``MAX_UNCERTAINTY_SAMPLES``
    samples.  The refusal goes through :func:`unsteady_frames.service.ops.refusals.refuse`, as
    every refusal for cost does.

    Parameters
    ----------
    request : AnalysisRequest
    samples : int
        The grid's sample count.
    grid_field : str
        The field that sets it (``time.samples``), named in the message.
    """
    if "uncertainty" not in (request.include or ()) or samples <= MAX_UNCERTAINTY_SAMPLES:
        return
    message = (
        f"uncertainty is limited to grids of {MAX_UNCERTAINTY_SAMPLES} samples (it re-runs "
        f"the analysis once per direction of the fits' noise, 12 to 27 times); this grid "
        f"({grid_field}) has {samples}"
    )
    refuse(COMPUTATION_TOO_LARGE, f"include: {message}", [FieldError("include", message)])


def check_upload_sizes(
    files: dict[str, int],
    request_field: str,
    request_size: int | None,
    settings: Settings,
    logs: frozenset[str] = frozenset(),
) -> None:
    """Refuse an upload's file over ``max_upload_bytes`` or ``request`` field over the body limit.

    Parameters
    ----------
    files : dict of str to int
        The size in bytes of each uploaded file, by its form field (``mav_file``).
    request_field : str
        The name of the form field with the JSON body (``request``).
    request_size : int or None
        Its length (characters or bytes); None when it was not sent.
    settings : Settings
        The app's limits.
    logs : frozenset of str
        The form fields whose file is a flight log, held to ``max_log_bytes`` instead.

    Raises
    ------
    ApiProblem
        413 ``file-too-large`` naming the first file over the limit; 422
        ``validation-error`` for the ``request`` field.
    """
    for field, size in files.items():
        if field in logs:
            if size > settings.max_log_bytes:
                message = (
                    f"The flight log is over {settings.max_log_bytes} bytes "
                    "(the limit UNSTEADY_FRAMES_MAX_LOG_BYTES)"
                )
                raise field_problem(FILE_TOO_LARGE, [FieldError(field, message)])
            continue
        if size > settings.max_upload_bytes:
            message = (
                f"The file is over {settings.max_upload_bytes} bytes "
                "(the limit UNSTEADY_FRAMES_MAX_UPLOAD_BYTES)"
            )
            raise field_problem(FILE_TOO_LARGE, [FieldError(field, message)])
    if request_size is not None and request_size > settings.max_body_bytes:
        issue = FieldError(
            request_field,
            f"At most {settings.max_body_bytes} characters "
            f"(the limit UNSTEADY_FRAMES_MAX_BODY_BYTES); got {request_size}",
        )
        raise field_problem(VALIDATION, [issue])


def check_body_size(size: int, settings: Settings) -> None:
    """Refuse (413 ``body-too-large``) a request body of ``size`` bytes over the limit."""
    if size > settings.max_body_bytes:
        issue = FieldError(
            "body",
            f"The request is over {settings.max_body_bytes} bytes "
            "(the limit UNSTEADY_FRAMES_MAX_BODY_BYTES)",
        )
        raise field_problem(BODY_TOO_LARGE, [issue])
