"""One entry point for every figure: :func:`render_figure`.

Pure functions of an :class:`~core.result.AnalysisResult` (and, for ``fit``,
the fitted data): no HTTP, no global matplotlib state, safe to call from
many threads at once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Literal, get_args

from matplotlib.figure import Figure

from core.fitting.trajectory import FittedTrajectory
from core.result import AnalysisResult
from service.figures import comparison, frames, kinematics, style, trajectory
from service.figures import fit as fit_figure

FigureName = Literal["frames", "kinematics", "trajectory", "comparison", "fit"]
FigureFormat = Literal["png", "svg"]

FIGURE_NAMES: tuple[str, ...] = get_args(FigureName)
"""Every figure :func:`render_figure` draws, in the order of the report's Figs. 2-6."""

FIGURE_DESCRIPTIONS: dict[str, str] = {
    "frames": "R with its T, N, B arrows and rbar in the mothership's frame with its own (Fig. 2)",
    "kinematics": "speed, a_T and a_N of the mothership and of the MAV relative to it (Fig. 3)",
    "trajectory": "R and the MAV's r in the GS frame, in 3D (Fig. 4)",
    "comparison": "the MAV's kinematics from the transport theorem and from direct "
    "differentiation, with their difference on a log axis (Fig. 5, corrected)",
    "fit": "data points, fitted curves and residuals per component (Fig. 6; data inputs only)",
}

FORMATS: dict[FigureFormat, str] = {"png": "image/png", "svg": "image/svg+xml"}
"""Output formats and their media types."""

WIDTH_RANGE: tuple[int, int] = (200, 4000)
HEIGHT_RANGE: tuple[int, int] = (150, 3000)
"""Accepted figure sizes in pixels, inclusive."""

DEFAULT_WIDTH = 1200
DEFAULT_HEIGHT = 800


class FigureError(ValueError):
    """A figure request that cannot be drawn; ``message`` says why, for a person."""

    def __init__(self, message: str) -> None:
        self.message = message
        super().__init__(message)


class UnknownFigureError(FigureError):
    """The figure name is not one of :data:`FIGURE_NAMES`."""


class FigureOptionError(FigureError):
    """Format or size out of range; ``parameter`` names the offending option."""

    def __init__(self, message: str, *, parameter: str) -> None:
        self.parameter = parameter
        super().__init__(message)


class FigureInputError(FigureError):
    """The figure needs an input the request did not give (``fit`` without data)."""


_DRAW: dict[str, Callable[[Figure, AnalysisResult, AnalysisResult | None], None]] = {
    "frames": frames.draw,
    "kinematics": kinematics.draw,
    "trajectory": trajectory.draw,
    "comparison": comparison.draw,
}


def check_figure_request(name: str, fmt: str, width: int, height: int) -> None:
    """Validate a figure request before any work is done.

    Raises
    ------
    UnknownFigureError
        ``name`` is not in :data:`FIGURE_NAMES` (the message lists them).
    FigureOptionError
        ``fmt`` is not ``"png"`` or ``"svg"``, or a size is outside
        :data:`WIDTH_RANGE` / :data:`HEIGHT_RANGE`.
    """
    if name not in FIGURE_NAMES:
        raise UnknownFigureError(
            f"Unknown figure {name!r}; expected one of {', '.join(FIGURE_NAMES)}."
        )
    if fmt not in FORMATS:
        raise FigureOptionError(f"Expected format 'png' or 'svg'; got {fmt!r}.", parameter="format")
    for parameter, value, (low, high) in (
        ("width", width, WIDTH_RANGE),
        ("height", height, HEIGHT_RANGE),
    ):
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            raise FigureOptionError(
                f"Expected {parameter} to be a whole number of pixels from {low} to {high}; "
                f"got {value!r}.",
                parameter=parameter,
            )


def render_figure(
    name: str,
    result: AnalysisResult | None,
    *,
    fit: fit_figure.FitInput | FittedTrajectory | Sequence[fit_figure.FitInput] | None = None,
    fmt: str = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    samples: AnalysisResult | None = None,
) -> bytes:
    """Draw one figure and return it encoded.

    Parameters
    ----------
    name : str
        One of :data:`FIGURE_NAMES`.
    result : AnalysisResult or None
        The analysis to draw; not used by ``fit`` (may be None there).
    fit : FitInput, FittedTrajectory or sequence of FitInput, optional
        The trajectories fitted to data (each carries its samples); required
        by ``fit``.  A bare FittedTrajectory is taken for the MAV's rbar.
    fmt : {"png", "svg"}
    width, height : int
        Size in pixels (PNG) or CSS pixels (the SVG's ``width``/``height``),
        within :data:`WIDTH_RANGE` and :data:`HEIGHT_RANGE`.
    samples : AnalysisResult, optional
        The analysis at the requested samples when ``result`` is the same
        analysis on a denser grid (as ``POST /v1/figures`` draws expressions): the curves are drawn
        from ``result``, the samples marked with dots.  Not used by ``fit``.

    Returns
    -------
    bytes
        The PNG or SVG document (media type ``FORMATS[fmt]``).

    Raises
    ------
    UnknownFigureError, FigureOptionError
        See :func:`check_figure_request`.
    FigureInputError
        ``fit`` without ``fit`` data, or another figure without ``result``.
    """
    check_figure_request(name, fmt, width, height)
    if name == "fit":
        if fit is None or (isinstance(fit, Sequence) and not fit):
            raise FigureInputError(
                "The 'fit' figure needs data input (samples fitted to a trajectory); "
                "this request has expressions only."
            )
        fig = style.new_figure(width, height)
        fit_figure.draw(fig, fit)
    else:
        if result is None:
            raise FigureInputError(f"The {name!r} figure needs an analysis result.")
        fig = style.new_figure(width, height)
        _DRAW[name](fig, result, samples)
    return style.save(fig, fmt, width, height)


def media_type(fmt: str) -> str:
    """The media type of ``fmt`` (``"image/png"`` or ``"image/svg+xml"``)."""
    if fmt not in FORMATS:
        raise FigureOptionError(f"Expected format 'png' or 'svg'; got {fmt!r}.", parameter="format")
    return FORMATS[fmt]


__all__ = [
    "DEFAULT_HEIGHT",
    "DEFAULT_WIDTH",
    "FIGURE_DESCRIPTIONS",
    "FIGURE_NAMES",
    "FORMATS",
    "FigureFormat",
    "FigureName",
    "HEIGHT_RANGE",
    "WIDTH_RANGE",
    "FigureError",
    "FigureInputError",
    "FigureOptionError",
    "UnknownFigureError",
    "check_figure_request",
    "media_type",
    "render_figure",
]
