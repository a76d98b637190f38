"""``unsteady-frames analyze REQUEST.json|-``: one analysis, run here, written as the API answers.

The bytes written are :func:`unsteady_frames.service.execution.jobs.analysis_bytes`'s, the function
the routes answer with (in a worker process): the same request gives the same file as
``POST /v1/analyses`` (or ``/v1/analyses/upload`` with data files) over HTTP.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from unsteady_frames.service.cli.local import answer_locally
from unsteady_frames.service.execution.jobs import analysis_bytes
from unsteady_frames.service.outputs.negotiation import (
    ARROW_MEDIA_TYPE,
    CSV_MEDIA_TYPE,
    JSON_MEDIA_TYPE,
)

OUTPUT_FORMATS: dict[str, str] = {
    "json": JSON_MEDIA_TYPE,
    "csv": CSV_MEDIA_TYPE,
    "arrow": ARROW_MEDIA_TYPE,
}
"""--format -> the media type the HTTP answer would have."""


def add_data_options(parser: argparse.ArgumentParser) -> None:
    """``--mav-file`` and ``--mothership-file``: data files, as the upload route takes them."""
    parser.add_argument(
        "--mav-file",
        metavar="FILE",
        help="the MAV's samples (time, T, N, B columns); REQUEST is then the upload's "
        "`request` part",
    )
    parser.add_argument(
        "--mothership-file", metavar="FILE", help="the mothership's samples (time, x, y, z columns)"
    )


def build_parser() -> argparse.ArgumentParser:
    """Build the parser of ``unsteady-frames analyze``."""
    parser = argparse.ArgumentParser(
        prog="unsteady-frames analyze",
        description=(
            "Analyse one request locally (no server) and write the answer "
            "POST /v1/analyses would give, byte for byte."
        ),
    )
    parser.add_argument(
        "request", metavar="REQUEST", help="the request body (JSON file, - for stdin)"
    )
    add_data_options(parser)
    parser.add_argument(
        "--format", choices=sorted(OUTPUT_FORMATS), default="json", help="answer format (json)"
    )
    parser.add_argument("-o", "--output", metavar="FILE", help="write here (default: stdout)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the subcommand; returns the exit status (0, or 1 with the problem on stderr)."""
    args = build_parser().parse_args(argv)
    media_type = OUTPUT_FORMATS[args.format]
    return answer_locally(
        "analyze", args, lambda request, settings: analysis_bytes(request, settings, media_type)
    )
