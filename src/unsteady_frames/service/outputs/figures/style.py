"""Shared look and helpers of every figure: one place for colours, labels and output.

Thread safety
-------------
Figures are built with :class:`matplotlib.figure.Figure` and rendered by their
own :class:`~matplotlib.backends.backend_agg.FigureCanvasAgg`; pyplot and its
global figure manager are never imported.  Nothing here goes through
matplotlib's mathtext parser (one shared parser instance): labels contain no
``$`` and the log-axis tick labels are written with Unicode superscripts by
:func:`log_axis`.  Every figure is therefore private to the thread that draws it.
"""

from __future__ import annotations

import io
import re
from collections.abc import Sequence
from typing import Any

import matplotlib
import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.layout_engine import ConstrainedLayoutEngine
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
from mpl_toolkits.mplot3d import Axes3D
from PIL import Image

from unsteady_frames.core.result import AnalysisResult

matplotlib.rcParams["svg.fonttype"] = "none"
"""SVG text as <text> elements (searchable, selectable), not glyph paths.  Set once
at import, never toggled: matplotlib's SVG writer reads the global rcParam while it
renders, and a per-call rc_context would race between threads."""

DPI = 100
"""Pixels per inch at the reference size: 1200 x 800 pixels is a 12 x 8 inch figure."""

REFERENCE_SIZE: tuple[int, int] = (1200, 800)
"""The size the figures are laid out for (pixels)."""

FRENET_COLOURS: dict[str, str] = {"T": "tab:green", "N": "tab:blue", "B": "tab:red"}
"""Tangent green, normal blue, binormal red, as in the report's Fig. 2."""

MOTHERSHIP_COLOUR = "tab:red"
MAV_COLOUR = "tab:blue"
"""The report's Fig. 4: the mothership's path red, the MAV's blue."""

COMPONENT_COLOURS: tuple[str, str, str] = ("tab:blue", "tab:orange", "tab:purple")
"""x, y, z (or T, N, B components of a position) in component plots."""

TRANSPORT_STYLE: dict[str, Any] = {"color": "tab:red", "linestyle": "-", "linewidth": 2.0}
DIRECT_STYLE: dict[str, Any] = {"color": "black", "linestyle": "--", "linewidth": 1.4}
"""Transport theorem solid, direct differentiation dashed on top of it."""

MINUS = "\u2212"
"""The minus sign of labels: U+2212, as matplotlib draws its own tick labels, not the hyphen."""
SIGMA = "\u03c3"
"""Greek small sigma (U+03C3), the standard deviation in labels."""

LENGTH = "length"
VELOCITY = "length/time"
ACCELERATION = "length/time²"

GS_FRAME = "GS components"
FRENET_FRAME = "Frenet components (T, N, B)"

TIME_LABEL = "t [time]"

_FONT_SIZES = {
    "font.size": 10.0,
    "axes.titlesize": 11.0,
    "axes.labelsize": 10.0,
    "legend.fontsize": 9.0,
    "xtick.labelsize": 9.0,
    "ytick.labelsize": 9.0,
}


def figure_dpi(width: int, height: int) -> float:
    """Pixels per inch of a ``width`` x ``height`` figure.

    ``DPI`` at :data:`REFERENCE_SIZE`, and the square root of the linear scale
    elsewhere: a 400 x 300 figure is drawn at 58 dpi (fonts shrink by 0.58,
    not by 3, and the panels keep room for their labels), a 2400 x 1600 one
    at 141 dpi (sharper, with more room for the data).
    """
    scale = min(width / REFERENCE_SIZE[0], height / REFERENCE_SIZE[1])
    return DPI * float(np.sqrt(scale))


def new_figure(width: int, height: int) -> Figure:
    """Create a blank figure of ``width`` x ``height`` pixels with constrained layout.

    The half pixel added to the size keeps Agg's truncation to whole pixels
    from losing one (``201 / 100 * 100`` is ``200.99999999999997``).
    """
    dpi = figure_dpi(width, height)
    layout = ConstrainedLayoutEngine(w_pad=0.06, h_pad=0.06, wspace=0.04, hspace=0.04)
    fig = Figure(figsize=((width + 0.5) / dpi, (height + 0.5) / dpi), dpi=dpi, layout=layout)
    FigureCanvasAgg(fig)
    return fig


