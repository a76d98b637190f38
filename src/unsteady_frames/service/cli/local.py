"""What the subcommands share: read a request file as the routes read a body, report problems.

A request file holds the JSON body of ``POST /v1/analyses``; with data files
it holds the ``request`` part of an upload, read by the upload route's own
:func:`unsteady_frames.service.inputs.uploads.parse_upload`.  The limits are the server's
(:class:`~unsteady_frames.service.ops.settings.Settings`, from the same environment variables).
Bad input raises :class:`~unsteady_frames.service.errors.problem.ApiProblem`, as over HTTP; the
command prints it as problem details and exits with :data:`EXIT_PROBLEM`.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from pydantic import ValidationError

from unsteady_frames.service.errors.catalogue import VALIDATION
from unsteady_frames.service.errors.problem import ApiProblem, summarize
from unsteady_frames.service.inputs.json_body import parse_json_field
from unsteady_frames.service.inputs.limit_checks import check_body_size
from unsteady_frames.service.inputs.uploads import parse_upload
from unsteady_frames.service.ops.settings import Settings, get_settings
from unsteady_frames.service.schemas.requests import AnalysisRequest
from unsteady_frames.service.schemas.validation import validation_errors

STDIN = "-"
EXIT_PROBLEM = 1
"""Exit status for a request the service would refuse (the problem is printed)."""
EXIT_USAGE = 2
"""Exit status for a bad command line or an unreadable file (as argparse's)."""


class UsageError(Exception):
    """A file that cannot be read: printed as one line, exit :data:`EXIT_USAGE`."""


def read_limited(source: str | Path, limit: int) -> bytes:
    """At most ``limit + 1`` bytes of a file (``-``: stdin), enough to tell it is too big."""
    if str(source) == STDIN:
        return sys.stdin.buffer.read(limit + 1)
    try:
        with open(source, "rb") as stream:
            return stream.read(limit + 1)
    except OSError as exc:
        raise UsageError(f"cannot read {source}: {exc.strerror or exc}") from exc


def parse_request(text: bytes, settings: Settings) -> AnalysisRequest:
    """Parse and validate a request body (JSON bytes) as ``POST /v1/analyses`` does."""
    check_body_size(len(text), settings)
    document = parse_json_field(text, "body")  # the routes' strict parser
    try:
        return AnalysisRequest.model_validate(document)
    except ValidationError as exc:
        issues = validation_errors(exc.errors())
        raise ApiProblem(VALIDATION, summarize(issues), issues) from None


def load_request(
    source: str | Path,
    settings: Settings,
    mav_file: str | Path | None = None,
    mothership_file: str | Path | None = None,
) -> AnalysisRequest:
    """Read the request of a file (``-``: stdin), with the data files as an upload gives them."""
    text = read_limited(source, settings.max_body_bytes)
    if mav_file is None and mothership_file is None:
        return parse_request(text, settings)
    mav = None if mav_file is None else read_limited(mav_file, settings.max_upload_bytes)
    mothership = (
        None
        if mothership_file is None
        else read_limited(mothership_file, settings.max_upload_bytes)
    )
    return parse_upload(text, mav, mothership, settings)


def problem_document(problem: ApiProblem, instance: str | None = None) -> dict[str, Any]:
    """Return the problem details an HTTP answer would carry (``instance``: the request file)."""
    return {
        "type": problem.kind.type,
        "title": problem.kind.title,
        "status": problem.kind.status,
        "detail": problem.detail,
        "instance": instance,
        "request_id": None,
        "errors": [error.as_json() for error in problem.errors],
    }


def print_problem(problem: ApiProblem, instance: str | None, stream: IO[str] | None = None) -> None:
    """Print the problem as indented JSON on stderr."""
    out = sys.stderr if stream is None else stream
    out.write(json.dumps(problem_document(problem, instance), indent=2) + "\n")


def write_output(data: bytes, output: str | None) -> None:
    """Write ``data`` to the file ``output``, or to stdout when it is None or ``-``."""
    if output is None or output == STDIN:
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
        return
    try:
        Path(output).write_bytes(data)
    except OSError as exc:
        raise UsageError(f"cannot write {output}: {exc.strerror or exc}") from exc


def answer_locally(
    command: str, args: argparse.Namespace, answer: Callable[[AnalysisRequest, Settings], bytes]
) -> int:
    """Write ``answer`` of the request ``args`` names to ``args.output``; return the exit status.

    The request is read as :func:`load_request` reads it (``args.request``,
    ``args.mav_file``, ``args.mothership_file``) under the server's settings; a
    problem is printed as problem details (:data:`EXIT_PROBLEM`), an unreadable
    file as one line naming ``command`` (:data:`EXIT_USAGE`).
    """
    settings = get_settings()
    try:
        request = load_request(args.request, settings, args.mav_file, args.mothership_file)
        write_output(answer(request, settings), args.output)
    except ApiProblem as problem:
        print_problem(problem, args.request)
        return EXIT_PROBLEM
    except UsageError as exc:
        print(f"unsteady-frames {command}: {exc}", file=sys.stderr)
        return EXIT_USAGE
    return 0
