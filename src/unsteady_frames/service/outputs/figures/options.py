"""What a caller may ask of a figure: names, formats, sizes. No matplotlib.

The routes and the command line read these at import; the server's own
process imports this module only, and matplotlib loads where a figure is
drawn (:mod:`unsteady_frames.service.outputs.figures.render`, in a worker).
"""

from __future__ import annotations

from typing import Literal, get_args

FigureName = Literal["frames", "kinematics", "trajectory", "comparison", "fit"]
FigureFormat = Literal["png", "svg"]

FIGURE_NAMES: tuple[str, ...] = get_args(FigureName)
"""Every figure ``render_figure`` draws, in the order of the report's Figs. 2-6."""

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
