"""``errata``: the report's Fig. 5 as published, beside the corrected one, and the ablation.

Top row: the MAV's speed, a_T and a_N from the report's two approaches as
its code computes them (section V red, section VI blue, the report's
colours).  Middle row: the same quantities, corrected (transport solid,
direct dashed on top: they agree).  Bottom: the ablation table of
``POST /v1/errata`` as bars on a log axis, one group per variant, the
largest difference relative to the largest true value.  A value of exactly
0 is drawn at the floor of the axis with a triangle, never as a number.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from unsteady_frames.core.published import AblationRow, ErrataResult
from unsteady_frames.core.published.measures import PublishedMotion
from unsteady_frames.core.result import SeriesView
from unsteady_frames.service.outputs.figures import style

REPORT_SECTION_V: dict[str, Any] = {"color": "tab:red", "linestyle": "-", "linewidth": 1.8}
REPORT_SECTION_VI: dict[str, Any] = {"color": "tab:blue", "linestyle": "-", "linewidth": 1.2}

BARS: tuple[tuple[str, str, str, str], ...] = (
    ("velocity", "approaches", "v: transport vs direct", "tab:blue"),
    ("velocity", "transport_vs_truth", "v: transport vs truth", "lightsteelblue"),
    ("acceleration", "approaches", "a: transport vs direct", "tab:orange"),
    ("acceleration", "transport_vs_truth", "a: transport vs truth", "navajowhite"),
)
"""(quantity, comparison, legend, colour) of each bar in a variant's group."""

FLOOR = 1e-17
"""Where a bar of exactly 0 ends (relative difference)."""

_PANELS = (
    ("speed", "speed |v|", style.VELOCITY),
    ("tangential_acceleration", "a_T", style.ACCELERATION),
    ("normal_acceleration", "a_N", style.ACCELERATION),
)


def _fig5_row(
    axes: list[Axes],
    time: np.ndarray,
    transport: PublishedMotion | SeriesView,
    direct: PublishedMotion | SeriesView,
    *,
    published: bool,
) -> None:
    for ax, (field, quantity, unit) in zip(axes, _PANELS, strict=True):
        which = "as published" if published else "corrected"
        style.time_axes(
            ax,
            time,
            ylabel=style.axis_label(quantity, unit),
            title=f"MAV {quantity.split(' ')[0]}, {which}",
            xlabel=not published,
        )
        first, second = getattr(transport, field), getattr(direct, field)
        if published:
            ax.plot(time, first, label="section V (transport, report's)", **REPORT_SECTION_V)
            ax.plot(time, second, label="section VI (direct, report's)", **REPORT_SECTION_VI)
        else:
            ax.plot(time, first, label="transport theorem", **style.TRANSPORT_STYLE)
            ax.plot(time, second, label="direct differentiation", **style.DIRECT_STYLE)
    style.legend(axes[0], loc="best")


def _value(row: AblationRow, quantity: str, comparison: str) -> float | None:
    return getattr(getattr(row, quantity), comparison).max_rel  # type: ignore[no-any-return]


def _ablation_bars(ax: Axes, rows: list[AblationRow]) -> None:
    style.style_axes(ax, title="Which error does what: largest difference / largest true value")
    style.log_axis(ax)
    width = 0.8 / len(BARS)
    centres = np.arange(len(rows), dtype=float)
    highest = FLOOR
    for k, (quantity, comparison, label, colour) in enumerate(BARS):
        values = [_value(row, quantity, comparison) for row in rows]
        heights = np.array([FLOOR if v is None or v <= FLOOR else v for v in values])
        highest = max(highest, float(heights.max()))
        x = centres + (k - (len(BARS) - 1) / 2) * width
        ax.bar(x, heights - FLOOR / 3, width, bottom=FLOOR / 3, color=colour, label=label)
        zero = np.array([v is not None and v <= FLOOR for v in values])
        if zero.any():
            ax.plot(x[zero], np.full(int(zero.sum()), FLOOR), "v", color="0.3", markersize=4)
    ax.axhline(1.0, color="0.3", linestyle=":", linewidth=1.0)
    ax.set_ylim(FLOOR / 3, highest * 1e5)  # room above the bars for the legend
    ax.set_xticks(centres)
    ax.set_xticklabels([row.label for row in rows], rotation=20, ha="right")
    ax.set_ylabel(
        f"max |x {style.MINUS} y| / max |truth|", fontsize=style.font_size("axes.labelsize")
    )
    handles, _ = ax.get_legend_handles_labels()
    handles.append(style.line_handle("1 = as large as the truth", color="0.3", linestyle=":"))
    style.legend(ax, handles, loc="upper center", ncols=5)


def draw(fig: Figure, errata: ErrataResult) -> None:
    """Fill ``fig`` with the published and corrected Fig. 5 rows and the ablation bars."""
    axes = fig.subplot_mosaic(
        [["ps", "pt", "pn"], ["cs", "ct", "cn"], ["bars", "bars", "bars"]],
        height_ratios=[1.0, 1.0, 1.25],
    )
    _fig5_row(
        [axes["ps"], axes["pt"], axes["pn"]],
        errata.published_time,
        errata.published_transport,
        errata.published_direct,
        published=True,
    )
    corrected = errata.corrected.mav
    _fig5_row(
        [axes["cs"], axes["ct"], axes["cn"]],
        errata.time,
        corrected.approach("transport"),
        corrected.approach("direct"),
        published=False,
    )
    _ablation_bars(axes["bars"], errata.rows)
    fig.suptitle(
        "The report's Fig. 5 as published (top) and corrected (middle); "
        "the effect of each of its errors (bottom)",
        fontsize=style.font_size("axes.titlesize") + 1,
    )


def render_errata(errata: ErrataResult, *, fmt: str = "png", width: int, height: int) -> bytes:
    """Draw the ``errata`` figure, encoded as PNG or SVG (sizes as :func:`render_figure` takes)."""
    fig = style.new_figure(width, height)
    draw(fig, errata)
    return style.save(fig, fmt, width, height)