def font_size(key: str) -> float:
    """Return the font size (points) this package uses for ``key`` (an rcParams name)."""
    return _FONT_SIZES[key]


def axis_label(quantity: str, unit: str, frame: str | None = None) -> str:
    """``"speed |R'| [length/time]"`` or, with a frame, ``"x [length], GS components"``."""
    text = f"{quantity} [{unit}]"
    return f"{text}, {frame}" if frame else text


def style_axes(ax: Axes, *, title: str | None = None) -> None:
    """Grid, tick and title sizes shared by every 2D and 3D axes."""
    ax.grid(True, alpha=0.35)
    ax.tick_params(labelsize=_FONT_SIZES["xtick.labelsize"])
    if title:
        ax.set_title(title, fontsize=_FONT_SIZES["axes.titlesize"])


def time_axes(
    ax: Axes, time: np.ndarray, *, ylabel: str, title: str | None = None, xlabel: bool = True
) -> None:
    """Set up a plot against time: x from the first to the last sample, labelled axes.

    ``xlabel=False`` leaves the time label to the panel below (shared axes).
    """
    style_axes(ax, title=title)
    ax.set_xlim(float(time[0]), float(time[-1]))
    if xlabel:
        ax.set_xlabel(TIME_LABEL, fontsize=_FONT_SIZES["axes.labelsize"])
    ax.set_ylabel(ylabel, fontsize=_FONT_SIZES["axes.labelsize"])


def legend(ax: Axes, handles: Sequence[Any] | None = None, **kwargs: Any) -> None:
    """Draw a legend inside ``ax`` in the shared style (framed, slightly transparent)."""
    kwargs.setdefault("fontsize", _FONT_SIZES["legend.fontsize"])
    kwargs.setdefault("framealpha", 0.85)
    if handles is None:
        drawn = ax.legend(**kwargs)
    else:
        drawn = ax.legend(handles=list(handles), **kwargs)
    # A legend inside the axes must not steer constrained layout: at small
    # sizes one wider than its panel would collapse the whole layout.
    drawn.set_in_layout(False)


def line_handle(label: str, **style: Any) -> Line2D:
    """Make a legend entry that is not drawn anywhere (for arrows and line styles)."""
    return Line2D([], [], label=label, **style)


SAMPLE_MARK_STYLE: dict[str, Any] = {
    "linestyle": "none",
    "marker": "o",
    "markersize": 2.8,
    "markeredgewidth": 0.0,
    "zorder": 3,
}
"""The requested samples on a curve drawn on a denser grid."""

SAMPLES_LABEL = "requested samples"


def mark_samples(ax: Axes, time: np.ndarray, values: Any, colour: str) -> None:
    """Dots at the requested samples (masked values are left out)."""
    ax.plot(time, values, color=colour, **SAMPLE_MARK_STYLE)


def samples_handle(colour: str = "0.25") -> Line2D:
    """Make the legend entry of :func:`mark_samples`."""
    return line_handle(SAMPLES_LABEL, color=colour, **SAMPLE_MARK_STYLE)


FRAME_REASONS: tuple[str, ...] = ("zero_speed", "zero_curvature")
"""Degeneracies that leave a Frenet frame undefined (an Euler-angle singularity does not)."""


