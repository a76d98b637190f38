"""``frames``: the Frenet frames of R and of rbar (the report's Fig. 2), or the chosen frame.

With a request's ``frame`` other than Frenet, the left plot draws that frame's
e1, e2, e3 (the rows of ``frame_motion.rotation``) along R, and the right
plot's axes are rbar's components along them.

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

from unsteady_frames.core.result import AnalysisResult, SeriesView
from unsteady_frames.service.outputs.figures import style

Triad = tuple[tuple[str, str, np.ndarray], ...]
"""Three (colour key T/N/B, legend, vectors (N, 3)) of a frame to draw."""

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
    triad: Triad | None = None,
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
    triad : sequence of 3 (colour key, legend, vectors (N, 3)), optional
        The frame to draw instead of the curve's own T, N, B (the mothership's
        chosen frame), in the components the axes show.
    """
    position = np.asarray(curve.position, dtype=float)
    ax.plot(position[:, 0], position[:, 1], position[:, 2], color="0.25", linewidth=1.6)
    ax.scatter(*position[0], color="0.25", s=18, depthshade=False)
    if marks is not None:
        dots = np.asarray(marks.position, dtype=float)
        ax.plot(dots[:, 0], dots[:, 1], dots[:, 2], color="black", **style.SAMPLE_MARK_STYLE)

    extent = float(np.ptp(position, axis=0).max()) if position.size else 1.0
    length = ARROW_FRACTION * (extent if extent > 0 else 1.0)
    if triad is None:
        triad = (
            ("T", "tangent T", curve.frame.tangent),
            ("N", "normal N", curve.frame.normal),
            ("B", "binormal B", curve.frame.binormal),
        )
    valid = style.valid_rows(*(vectors for _, _, vectors in triad))
    picks = style.arrow_samples(len(position), valid, arrows)
    tips = [position]
    base = position[picks]
    for name, _, vectors in triad:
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
        *(
            style.line_handle(legend, color=style.FRENET_COLOURS[name], linewidth=2)
            for name, legend, _ in triad
        ),
        *([style.samples_handle("black")] if marks is not None else []),
    ]
    style.legend(ax, handles, loc="upper left")


FRAME_NAMES: dict[str, str] = {
    "flight_path": "flight-path frame (forward, left, up)",
    "bishop": "Bishop (rotation-minimising) frame",
    "attitude": "measured body axes",
}
"""How a figure names the mothership's frame when it is not Frenet."""


def chosen_triad(result: AnalysisResult) -> tuple[str, Triad | None]:
    """Name the mothership's frame, and its e1, e2, e3 (GS) when it is not Frenet.

    The vectors are the rows of the returned G (``frame_motion.rotation``).
    """
    frame = result.consistency.frame
    if frame is None:
        return "Frenet frame", None
    rotation = result.frame_motion.rotation  # (N, 3, 3), rows e1, e2, e3
    labels = ("e1", "e2", "e3") if frame.kind != "attitude" else ("body x", "body y", "body z")
    triad: Triad = tuple(
        (key, label, rotation[:, i, :])
        for i, (key, label) in enumerate(zip("TNB", labels, strict=True))
    )
    return FRAME_NAMES.get(frame.kind, frame.kind), triad


def draw(fig: Figure, result: AnalysisResult, samples: AnalysisResult | None = None) -> None:
    """Fill ``fig`` with the two frame plots of ``result``, dots at ``samples``."""
    left = fig.add_subplot(1, 2, 1, projection="3d")
    right = fig.add_subplot(1, 2, 2, projection="3d")
    gs = style.GS_FRAME
    frame_name, triad = chosen_triad(result)
    draw_frenet_curve(
        left,
        result.mothership,
        curve_label="mothership R(t)",
        axis_labels=(
            style.axis_label("x", style.LENGTH),
            style.axis_label("y", style.LENGTH),
            style.axis_label("z", style.LENGTH),
        ),
        title=f"Mothership R(t) and its {frame_name}\n{gs}",
        marks=samples.mothership if samples else None,
        triad=triad,
    )
    components = ("T", "N", "B") if triad is None else ("1", "2", "3")
    components_of = style.FRENET_FRAME if triad is None else f"{frame_name} (e1, e2, e3)"
    draw_frenet_curve(
        right,
        result.mav_relative,
        curve_label="MAV relative rbar(t)",
        axis_labels=(
            style.axis_label(f"rbar_{components[0]}", style.LENGTH),
            style.axis_label(f"rbar_{components[1]}", style.LENGTH),
            style.axis_label(f"rbar_{components[2]}", style.LENGTH),
        ),
        title=f"MAV relative to the mothership, rbar(t), and its Frenet frame\n"
        f"mothership's {components_of}",
        marks=samples.mav_relative if samples else None,
    )
    fig.suptitle(
        "Frenet frames (arrows at evenly spaced samples; start of each path marked)"
        if triad is None
        else f"The mothership's {frame_name} and the MAV's Frenet frame (arrows at evenly "
        "spaced samples; start of each path marked)",
        fontsize=style.font_size("axes.titlesize") + 1,
    )
