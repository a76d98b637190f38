"""One entry point for every figure: :func:`render_figure`.

Pure functions of an :class:`~unsteady_frames.core.result.AnalysisResult` (and, for ``fit``,
the fitted data): no HTTP, no global matplotlib state, safe to call from
many threads at once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from matplotlib.figure import Figure

from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.service.outputs.figures import (
    comparison,
    frames,
    kinematics,
    style,
    trajectory,
)
from unsteady_frames.service.outputs.figures import fit as fit_figure
from unsteady_frames.service.outputs.figures.options import (
    DEFAULT_HEIGHT,
    DEFAULT_WIDTH,
    FigureFormat,
    FigureName,
)

_DRAW: dict[str, Callable[[Figure, AnalysisResult, AnalysisResult | None], None]] = {
    "frames": frames.draw,
    "kinematics": kinematics.draw,
    "trajectory": trajectory.draw,
    "comparison": comparison.draw,
}


def render_figure(
    name: FigureName,
    result: AnalysisResult | None,
    *,
    fit: fit_figure.FitInput | FittedTrajectory | Sequence[fit_figure.FitInput] | None = None,
    fmt: FigureFormat = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    samples: AnalysisResult | None = None,
) -> bytes:
    """Draw one figure and return it encoded.

    Parameters
    ----------
    name : str
        One of :data:`unsteady_frames.service.outputs.figures.options.FIGURE_NAMES`.
    result : AnalysisResult or None
        The analysis to draw; not used by ``fit`` (may be None there).
    fit : FitInput, FittedTrajectory or sequence of FitInput, optional
        The trajectories fitted to data (each carries its samples); required
        by ``fit``.  A bare FittedTrajectory is taken for the MAV's rbar.
    fmt : {"png", "svg"}
    width, height : int
        Size in pixels (PNG) or CSS pixels (the SVG's ``width``/``height``),
        within ``WIDTH_RANGE`` and ``HEIGHT_RANGE``
        (:mod:`unsteady_frames.service.outputs.figures.options`).
    samples : AnalysisResult, optional
        The analysis at the requested samples when ``result`` is the same
        analysis on a denser grid (as ``POST /v1/figures`` draws expressions): the curves are drawn
        from ``result``, the samples marked with dots.  Not used by ``fit``.

    Returns
    -------
    bytes
        The PNG or SVG document (media type ``FORMATS[fmt]``).

    Notes
    -----
    The arguments are checked before any work by the callers: the route's
    types (``POST /v1/figures/{name}``: name, format and size, 422), the
    command line's choices, and :func:`unsteady_frames.service.execution.jobs.figure_image` (``fit``
    of an analysis without data: 422 ``figure-needs-data``).
    """
    fig = style.new_figure(width, height)
    if name == "fit":
        assert fit is not None, "the 'fit' figure draws fitted data"
        fit_figure.draw(fig, fit)
    else:
        assert result is not None, f"the {name!r} figure draws an analysis"
        _DRAW[name](fig, result, samples)
    return style.save(fig, fmt, width, height)
