"""Figures of an analysis (the report's Figs. 2-6, corrected), rendered without pyplot.

:func:`render_figure` is the entry point; see :mod:`service.figures.render`.
"""

from service.figures.render import (
    FIGURE_NAMES,
    FORMATS,
    HEIGHT_RANGE,
    WIDTH_RANGE,
    FigureFormat,
    FigureName,
    render_figure,
)

__all__ = [
    "FIGURE_NAMES",
    "FORMATS",
    "HEIGHT_RANGE",
    "WIDTH_RANGE",
    "FigureFormat",
    "FigureName",
    "render_figure",
]
