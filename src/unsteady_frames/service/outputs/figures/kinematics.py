"""``kinematics``: speed, a_T and a_N of the mothership and of the MAV relative to it.

The report's Fig. 3: top row the mothership's curve R(t) (seen from the
ground station), bottom row the MAV's curve rbar(t) in the mothership's
Frenet components.  Undefined samples (masked) are gaps; degenerate
intervals the analysis reported are shaded.  Given ``samples`` (the request's
analysis, when ``result`` is the same on a denser grid), dots mark them.
"""

from __future__ import annotations

from dataclasses import dataclass

from matplotlib.figure import Figure

from unsteady_frames.core.result import AnalysisResult, SeriesView
from unsteady_frames.service.outputs.figures import style


@dataclass(frozen=True)
class CurveRow:
    """One row of panels.

    ``symbol`` names the curve in the labels (``"R"`` gives ``speed |R'|``),
    ``body`` in the analysis's degenerate intervals (``"mothership"``).
    """

    curve: SeriesView
    symbol: str
    title: str
    colour: str
    body: str
    marks: SeriesView | None = None
    sigma: SeriesView | None = None


def _intrinsic(curve: SeriesView) -> tuple[object, object, object]:
    return curve.speed, curve.tangential_acceleration, curve.normal_acceleration


def draw_rows(
    fig: Figure,
    result: AnalysisResult,
    rows: list[CurveRow],
    samples: AnalysisResult | None = None,
) -> None:
    """One row of (speed, a_T, a_N) panels against time per curve.

    A row's ``marks`` (the same curve at ``samples.time``) are drawn as dots.
    """
    axes = fig.subplots(len(rows), 3, sharex=True, squeeze=False)
    time = result.time
    for row, spec in enumerate(rows):
        curve, symbol, title, colour, body = (
            spec.curve,
            spec.symbol,
            spec.title,
            spec.colour,
            spec.body,
        )
        labels = (
            (style.axis_label(f"speed |{symbol}'|", style.VELOCITY), "speed"),
            (style.axis_label("a_T", style.ACCELERATION), "tangential acceleration"),
            (style.axis_label("a_N", style.ACCELERATION), "normal acceleration"),
        )
        marked = _intrinsic(spec.marks) if spec.marks is not None and samples else (None,) * 3
        for column, (values, (ylabel, name), marks) in enumerate(
            zip(_intrinsic(curve), labels, marked, strict=True)
        ):
            ax = axes[row][column]
            style.time_axes(
                ax, time, ylabel=ylabel, title=f"{title}: {name}", xlabel=row == len(rows) - 1
            )
            banded = style.band(ax, time, values, _sigma_of(spec.sigma, column), colour)
            ax.plot(time, values, color=colour, linewidth=1.8, label=f"{symbol}(t)")
            handles, _ = ax.get_legend_handles_labels()
            if marks is not None and samples is not None:
                style.mark_samples(ax, samples.time, marks, "black")
                handles.append(style.samples_handle("black"))
            if banded:
                handles.append(style.band_handle())
            if style.shade_degenerate(ax, result, [body]):
                handles.append(style.line_handle("frame undefined", **style.UNDEFINED_HANDLE_STYLE))
            if column == 0:
                style.legend(ax, handles, loc="best")


_SIGMA_FIELDS = ("speed", "tangential_acceleration", "normal_acceleration")


def _sigma_of(sigma: SeriesView | None, column: int) -> object:
    return None if sigma is None else getattr(sigma, _SIGMA_FIELDS[column])


_ROWS = (
    ("mothership", "R", "Mothership", style.MOTHERSHIP_COLOUR),
    ("mav_relative", "rbar", "MAV rel. to MS", style.MAV_COLOUR),
)
"""The rows: each curve's body (its attribute of the analysis), symbol, title and colour."""


def draw(fig: Figure, result: AnalysisResult, samples: AnalysisResult | None = None) -> None:
    """Fill ``fig`` with the 2 x 3 panels of ``result``, dots at ``samples``.

    Bands are drawn when ``result`` carries ``uncertainty``.
    """
    sigma = style.uncertainty_of(result)
    rows = [
        CurveRow(
            getattr(result, body),
            symbol,
            title,
            colour,
            body,
            marks=getattr(samples, body) if samples else None,
            sigma=None if sigma is None else getattr(sigma, body),
        )
        for body, symbol, title, colour in _ROWS
    ]
    draw_rows(fig, result, rows, samples)
    fig.suptitle(
        "Speed and acceleration components\n"
        f"top: mothership R(t), {style.GS_FRAME};  bottom: MAV relative to the mothership, "
        f"rbar(t), in the mothership's {style.FRENET_FRAME}",
        fontsize=style.font_size("axes.titlesize") + 1,
    )
