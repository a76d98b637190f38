"""``fit``: data points, fitted curves and residuals per component (the report's Fig. 6).

For each fitted body, two rows of three panels, one column per component:
the samples as points with the fitted function drawn densely over the data's
time range (never beyond it: a fit is not evaluated outside its data), and
below them the residuals y - fit(t) with the rms band.  The fitted
function carries its 2-sigma band (the fit's own noise, linear), drawn
again about zero in the residual panels, where it is visible.  The panel titles
carry the fit's method, degree and R².
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from unsteady_frames.core.fitting.bands import derivative_bands
from unsteady_frames.core.fitting.report import ComponentFitReport
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.service.outputs.figures import style

Body = Literal["mothership", "mav"]

CURVE_POINTS = 400
"""Times at which the fitted function is drawn, over the data's time range."""

_COMPONENTS: dict[str, tuple[tuple[str, str, str], str, str]] = {
    "mothership": (("x", "y", "z"), "Mothership R(t)", style.GS_FRAME),
    "mav": (
        ("rbar_T", "rbar_N", "rbar_B"),
        "MAV relative rbar(t)",
        f"mothership's {style.FRENET_FRAME}",
    ),
}
"""Component symbols, title and frame of each body."""

DATA_STYLE: dict[str, Any] = {
    "marker": "o",
    "markersize": 4,
    "color": "0.15",
    "markerfacecolor": "none",
    "markeredgewidth": 0.9,
}
"""Hollow circles, so the fitted line shows through them."""


@dataclass(frozen=True)
class FitInput:
    """A trajectory fitted to data, and which body it is.

    Attributes
    ----------
    fitted : FittedTrajectory
        The fit; it carries its samples, residuals and report.
    body : {"mav", "mothership"}
        Chooses the component names and frame in the labels: rbar_T, rbar_N,
        rbar_B along the mothership's Frenet frame, or GS x, y, z.
    """

    fitted: FittedTrajectory
    body: Body = "mav"


def as_inputs(fit: FitInput | FittedTrajectory | Sequence[FitInput]) -> list[FitInput]:
    """Return the fits to draw, as a list (a bare FittedTrajectory is the MAV's)."""
    if isinstance(fit, FitInput):
        return [fit]
    if isinstance(fit, FittedTrajectory):
        return [FitInput(fit)]
    return list(fit)


def _describe(report: ComponentFitReport) -> str:
    r_squared = "n/a (constant data)" if report.r_squared is None else f"{report.r_squared:.5f}"
    return f"{report.method} deg. {report.degree}, R² = {r_squared}"


def _data_panel(
    ax: Axes,
    t: np.ndarray,
    y: np.ndarray,
    dense_t: np.ndarray,
    dense_y: np.ndarray,
    colour: str,
    sigma: np.ndarray,
) -> None:
    style.band(ax, dense_t, dense_y, sigma, colour)  # often thinner than the line
    ax.plot(t, y, linestyle="none", **DATA_STYLE)
    ax.plot(dense_t, dense_y, color=colour, linewidth=1.8)


def _residual_panel(
    ax: Axes,
    t: np.ndarray,
    residual: np.ndarray,
    rms: float,
    colour: str,
    band: tuple[np.ndarray, np.ndarray],
) -> None:
    ax.axhspan(-rms, rms, color=colour, alpha=0.15, linewidth=0)
    # The fit's own 2-sigma band, about zero: how far the noise may have moved the fit.
    style.band(ax, band[0], np.zeros_like(band[1]), band[1], "0.2")
    ax.axhline(0.0, color="0.3", linewidth=0.8)
    ax.vlines(t, 0.0, residual, color=colour, linewidth=0.8)
    ax.plot(t, residual, linestyle="none", marker="o", markersize=3, color=colour)


def _draw_body(axes: np.ndarray, fit: FitInput, *, last: bool) -> None:
    """Draw the two rows of panels of one body; ``axes`` has shape (2, 3)."""
    symbols = _COMPONENTS[fit.body][0]
    fitted = fit.fitted
    samples = fitted.samples
    t = np.asarray(samples.t)
    lo, hi = float(t[0]), float(t[-1])
    dense_t = np.linspace(lo, hi, CURVE_POINTS)
    dense = fitted.derivatives(dense_t, 0)[0]
    dense_sigma = derivative_bands(fitted, dense_t, 0)[0]
    for j, symbol in enumerate(symbols):
        report = fitted.report.components[j]
        colour = style.COMPONENT_COLOURS[j]
        top, bottom = axes[0][j], axes[1][j]
        style.time_axes(
            top,
            t,
            ylabel=style.axis_label(symbol, style.LENGTH),
            title=f"{symbol}: {_describe(report)}",
            xlabel=False,
        )
        _data_panel(top, t, samples.position[:, j], dense_t, dense[:, j], colour, dense_sigma[:, j])
        style.time_axes(
            bottom,
            t,
            ylabel=style.axis_label(f"{symbol} {style.MINUS} fit", style.LENGTH),
            title=f"residuals: rms {report.rms_residual:.3g} (band ± rms)",
            xlabel=last,
        )
        _residual_panel(
            bottom,
            t,
            fitted.residuals[:, j],
            report.rms_residual,
            colour,
            (dense_t, dense_sigma[:, j]),
        )
        margin = 0.015 * (hi - lo)
        for ax in (top, bottom):
            ax.set_xlim(lo - margin, hi + margin)  # whole markers at both ends


def draw(fig: Figure, fit: FitInput | FittedTrajectory | Sequence[FitInput]) -> None:
    """Fill ``fig`` with the data, fit and residual panels of each fitted body."""
    inputs = as_inputs(fit)
    if not inputs:
        raise ValueError("Expected at least one fitted trajectory to draw.")
    axes = fig.subplots(2 * len(inputs), 3, squeeze=False)
    for k, item in enumerate(inputs):
        _draw_body(axes[2 * k : 2 * k + 2], item, last=k == len(inputs) - 1)
    counts = {item.fitted.samples.n for item in inputs}
    data_label = f"data ({counts.pop()} samples)" if len(counts) == 1 else "data (samples)"
    fig.legend(
        handles=[
            style.line_handle(data_label, linestyle="none", **DATA_STYLE),
            style.line_handle("fitted function (one colour per component)", color="0.4", lw=1.8),
            style.line_handle(
                f"residual y {style.MINUS} fit", color="0.4", marker="o", markersize=3, lw=0.8
            ),
            style.line_handle("± rms of the residuals", color="0.4", alpha=0.25, lw=8),
            style.line_handle(
                f"fit ± {style.BAND_SIGMAS:g}{style.SIGMA} (noise, linear; about 0 below)",
                color="0.2",
                alpha=0.3,
                lw=8,
            ),
        ],
        loc="outside lower center",
        ncols=5,
        fontsize=style.font_size("legend.fontsize"),
        frameon=False,
    )
    bodies = "; ".join(f"{_COMPONENTS[i.body][1]}, {_COMPONENTS[i.body][2]}" for i in inputs)
    fig.suptitle(
        f"Fit to data: {bodies}\n"
        "points: the samples; lines: the fitted functions, over the data's time range only",
        fontsize=style.font_size("axes.titlesize") + 1,
    )