def shade_degenerate(
    ax: Axes,
    result: AnalysisResult,
    bodies: Sequence[str],
    reasons: Sequence[str] = FRAME_REASONS,
) -> bool:
    """Shade the time intervals where the Frenet frame of ``bodies`` is undefined.

    Each reported :class:`~unsteady_frames.core.consistency_report.FlaggedInterval` of one of
    ``bodies`` for one of ``reasons`` becomes a grey band, half a time step
    wider on each side so that a single sample shows.  Returns whether
    anything was shaded, so the caller can add :data:`UNDEFINED_HANDLE_STYLE`
    to its legend.
    """
    shaded = False
    step = float(np.median(np.diff(result.time))) if result.time.size > 1 else 0.0
    for interval in result.consistency.degenerate:
        if interval.body in bodies and interval.reason in reasons:
            ax.axvspan(
                interval.start - step / 2,
                interval.stop + step / 2,
                color="0.6",
                alpha=0.25,
                linewidth=0,
            )
            shaded = True
    return shaded


UNDEFINED_HANDLE_STYLE: dict[str, Any] = {"color": "0.6", "alpha": 0.4, "linewidth": 8}
"""Legend entry of :func:`shade_degenerate`'s bands."""


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _decade_label(value: float, _position: float) -> str:
    if value <= 0 or not np.isfinite(value):
        return ""
    exponent = np.log10(value)
    if abs(exponent - round(exponent)) > 1e-9:
        return ""
    return "10" + str(round(exponent)).translate(_SUPERSCRIPT)


def log_axis(ax: Axes) -> None:
    """Make the y axis logarithmic, labelled 10⁻¹⁵, 10⁻¹⁴, ... without mathtext."""
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(LogLocator(base=10.0, numticks=12))
    ax.yaxis.set_major_formatter(FuncFormatter(_decade_label))
    ax.yaxis.set_minor_formatter(NullFormatter())


def valid_rows(*arrays: np.ndarray) -> np.ndarray:
    """Return the indices of the samples where every (masked) array is defined and finite."""
    keep: np.ndarray | None = None
    for array in arrays:
        data = np.ma.getdata(array)
        mask = np.ma.getmaskarray(array)
        ok = ~mask & np.isfinite(data)
        if ok.ndim > 1:
            ok = ok.all(axis=tuple(range(1, ok.ndim)))
        keep = ok if keep is None else keep & ok
    assert keep is not None
    return np.flatnonzero(keep)


def arrow_samples(count: int, valid: np.ndarray, wanted: int = 12) -> np.ndarray:
    """About ``wanted`` evenly spaced sample indices, taken among ``valid`` ones."""
    if valid.size == 0:
        return valid
    if valid.size <= wanted:
        return valid
    targets = np.linspace(0, count - 1, wanted)
    picks = valid[np.abs(valid[None, :] - targets[:, None]).argmin(axis=1)]
    return np.unique(picks)


def equal_aspect_3d(
    ax: Axes3D, points: np.ndarray, *, pad: float = 0.05, zoom: float = 0.92
) -> None:
    """Equal scale on the three axes of ``ax``, framing ``points`` (shape (M, 3)).

    Limits are the data's bounding box, padded; a flat direction is widened
    to a tenth of the largest extent so the box keeps a visible depth, and
    ``set_box_aspect`` gets the resulting ranges so a unit is the same length
    along x, y and z.  ``zoom`` below 1 leaves room inside the axes for the
    axis labels, which constrained layout does not see in 3D.
    """
    finite = points[np.isfinite(points).all(axis=1)]
    if finite.size == 0:
        finite = np.zeros((1, 3))
    low = finite.min(axis=0)
    high = finite.max(axis=0)
    centre = (low + high) / 2
    extent = high - low
    largest = float(extent.max())
    if largest <= 0:
        largest = 1.0
    extent = np.maximum(extent, 0.1 * largest) * (1 + 2 * pad)
    ax.set_xlim(centre[0] - extent[0] / 2, centre[0] + extent[0] / 2)
    ax.set_ylim(centre[1] - extent[1] / 2, centre[1] + extent[1] / 2)
    ax.set_zlim(centre[2] - extent[2] / 2, centre[2] + extent[2] / 2)
    ax.set_box_aspect((float(extent[0]), float(extent[1]), float(extent[2])), zoom=zoom)


