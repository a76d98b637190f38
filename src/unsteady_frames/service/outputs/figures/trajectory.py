"""``trajectory``: the mothership's R and the MAV's r in the GS frame, in 3D (Fig. 4).

R red and r blue as in the report; thin grey segments join R to r at about
twelve evenly spaced samples (the relative position rho = Q rbar), so the
spiral of the MAV around the mothership reads at a glance.  Beside the 3D
view, the top (x-y) and side (x-z) projections at equal scale, where a 3D
perspective hides depth.  Given ``samples`` (the request's analysis, when
``result`` is the same on a denser grid), dots mark the requested samples.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.gridspec import GridSpec
from mpl_toolkits.mplot3d import Axes3D

from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.service.outputs.figures import style

LINKS = 12
"""How many samples get an R-to-r segment."""


def _positions(result: AnalysisResult) -> tuple[np.ndarray, np.ndarray]:
    """R and r (NaN where r is undefined) as float arrays, shape (N, 3), GS components."""
    mav = result.mav.position
    mav_plot = np.where(np.ma.getmaskarray(mav), np.nan, np.ma.getdata(mav).astype(float))
    return np.asarray(result.mothership.position, dtype=float), mav_plot


def draw(fig: Figure, result: AnalysisResult, samples: AnalysisResult | None = None) -> None:
    """Fill ``fig`` with R(t) and r(t) in GS components: 3D view and two projections."""
    grid = fig.add_gridspec(2, 2, width_ratios=(1.75, 1.0))
    ax: Axes3D = fig.add_subplot(grid[:, 0], projection="3d")
    ms = np.asarray(result.mothership.position, dtype=float)
    mav = result.mav.position
    mav_data = np.ma.getdata(mav).astype(float)
    defined = style.valid_rows(mav)
    mav_plot = np.where(np.ma.getmaskarray(mav), np.nan, mav_data)

    ax.plot(ms[:, 0], ms[:, 1], ms[:, 2], color=style.MOTHERSHIP_COLOUR, linewidth=2.2)
    ax.plot(mav_plot[:, 0], mav_plot[:, 1], mav_plot[:, 2], color=style.MAV_COLOUR, linewidth=1.6)
    links = style.arrow_samples(len(ms), defined, LINKS)
    for index in links:
        segment = np.stack([ms[index], mav_data[index]])
        ax.plot(segment[:, 0], segment[:, 1], segment[:, 2], color="0.5", linewidth=0.9)
    marks = _positions(samples) if samples is not None else None
    if marks is not None:
        for points, colour in zip(marks, (style.MOTHERSHIP_COLOUR, style.MAV_COLOUR), strict=True):
            ax.plot(
                points[:, 0], points[:, 1], points[:, 2], color=colour, **style.SAMPLE_MARK_STYLE
            )
    ax.scatter(*ms[0], color=style.MOTHERSHIP_COLOUR, s=30, depthshade=False)
    if defined.size:
        ax.scatter(*mav_data[defined[0]], color=style.MAV_COLOUR, s=30, depthshade=False)

    style.style_axes(ax, title=f"Mothership and MAV seen from the ground station, {style.GS_FRAME}")
    style.axes_3d_labels(
        ax,
        (
            style.axis_label("x", style.LENGTH),
            style.axis_label("y", style.LENGTH),
            style.axis_label("z", style.LENGTH),
        ),
    )
    points = np.concatenate([ms, mav_data[defined]])
    style.equal_aspect_3d(ax, points)
    style.legend(
        ax,
        [
            style.line_handle("mothership R(t)", color=style.MOTHERSHIP_COLOUR, linewidth=2.2),
            style.line_handle("MAV r(t) = R + Q rbar", color=style.MAV_COLOUR, linewidth=1.6),
            style.line_handle(
                f"rho = r {style.MINUS} R at sample times", color="0.5", linewidth=0.9
            ),
            style.line_handle(
                "start (t = t₀)", color="0.3", marker="o", linestyle="none", markersize=5
            ),
            *([style.samples_handle()] if marks is not None else []),
        ],
        loc="upper left",
    )
    _projections(fig, grid, ms, mav_plot, links, marks)


def _projections(
    fig: Figure,
    grid: GridSpec,
    ms: np.ndarray,
    mav: np.ndarray,
    links: np.ndarray,
    marks: tuple[np.ndarray, np.ndarray] | None = None,
) -> None:
    """Top (x-y) and side (x-z) views at equal scale; ``marks``: (R, r) at the samples."""
    for row, (k, name) in enumerate(((1, "y"), (2, "z"))):
        ax = fig.add_subplot(grid[row, 1])
        ax.plot(ms[:, 0], ms[:, k], color=style.MOTHERSHIP_COLOUR, linewidth=1.8)
        ax.plot(mav[:, 0], mav[:, k], color=style.MAV_COLOUR, linewidth=1.2)
        for index in links:
            ax.plot(
                [ms[index, 0], mav[index, 0]],
                [ms[index, k], mav[index, k]],
                color="0.5",
                linewidth=0.8,
            )
        if marks is not None:
            for points, colour in zip(
                marks, (style.MOTHERSHIP_COLOUR, style.MAV_COLOUR), strict=True
            ):
                ax.plot(points[:, 0], points[:, k], color=colour, **style.SAMPLE_MARK_STYLE)
        ax.set_aspect("equal", adjustable="datalim")
        view = "top view (x-y)" if name == "y" else "side view (x-z)"
        style.style_axes(ax, title=f"{view}, {style.GS_FRAME}")
        ax.set_xlabel(
            style.axis_label("x", style.LENGTH), fontsize=style.font_size("axes.labelsize")
        )
        ax.set_ylabel(
            style.axis_label(name, style.LENGTH), fontsize=style.font_size("axes.labelsize")
        )
