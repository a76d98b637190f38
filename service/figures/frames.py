"""``frames``: the Frenet frames of R and of rbar (the report's Fig. 2).

Left, the mothership's path R(t) in GS components with its T, N, B at about
twelve evenly spaced samples; right, the MAV's path relative to the
mothership, rbar(t), in the mothership's Frenet components, with the Frenet
frame of rbar itself (the MAV's own T, N, B as a curve in that frame).
Given ``samples`` (the request's analysis, when ``result`` is the same on a
denser grid), dots mark the requested samples on both paths.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d import Axes3D

from core.result import AnalysisResult, SeriesView
from service.figures import style

ARROWS = 12
"""How many samples get a T, N, B triad."""

ARROW_FRACTION = 0.12
"""Arrow length as a fraction of the curve's largest extent."""


def draw_frenet_curve(
    ax: Axes3D,
    curve: SeriesView,
    *,
    curve_label: str,
    axis_labels: tuple[str, str, str],
    title: str,
    arrows: int = ARROWS,
    marks: SeriesView | None = None,
) -> None:
    """Draw one curve with its T, N, B arrows, equal aspect and a legend.

    Parameters
    ----------
    ax : Axes3D
    curve : SeriesView
        The curve and its frame, both in the components the axes show.
    curve_label : str
        Legend entry of the curve.
    axis_labels : tuple of str
        x, y and z axis labels (quantity, unit, frame).
    title : str
    arrows : int
        Approximate number of samples with a triad; samples where the frame
        is undefined (masked) get none.
    marks : SeriesView, optional
        The same curve at the requested samples, drawn as dots.
    """
    position = np.asarray(curve.position, dtype=float)
    ax.plot(position[:, 0], position[:, 1], position[:, 2], color="0.25", linewidth=1.6)
    ax.scatter(*position[0], color="0.25", s=18, depthshade=False)
    if marks is not None:
        dots = np.asarray(marks.position, dtype=float)
        ax.plot(dots[:, 0], dots[:, 1], dots[:, 2], color="black", **style.SAMPLE_MARK_STYLE)

    extent = float(np.ptp(position, axis=0).max()) if position.size else 1.0
    length = ARROW_FRACTION * (extent if extent > 0 else 1.0)
    valid = style.valid_rows(curve.frame.tangent, curve.frame.normal, curve.frame.binormal)
    picks = style.arrow_samples(len(position), valid, arrows)
    tips = [position]
    base = position[picks]
    for name, vectors in (
        ("T", curve.frame.tangent),
        ("N", curve.frame.normal),
        ("B", curve.frame.binormal),
    ):
        direction = np.ma.getdata(vectors)[picks] * length
        ax.quiver(
            base[:, 0],
            base[:, 1],
            base[:, 2],
            direction[:, 0],
            direction[:, 1],
            direction[:, 2],
            color=style.FRENET_COLOURS[name],
            linewidth=1.4,
            arrow_length_ratio=0.25,
        )
        tips.append(base + direction)

    style.style_axes(ax, title=title)
    style.axes_3d_labels(ax, axis_labels)
    style.equal_aspect_3d(ax, np.concatenate(tips))
    handles = [
        style.line_handle(curve_label, color="0.25", linewidth=1.6),
        style.line_handle("tangent T", color=style.FRENET_COLOURS["T"], linewidth=2),
        style.line_handle("normal N", color=style.FRENET_COLOURS["N"], linewidth=2),
        style.line_handle("binormal B", color=style.FRENET_COLOURS["B"], linewidth=2),
        *([style.samples_handle("black")] if marks is not None else []),
    ]
    style.legend(ax, handles, loc="upper left")


def draw(fig: Figure, result: AnalysisResult, samples: AnalysisResult | None = None) -> None:
    """Fill ``fig`` with the two frame plots of ``result``, dots at ``samples``."""
    left = fig.add_subplot(1, 2, 1, projection="3d")
    right = fig.add_subplot(1, 2, 2, projection="3d")
    gs = style.GS_FRAME
    draw_frenet_curve(
        left,
        result.mothership,
        curve_label="mothership R(t)",
        axis_labels=(
            style.axis_label("x", style.LENGTH),
            style.axis_label("y", style.LENGTH),
            style.axis_label("z", style.LENGTH),
        ),
        title=f"Mothership R(t) and its Frenet frame\n{gs}",
        marks=samples.mothership if samples else None,
    )
    draw_frenet_curve(
        right,
        result.mav_relative,
        curve_label="MAV relative rbar(t)",
        axis_labels=(
            style.axis_label("rbar_T", style.LENGTH),
            style.axis_label("rbar_N", style.LENGTH),
            style.axis_label("rbar_B", style.LENGTH),
        ),
        title=f"MAV relative to the mothership, rbar(t), and its Frenet frame\n"
        f"mothership's {style.FRENET_FRAME}",
        marks=samples.mav_relative if samples else None,
    )
    fig.suptitle(
        "Frenet frames (arrows at evenly spaced samples; start of each path marked)",
        fontsize=style.font_size("axes.titlesize") + 1,
    )
