"""Figures of an analysis (the report's Figs. 2-6, corrected), rendered without pyplot.

:func:`unsteady_frames.service.outputs.figures.render.render_figure` is the entry point.  This
package's own namespace holds only what a caller may ask of a figure
(:mod:`unsteady_frames.service.outputs.figures.options`), so that importing it (as the routes do, in
the server's process) does not load matplotlib.
"""

from unsteady_frames.service.outputs.figures.options import (
    FIGURE_DESCRIPTIONS,
    FIGURE_NAMES,
    FORMATS,
    HEIGHT_RANGE,
    WIDTH_RANGE,
    FigureFormat,
    FigureName,
)

__all__ = [
    "FIGURE_DESCRIPTIONS",
    "FIGURE_NAMES",
    "FORMATS",
    "HEIGHT_RANGE",
    "WIDTH_RANGE",
    "FigureFormat",
    "FigureName",
]