def axes_3d_labels(ax: Axes3D, labels: Sequence[str]) -> None:
    """Label the x, y and z axes of a 3D axes, set a little off the ticks.

    The panes are a very light grey with a light grid: quieter than
    matplotlib's default grey, and a smaller PNG.
    """
    size = _FONT_SIZES["axes.labelsize"]
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_pane_color((0.965, 0.965, 0.965, 1.0))
        axis._axinfo["grid"].update(color="0.85", linewidth=0.6)
    ax.set_xlabel(labels[0], fontsize=size, labelpad=8)
    ax.set_ylabel(labels[1], fontsize=size, labelpad=8)
    ax.set_zlabel(labels[2], fontsize=size, labelpad=6)


def save(fig: Figure, fmt: str, width: int, height: int) -> bytes:
    """Render ``fig`` to PNG or SVG bytes.

    PNG is ``width`` x ``height`` pixels, 8-bit RGB (the figure is opaque, so
    the alpha channel matplotlib writes would only add about 10 % of bytes).
    SVG text is text (``svg.fonttype: none``), in the viewer's font.  The SVG's
    ``width`` and ``height`` attributes say ``"<width>px"`` and
    ``"<height>px"`` (matplotlib writes points, 72 per inch; its ``viewBox``
    is kept, so the drawing scales to the asked pixel size).  Timestamps and
    the producing software are left out: equal inputs give equal PNG bytes.
    SVG element ids stay random (matplotlib salts them from the global
    ``svg.hashsalt`` rcParam, which this package leaves alone).
    """
    buffer = io.BytesIO()
    if fmt == "png":
        canvas = fig.canvas
        assert isinstance(canvas, FigureCanvasAgg)
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
        Image.fromarray(np.ascontiguousarray(rgba[..., :3])).save(buffer, format="png")
        return buffer.getvalue()
    if fmt == "svg":
        fig.savefig(buffer, format="svg", metadata={"Date": None})  # always 72 dpi
        return _svg_pixel_size(buffer.getvalue(), width, height)
    raise ValueError(f"Expected format 'png' or 'svg'; got {fmt!r}.")


_SVG_ROOT = re.compile(rb"<svg\b[^>]*>")


def _svg_pixel_size(svg: bytes, width: int, height: int) -> bytes:
    match = _SVG_ROOT.search(svg)
    if match is None:  # pragma: no cover - matplotlib always writes a root element
        raise RuntimeError("matplotlib wrote an SVG without an <svg> element")
    root = match.group(0)
    root = re.sub(rb'\swidth="[^"]*"', b' width="%dpx"' % width, root, count=1)
    root = re.sub(rb'\sheight="[^"]*"', b' height="%dpx"' % height, root, count=1)
    return svg[: match.start()] + root + svg[match.end() :]


BAND_SIGMAS = 2.0
"""Figures draw uncertainty bands at this many sigma (the 2-sigma band holds ~95 %)."""

BAND_ALPHA = 0.22


def uncertainty_of(result: Any) -> Any:
    """Return the 1-sigma result tree drawn as bands (``RunResult.uncertainty``), or None."""
    return getattr(result, "uncertainty", None)


def band(ax: Axes, time: np.ndarray, values: Any, sigma: Any, colour: str) -> bool:
    """Shade values ± BAND_SIGMAS sigma (gaps where either is masked); False if sigma is all 0."""
    if sigma is None:
        return False
    centre: np.ndarray = np.ma.filled(np.ma.asarray(values, dtype=float), np.nan)
    width = BAND_SIGMAS * np.ma.filled(np.ma.asarray(sigma, dtype=float), np.nan)
    if not np.nanmax(np.abs(width), initial=0.0) > 0:
        return False
    ax.fill_between(
        time, centre - width, centre + width, color=colour, alpha=BAND_ALPHA, linewidth=0
    )
    return True


def band_handle() -> Line2D:
    """Legend entry of the bands."""
    return line_handle(
        f"± {BAND_SIGMAS:g}{SIGMA} band (data noise, linear)", color="0.4", alpha=0.3, lw=8
    )
