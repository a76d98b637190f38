"""``comparison``: the two approaches to the MAV's kinematics (the report's Fig. 5, corrected).

Top row: the MAV's speed, a_T and a_N seen from the ground station, from the
transport theorem (solid) and from direct differentiation (dashed, drawn on
top).  Bottom row: the velocity and acceleration components in GS
components from both approaches, and the size of their difference,
|v_transport - v_direct| and |a_transport - a_direct|, on a log axis.

Exact zeros cannot be drawn on a log axis.  They are drawn as triangles on
a dotted "exact zero" line at a floor below every nonzero difference (a
decade under the smallest one, and at most :data:`FLOOR_RELATIVE` times the
largest |v| or |a|), and the connecting line has a gap there, so a zero
never looks like a small number.

Given ``samples`` (the request's analysis, when ``result`` is the same on a
denser grid), dots mark them, and the difference panel shows the request's
samples only (the difference is rounding noise; the report measures it there).
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from unsteady_frames.core.consistency_report import Agreement
from unsteady_frames.core.result import AnalysisResult, Masked
from unsteady_frames.service.outputs.figures import style

FLOOR_RELATIVE = 1e-17
"""The floor for exact zeros is at most this fraction of the largest |v| or |a|."""


def _norms(vectors: Masked) -> Masked:
    data = np.ma.getdata(vectors).astype(float)
    mask = np.ma.getmaskarray(vectors).any(axis=-1)
    return np.ma.masked_array(np.linalg.norm(data, axis=-1), mask=mask)


def difference_norms(first: Masked, second: Masked) -> tuple[Masked, float]:
    """``|first - second|`` per sample, and the largest ``|second|``.

    Parameters
    ----------
    first, second : MaskedArray, shape (N, 3)
        The same vector series from two approaches; ``second`` is the reference.

    Returns
    -------
    difference : MaskedArray, shape (N,)
        Euclidean norm of the difference; masked where either input is.
    scale : float
        max |second| over the defined samples (0 when none is).
    """
    reference = _norms(second)
    scale = float(reference.max()) if reference.count() else 0.0
    return _norms(first - second), scale


def zero_floor(differences: list[Masked], scale: float) -> float:
    """Where exact zeros go on the log axis: below every nonzero difference.

    A decade under the smallest positive difference, and no higher than
    ``FLOOR_RELATIVE * scale`` (nor lower than the smallest positive double).
    """
    tiny = float(np.finfo(float).tiny)
    ceiling = max(FLOOR_RELATIVE * scale, tiny)
    positive = [float(d[d > 0].min()) for d in differences if np.ma.any(d > 0)]
    if positive:
        ceiling = min(ceiling, min(positive) / 10)
    return max(ceiling, tiny)


def _intrinsic(result: AnalysisResult, approach: str) -> tuple[Masked, Masked, Masked]:
    curve = result.mav.approach(approach)
    return curve.speed, curve.tangential_acceleration, curve.normal_acceleration


def _intrinsic_panels(
    axes: list[Axes], result: AnalysisResult, samples: AnalysisResult | None = None
) -> None:
    uncertainty = style.uncertainty_of(result)
    sigma = None if uncertainty is None else uncertainty.mav.approach("transport")
    sigmas = (
        (None, None, None)
        if sigma is None
        else (sigma.speed, sigma.tangential_acceleration, sigma.normal_acceleration)
    )
    banded = False
    labels = (
        (style.axis_label("speed |r'|", style.VELOCITY), "MAV speed"),
        (style.axis_label("a_T", style.ACCELERATION), "MAV tangential acceleration"),
        (style.axis_label("a_N", style.ACCELERATION), "MAV normal acceleration"),
    )
    transport, direct = _intrinsic(result, "transport"), _intrinsic(result, "direct")
    marks = _intrinsic(samples, "transport") if samples else (None,) * 3
    for ax, first, second, mark, (ylabel, title), spread in zip(
        axes, transport, direct, marks, labels, sigmas, strict=True
    ):
        style.time_axes(
            ax, result.time, ylabel=ylabel, title=f"{title} (seen from GS)", xlabel=False
        )
        colour = style.TRANSPORT_STYLE.get("color", "tab:blue")
        banded = style.band(ax, result.time, first, spread, colour) or banded
        ax.plot(result.time, first, label="transport theorem", **style.TRANSPORT_STYLE)
        ax.plot(result.time, second, label="direct differentiation", **style.DIRECT_STYLE)
        if samples is not None:
            style.mark_samples(ax, samples.time, mark, "black")
        shaded = style.shade_degenerate(ax, result, ["mothership", "mav_relative", "mav"])
    handles, _ = axes[0].get_legend_handles_labels()
    if samples is not None:
        handles.append(style.samples_handle("black"))
    if banded:
        handles.append(style.band_handle())
    if shaded:
        handles.append(style.line_handle("frame undefined", **style.UNDEFINED_HANDLE_STYLE))
    style.legend(axes[0], handles, loc="best")


def _component_panel(
    ax: Axes,
    time: np.ndarray,
    transport: Masked,
    direct: Masked,
    *,
    symbol: str,
    unit: str,
    title: str,
    marks: tuple[np.ndarray, Masked] | None = None,
    sigma: Masked | None = None,
) -> None:
    style.time_axes(
        ax, time, ylabel=style.axis_label(f"{symbol}_x, {symbol}_y, {symbol}_z", unit), title=title
    )
    handles = []
    banded = False
    for k, axis in enumerate("xyz"):
        colour = style.COMPONENT_COLOURS[k]
        spread = None if sigma is None else sigma[:, k]
        banded = style.band(ax, time, transport[:, k], spread, colour) or banded
        ax.plot(time, transport[:, k], color=colour, linestyle="-", linewidth=2.0)
        ax.plot(time, direct[:, k], color="black", linestyle="--", linewidth=1.0)
        if marks is not None:
            style.mark_samples(ax, marks[0], marks[1][:, k], colour)
        handles.append(style.line_handle(f"{symbol}_{axis}", color=colour, linewidth=2.0))
    handles.append(style.line_handle("transport (solid)", color="0.4", linestyle="-"))
    handles.append(style.line_handle("direct (dashed)", color="black", linestyle="--"))
    if marks is not None:
        handles.append(style.samples_handle())
    if banded:
        handles.append(style.band_handle())
    style.legend(ax, handles, loc="best", ncols=2)


def _difference_panel(ax: Axes, result: AnalysisResult) -> None:
    mav = result.mav
    dv, v_scale = difference_norms(mav.velocity.transport, mav.velocity.direct)
    da, a_scale = difference_norms(mav.acceleration.transport, mav.acceleration.direct)
    floor = zero_floor([dv, da], max(v_scale, a_scale))
    style.time_axes(
        ax,
        result.time,
        ylabel=f"|transport {style.MINUS} direct|",
        title="Difference of the two approaches",
    )
    style.log_axis(ax)
    ax.axhline(floor, color="0.5", linestyle=":", linewidth=1.0)
    handles = []
    for values, colour, label in (
        (dv, "tab:blue", f"|v_transport {style.MINUS} v_direct| [{style.VELOCITY}]"),
        (da, "tab:orange", f"|a_transport {style.MINUS} a_direct| [{style.ACCELERATION}]"),
    ):
        zero = np.ma.filled(values == 0, False)
        (line,) = ax.plot(
            result.time,
            np.ma.masked_where(zero, values),
            color=colour,
            marker=".",
            markersize=4,
            linewidth=1.0,
            label=label,
        )
        handles.append(line)
        if zero.any():
            ax.plot(
                result.time[zero],
                np.full(int(zero.sum()), floor),
                linestyle="none",
                marker="v",
                markersize=5,
                color=colour,
            )
    highest = max(float(d.max()) if d.count() else floor for d in (dv, da))
    # Room above the data for the legend: four decades over the largest difference.
    ax.set_ylim(floor / 3, max(highest, floor) * 1e4)
    consistency = result.consistency
    for symbol, comparison in (("v", consistency.velocity), ("a", consistency.acceleration)):
        handles.append(style.line_handle(_verdict(symbol, comparison), linestyle="none"))
    handles.append(
        style.line_handle(
            f"▽ exact zero, drawn at {floor:.0e} (dotted)",
            color="0.5",
            linestyle=":",
        )
    )
    style.legend(ax, handles, loc="upper left", fontsize=style.font_size("legend.fontsize") - 0.5)


def _verdict(symbol: str, comparison: Agreement) -> str:
    relation = "≤" if comparison.passed else "> (DISAGREE)"
    return (
        f"{symbol}: max rel. diff. {comparison.max_rel:.1e} "
        f"{relation} tol. {comparison.tolerance:.0e}"
    )


_COMPONENT_PANELS = (("velocity", "v", style.VELOCITY), ("acceleration", "a", style.ACCELERATION))
"""The bottom row's first two panels: the MAV's quantity (its attribute), symbol and unit."""


def draw(fig: Figure, result: AnalysisResult, samples: AnalysisResult | None = None) -> None:
    """Fill ``fig`` with the 2 x 3 comparison panels of ``result``, dots at ``samples``."""
    axes = fig.subplots(2, 3, sharex=True)
    _intrinsic_panels(list(axes[0]), result, samples)
    mav = result.mav
    marked = samples.mav if samples else None
    uncertainty = style.uncertainty_of(result)
    sigma = None if uncertainty is None else uncertainty.mav
    for ax, (quantity, symbol, unit) in zip(axes[1][:2], _COMPONENT_PANELS, strict=True):
        both = getattr(mav, quantity)
        _component_panel(
            ax,
            result.time,
            both.transport,
            both.direct,
            symbol=symbol,
            unit=unit,
            title=f"MAV {quantity}, {style.GS_FRAME}",
            marks=(samples.time, getattr(marked, quantity).transport)
            if samples and marked
            else None,
            sigma=None if sigma is None else getattr(sigma, quantity).transport,
        )
    # The difference is rounding noise: drawn at the requested samples, which the
    # consistency report measures, not on the dense grid.
    _difference_panel(axes[1][2], samples or result)
    fig.suptitle(
        "MAV kinematics from the ground station, two ways:\n"
        "transport theorem (solid) vs direct differentiation of r(t) = R + Q rbar (dashed)",
        fontsize=style.font_size("axes.titlesize") + 1,
    )
