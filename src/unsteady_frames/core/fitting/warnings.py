"""The prose of the fit warnings: derivatives a fit cannot supply, fits that miss their data.

Derivatives above a fit's degree are exactly zero.  :func:`derivative_warnings`
says when that starves a quantity of a derivative it needs (the mothership's
R feeds derivatives up to the 4th, the MAV's rbar up to the 2nd, math.md
section 5); :func:`quality_warnings` when a fit explains too little of its data.
"""

from __future__ import annotations

from collections.abc import Sequence

from unsteady_frames.core.fitting.report import ComponentFitReport, FitReport

NEEDED_ORDER: dict[str, int] = {"mothership": 4, "mav": 2}
"""Highest derivative each body's trajectory must supply (math.md section 5)."""

COMPONENT_NAMES: dict[str, tuple[str, str, str]] = {
    "mothership": ("x", "y", "z"),
    "mav": ("T", "N", "B"),
}
"""How the components of each body are named in warnings."""

_CONSEQUENCES: dict[str, dict[int, tuple[str, ...]]] = {
    "mothership": {
        1: ("the speed", "the tangent"),
        2: ("the curvature", "the normal and binormal"),
        3: ("the torsion", "the angular velocity"),
        4: ("the angular acceleration",),
    },
    "mav": {1: ("the relative velocity",), 2: ("the relative acceleration",)},
}
"""What each derivative of a body's trajectory feeds, for the warnings."""


def body_warnings(report: FitReport, body: str) -> list[str]:
    """Warn about one fitted body: poor fits first, then derivatives it cannot supply.

    Parameters
    ----------
    report : FitReport
        The body's fit.
    body : {"mothership", "mav"}
        The body as messages name it: ``"mav"`` for the MAV's rbar (the
        request field that describes the MAV); it also chooses
        ``NEEDED_ORDER[body]``.

    Returns
    -------
    list of str
        :func:`quality_warnings`, then :func:`derivative_warnings`.
    """
    return [
        *quality_warnings(report, body),
        *derivative_warnings(report, NEEDED_ORDER[body], body),
    ]


def derivative_warnings(
    report: FitReport,
    needed_order: int,
    body: str,
    *,
    component_names: Sequence[str] | None = None,
) -> list[str]:
    """Flag fits whose degree is too low for the derivatives they must supply.

    A polynomial of degree d < needed_order has identically zero derivatives
    above d (not flagged when ``"auto"`` chose d and the fit reproduces the
    data to rounding: such data has no higher derivatives); a spline of
    degree k <= needed_order has a piecewise-constant k-th derivative (it
    jumps at the knots) and zero ones above.

    Parameters
    ----------
    report : FitReport
    needed_order : int
        Highest derivative the body's trajectory feeds: ``NEEDED_ORDER[body]``
        (4 for the mothership R, 2 for the MAV rbar).
    body : str
        Named in the messages; ``"mothership"`` and ``"mav"`` also choose the
        component names (x, y, z and T, N, B) and the consequences named.
    component_names : sequence of 3 str, optional
        Overrides the component names.

    Returns
    -------
    list of str
        One message per deficient component, e.g. "mothership component x:
        polynomial degree 3 makes the 4th derivative identically zero; the
        angular acceleration will miss it".
    """
    names = component_names or COMPONENT_NAMES.get(body, ("1", "2", "3"))
    feeds = _CONSEQUENCES.get(body, {})
    messages = []
    for fit in report.components:
        if _exact_automatic_polynomial(fit):
            continue
        zero = list(range(fit.degree + 1, needed_order + 1))
        parts = []
        if fit.method == "spline" and fit.degree <= needed_order:
            parts.append(
                (
                    f"the {_orders([fit.degree])} piecewise constant (it jumps at the knots)",
                    f"{_named([fit.degree], feeds)} will jump at the knots",
                )
            )
        if zero:
            pronoun = "it" if len(zero) == 1 else "them"
            parts.append(
                (
                    f"the {_orders(zero)} identically zero",
                    f"{_named(zero, feeds)} will miss {pronoun}",
                )
            )
        if parts:
            effects = " and ".join(effect for effect, _ in parts)
            consequences = "; ".join(consequence for _, consequence in parts)
            messages.append(
                f"{body} component {names[fit.component]}: {fit.method} degree {fit.degree} "
                f"makes {effects}; {consequences}"
            )
    return messages


EXACT_R_SQUARED = 1.0 - 1e-12
"""An automatic polynomial fit this good (or of constant data) is the data's own law."""

POOR_FIT_R_SQUARED = 0.9
"""Below this R^2 a fit explains too little of its data to be trusted silently."""


def quality_warnings(
    report: FitReport, body: str, *, component_names: Sequence[str] | None = None
) -> list[str]:
    """Flag fits that do not follow their data: R^2 below ``POOR_FIT_R_SQUARED``.

    The report's own choice, a quadratic for rbar_B = cos 2t, has R^2 = 0.08:
    its kinematics would describe the fit, not the vehicle.

    Returns
    -------
    list of str
        One message per poor component, e.g. "mav component B: the polynomial
        of degree 2 explains 8% of the data's variance (R^2 = 0.076, residual
        rms 0.687); raise the degree or use "auto"".
    """
    names = component_names or COMPONENT_NAMES.get(body, ("1", "2", "3"))
    messages = []
    for fit in report.components:
        if fit.r_squared is None or fit.r_squared >= POOR_FIT_R_SQUARED:
            continue
        what = f"polynomial of degree {fit.degree}" if fit.method == "polynomial" else "spline"
        messages.append(
            f"{body} component {names[fit.component]}: the {what} explains "
            f"{max(fit.r_squared, 0.0):.0%} of the data's variance (R^2 = {fit.r_squared:.3g}, "
            f'residual rms {fit.rms_residual:.3g}); raise the degree or use "auto"'
        )
    return messages


def _exact_automatic_polynomial(fit: ComponentFitReport) -> bool:
    """Tell whether AICc chose the degree and the fit reproduces the data to rounding.

    Such a component (``z = t`` sampled without noise, a constant) really has
    zero higher derivatives, so a low degree is no reason for a warning.
    """
    exact = fit.r_squared is None or fit.r_squared >= EXACT_R_SQUARED
    return fit.method == "polynomial" and fit.selection is not None and exact


def _ordinal(k: int) -> str:
    return f"{k}{ {1: 'st', 2: 'nd', 3: 'rd'}.get(k if k < 20 else k % 10, 'th') }"


def _orders(ks: list[int]) -> str:
    """'4th derivative', '3rd and 4th derivatives', '2nd to 4th derivatives'."""
    if len(ks) == 1:
        return f"{_ordinal(ks[0])} derivative"
    if len(ks) == 2:
        return f"{_ordinal(ks[0])} and {_ordinal(ks[1])} derivatives"
    return f"{_ordinal(ks[0])} to {_ordinal(ks[-1])} derivatives"


def _named(ks: list[int], feeds: dict[int, tuple[str, ...]]) -> str:
    """Name what the derivatives ks feed: 'the torsion, the angular velocity and ...'."""
    named = [name for k in ks for name in feeds.get(k, ())]
    if not named:
        return f"everything built from the {_orders(ks)}"
    return named[0] if len(named) == 1 else ", ".join(named[:-1]) + " and " + named[-1]
