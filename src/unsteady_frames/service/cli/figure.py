"""``unsteady-frames figure NAME REQUEST.json -o fig.png``: one figure, drawn here.

The image is the one ``POST /v1/figures/{name}`` answers: the route's own
:func:`unsteady_frames.service.execution.jobs.figure_image` makes it (the route runs it in a worker
process).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import cast

from unsteady_frames.service.cli.analyze import add_data_options
from unsteady_frames.service.cli.local import answer_locally
from unsteady_frames.service.execution.jobs import figure_image
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.figures.options import (
    DEFAULT_HEIGHT,
    DEFAULT_WIDTH,
    FIGURE_NAMES,
    FORMATS,
    HEIGHT_RANGE,
    WIDTH_RANGE,
    FigureFormat,
)
from unsteady_frames.service.schemas.requests import AnalysisRequest


def build_parser() -> argparse.ArgumentParser:
    """Build the parser of ``unsteady-frames figure``."""
    parser = argparse.ArgumentParser(
        prog="unsteady-frames figure",
        description="Draw one figure of a request locally (no server), as POST /v1/figures/NAME.",
    )
    parser.add_argument("name", metavar="NAME", choices=FIGURE_NAMES, help=", ".join(FIGURE_NAMES))
    parser.add_argument(
        "request", metavar="REQUEST", help="the request body (JSON file, - for stdin)"
    )
    add_data_options(parser)
    parser.add_argument(
        "--format",
        choices=sorted(FORMATS),
        help="png or svg (default: from the -o suffix, else png)",
    )
    parser.add_argument(
        "--width",
        type=int,
        default=DEFAULT_WIDTH,
        help=f"pixels, {WIDTH_RANGE[0]}-{WIDTH_RANGE[1]}",
    )
    parser.add_argument(
        "--height",
        type=int,
        default=DEFAULT_HEIGHT,
        help=f"pixels, {HEIGHT_RANGE[0]}-{HEIGHT_RANGE[1]}",
    )
    parser.add_argument("-o", "--output", metavar="FILE", help="write here (default: stdout)")
    return parser


def _format(args: argparse.Namespace) -> FigureFormat:
    if args.format is not None:
        return cast(FigureFormat, args.format)
    suffix = Path(args.output).suffix.lstrip(".").lower() if args.output else ""
    return suffix if suffix in FORMATS else "png"


def main(argv: Sequence[str] | None = None) -> int:
    """Run the subcommand; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    for option, value, (low, high) in (
        ("--width", args.width, WIDTH_RANGE),
        ("--height", args.height, HEIGHT_RANGE),
    ):
        if not low <= value <= high:
            parser.error(f"{option} must be {low} to {high}; got {value}")
    if args.output in (None, "-") and sys.stdout.isatty():
        parser.error("an image is not for the terminal: give -o FILE")
    fmt = _format(args)

    def draw(request: AnalysisRequest, settings: Settings) -> bytes:
        return figure_image(args.name, request, settings, fmt, args.width, args.height)

    return answer_locally("figure", args, draw)
