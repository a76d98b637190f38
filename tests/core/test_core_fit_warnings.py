"""Fit warnings are decided in core: ``core.analyze`` on fitted bodies returns them."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.examples import REPORT_MOTHERSHIP
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.samples import Samples

ROOT = Path(__file__).resolve().parents[2]
DATA = read_columnar((ROOT / "examples" / "mav_data.txt").read_bytes())
GRID = np.linspace(float(DATA.t[0]), float(DATA.t[-1]), 80)


def test_analyze_on_the_reports_fit_returns_its_quality_then_derivative_warnings() -> None:
    # The report's quadratic for rbar_B (R^2 = 0.076), and a line for rbar_N that
    # makes the relative acceleration's N component identically zero.
    mav = fit_polynomial(DATA, [4, 1, 2])
    result = analyze(compile_trajectory(REPORT_MOTHERSHIP), mav, GRID)
    heads = [w.split(":")[0] for w in result.warnings]
    assert heads[:3] == ["mav component N", "mav component B", "mav component N"]
    assert "explains" in result.warnings[0]
    assert "R^2 = 0.0757" in result.warnings[1]
    assert result.warnings[2] == (
        "mav component N: polynomial degree 1 makes the 2nd derivative identically zero;"
        " the relative acceleration will miss it"
    )
    # The checks' caveats stay apart: the consistency report is the core's own.
    assert not set(result.warnings) & set(result.consistency.warnings)


def test_warnings_come_body_by_body_and_chunking_changes_nothing() -> None:
    t = DATA.t
    r = np.column_stack([t * np.cos(t), t * np.sin(2 * t), t])
    mothership = fit_polynomial(Samples(t, r), [3, 8, 8])
    mav = fit_polynomial(DATA, [4, 7, 2])
    whole = analyze(mothership, mav, GRID)
    ours = [w for w in whole.warnings if w.startswith("mothership")]
    assert ours
    assert whole.warnings[: len(ours)] == ours  # the mothership's first
    assert ours[0] == (
        "mothership component x: polynomial degree 3 makes the 4th derivative identically zero;"
        " the angular acceleration will miss it"
    )
    assert all("1-sigma band" in w for w in ours[1:])  # then its bands
    assert whole.warnings[len(ours)].startswith("mav component B: the polynomial of degree 2")
    assert analyze(mothership, mav, GRID, chunk_size=16).warnings == whole.warnings


def test_expressions_get_no_fit_warnings() -> None:
    result = analyze(
        compile_trajectory(REPORT_MOTHERSHIP),
        compile_trajectory(["cos(t)", "sin(2*t)", "cos(2*t)"]),
        GRID,
    )
    assert result.warnings == []
