"""unsteady_frames.core.published against an independent transcription of the report's MATLAB.

The table's figures on the report's example must equal those of
:mod:`matlab_reference` (per-sample mpmath at 60 digits, written apart from
the code) to 1e-12; each single fix must move the discrepancy the way the
mechanism says; and the corrected path must never import unsteady_frames.core.published.
"""

from __future__ import annotations

import ast
import functools
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from matlab_reference import MatlabSeries, matlab_series, max_relative
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP, REPORT_SAMPLES
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.published import (
    FORMULA_ERRORS,
    AblationRow,
    ErrataResult,
    errata_analysis,
)
from unsteady_frames.core.published.ablation import published_grid
from unsteady_frames.core.published.formulas import published_kinematics

ROOT = Path(__file__).resolve().parents[2]
NAMES = [e.name for e in FORMULA_ERRORS]
AGREEMENT = 1e-12
"""The table against the transcription: both exact to ~1e-15; 1e-12 leaves room for rounding."""
ROUNDING = 1e-13
"""A discrepancy this small is rounding: the approaches agree (they are exact to ~5e-16)."""


def _grid() -> np.ndarray:
    return np.linspace(0.0, 2.0 * np.pi, REPORT_SAMPLES)


@functools.cache
def _errata() -> ErrataResult:
    return errata_analysis(
        compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV), _grid()
    )


@functools.cache
def _reference(errors: frozenset[str]) -> MatlabSeries:
    times = _grid()
    if "euler_atan" in errors:
        times[0] = 1e-4  # the MATLAB's time(1,:) = .0001
    return matlab_series(REPORT_MOTHERSHIP, REPORT_MAV, times.tolist(), errors)


def _row(label: str) -> AblationRow:
    return next(row for row in _errata().rows if row.label == label)


def _assert_row_matches_reference(row: AblationRow) -> None:
    m = _reference(frozenset(row.errors_in))
    pairs = {
        ("velocity", "approaches"): (m.velocity_transport, m.velocity_direct, m.velocity_truth),
        ("velocity", "transport_vs_truth"): (
            m.velocity_transport,
            m.velocity_truth,
            m.velocity_truth,
        ),
        ("velocity", "direct_vs_truth"): (m.velocity_direct, m.velocity_truth, m.velocity_truth),
        ("acceleration", "approaches"): (
            m.acceleration_transport,
            m.acceleration_direct,
            m.acceleration_truth,
        ),
        ("acceleration", "transport_vs_truth"): (
            m.acceleration_transport,
            m.acceleration_truth,
            m.acceleration_truth,
        ),
        ("acceleration", "direct_vs_truth"): (
            m.acceleration_direct,
            m.acceleration_truth,
            m.acceleration_truth,
        ),
    }
    for (quantity, comparison), (x, y, truth) in pairs.items():
        expected, index = max_relative(x, y, truth)
        got = getattr(getattr(row, quantity), comparison)
        where = f"{row.label}: {quantity}.{comparison}"
        assert got.max_rel == pytest.approx(expected, rel=AGREEMENT, abs=AGREEMENT), where
        if expected > ROUNDING:  # the peak of a rounding-level difference is noise
            assert got.at_index == index, where


def test_published_row_matches_the_matlab_transcription_to_1e12() -> None:
    row = _row("published")
    assert row.errors_in == tuple(NAMES)
    assert row.first_sample_moved
    assert row.samples == REPORT_SAMPLES
    _assert_row_matches_reference(row)
    # The figures themselves, pinned (report example, 100 samples): see docs/errata.md.
    assert row.velocity.approaches.max_rel == pytest.approx(0.8195, abs=1e-4)
    assert row.acceleration.approaches.max_rel == pytest.approx(5.026, abs=1e-3)
    assert row.velocity.transport_vs_truth.max_rel == pytest.approx(1.032, abs=1e-3)
    assert row.acceleration.transport_vs_truth.max_rel == pytest.approx(4.899, abs=1e-3)


@pytest.mark.slow
@pytest.mark.parametrize(
    "label",
    ["corrected", *(f"fixed: {n}" for n in NAMES), *(f"only: {n}" for n in NAMES)],
)
def test_every_row_matches_the_matlab_transcription(label: str) -> None:
    _assert_row_matches_reference(_row(label))


def test_the_direct_approach_carries_only_the_transpose_error() -> None:
    """Section VI differentiates r = R + G rbar: no omega, no angles, no lever arm."""
    published = _row("published")
    for row in _errata().rows:
        for quantity in ("velocity", "acceleration"):
            got = getattr(row, quantity).direct_vs_truth.max_rel
            if "transpose" in row.errors_in:
                expected = getattr(published, quantity).direct_vs_truth.max_rel
                assert got == pytest.approx(expected, rel=1e-12), row.label
                assert got > 0.5, row.label
            else:
                assert got < ROUNDING, row.label


def test_velocity_does_not_see_the_lever_arm_error() -> None:
    """full_position changes only alpha x r and w x (w x r): a, never v."""
    rows = {frozenset(row.errors_in): row for row in _errata().rows}
    pairs = 0
    for errors, row in rows.items():
        twin = rows.get(errors ^ {"full_position"})
        if twin is None:
            continue
        pairs += 1
        assert row.velocity.approaches.max_rel == pytest.approx(
            twin.velocity.approaches.max_rel, rel=1e-12
        )
    assert pairs >= 4


def test_each_single_fix_moves_the_discrepancy_the_way_the_table_says() -> None:
    published, corrected = _row("published"), _row("corrected")
    # Fixing the lever arm alone shrinks a's disagreement tenfold and leaves v as it was.
    fixed_lever = _row("fixed: full_position")
    assert (
        fixed_lever.acceleration.approaches.max_rel < published.acceleration.approaches.max_rel / 5
    )
    assert fixed_lever.velocity.approaches.max_rel == published.velocity.approaches.max_rel
    # Fixing the transpose alone makes the direct approach exact, not the transport theorem.
    fixed_transpose = _row("fixed: transpose")
    assert fixed_transpose.velocity.direct_vs_truth.max_rel < ROUNDING
    assert fixed_transpose.velocity.transport_vs_truth.max_rel > 1.0
    # The lever arm left in alone: v exact, a off by more than the truth's largest value.
    only_lever = _row("only: full_position")
    assert only_lever.velocity.approaches.max_rel < ROUNDING
    assert only_lever.acceleration.transport_vs_truth.max_rel > 1.0
    # Each of the others left in alone spoils v as well as a.
    for name in ("transpose", "euler_atan", "omega_components"):
        row = _row(f"only: {name}")
        assert row.velocity.transport_vs_truth.max_rel > 0.1, name
        assert row.acceleration.transport_vs_truth.max_rel > 0.1, name
    # Fixing any one error alone is not enough: every "fixed" row is still off.
    for name in NAMES:
        row = _row(f"fixed: {name}")
        assert row.acceleration.transport_vs_truth.max_rel > 0.5, name
    for quantity in ("velocity", "acceleration"):
        for comparison in ("approaches", "transport_vs_truth", "direct_vs_truth"):
            assert getattr(getattr(corrected, quantity), comparison).max_rel < ROUNDING


def test_only_the_atan_variants_move_the_first_sample() -> None:
    for row in _errata().rows:
        assert row.first_sample_moved == ("euler_atan" in row.errors_in), row.label
    assert _errata().published_time[0] == 1e-4
    assert _errata().time[0] == 0.0


def test_a_grid_not_starting_at_zero_is_not_moved() -> None:
    grid = np.linspace(0.5, 2.0, 9)
    assert np.array_equal(published_grid(grid), grid)
    crowded = np.array([0.0, 5e-5, 1.0])
    assert np.array_equal(published_grid(crowded), crowded)


def test_a_move_onto_an_undefined_sample_is_not_made() -> None:
    """Rbar blows up at t = 1e-4: the report's move would leave no usable sample."""
    mav = compile_trajectory(["1/(t - 0.0001)", "0", "0"])
    result = errata_analysis(compile_trajectory(REPORT_MOTHERSHIP), mav, np.array([0.0]))
    assert result.published_time.tolist() == [0.0]
    assert not any(row.first_sample_moved for row in result.rows)
    assert result.published_defined.tolist() == [False]  # the atan's 0/0 is reported, not moved


def test_the_atan_division_by_zero_at_t0_is_undefined_not_nan() -> None:
    """At t = 0, G23 = 0 exactly: the report's atan(G13 / -G23) is 0/0 in its rates."""
    mothership = compile_trajectory(REPORT_MOTHERSHIP)
    mav = compile_trajectory(REPORT_MAV)
    t = np.array([0.0, 5e-5, 1.0])  # too crowded to move
    kinematics = published_kinematics(mothership.derivatives(t, 4), mav.derivatives(t, 2), NAMES)
    assert kinematics.defined.tolist() == [False, True, True]
    assert np.isfinite(kinematics.acceleration_transport).all()
    result = errata_analysis(mothership, mav, t)
    assert result.published_defined.tolist() == [False, True, True]
    assert result.rows[0].samples == 2


def test_all_fixed_long_way_equals_the_corrected_core() -> None:
    """Omega from correct Euler rates, mapped by Q, and alpha = omega': the Darboux pair."""
    corrected = _errata().corrected
    mothership = compile_trajectory(REPORT_MOTHERSHIP)
    mav = compile_trajectory(REPORT_MAV)
    t = _grid()
    k = published_kinematics(mothership.derivatives(t, 4), mav.derivatives(t, 2), [])
    omega = np.ma.getdata(corrected.frame_motion.angular_velocity.darboux)
    alpha = np.ma.getdata(corrected.frame_motion.angular_acceleration)
    assert np.abs(k.angular_velocity - omega).max() <= 1e-12 * np.abs(omega).max()
    assert np.abs(k.angular_acceleration - alpha).max() <= 1e-12 * np.abs(alpha).max()


def test_unknown_error_name_is_rejected() -> None:
    t = np.array([1.0])
    mothership = compile_trajectory(REPORT_MOTHERSHIP).derivatives(t, 4)
    mav = compile_trajectory(REPORT_MAV).derivatives(t, 2)
    with pytest.raises(ValueError, match="Unknown error names \\['transposed'\\]"):
        published_kinematics(mothership, mav, ["transposed"])


CORRECTED_MODULES = [
    "unsteady_frames.core",
    "unsteady_frames.core.analysis",
    "unsteady_frames.core.pipeline",
    "unsteady_frames.core.kinematics.direct_reference",
    "unsteady_frames.core.kinematics.transport_reference",
    "unsteady_frames.core.kinematics.euler_reference",
    "unsteady_frames.core.kinematics.frenet_reference",
    "unsteady_frames.core.fitting",
    "unsteady_frames.core.columnar",
    "unsteady_frames.service.compute.analysis",
    "unsteady_frames.service.outputs.to_json",
    "unsteady_frames.service.api.routes.analyses",
]


def test_the_corrected_path_never_imports_core_published() -> None:
    code = (
        "import importlib, sys\n"
        f"for name in {CORRECTED_MODULES!r}:\n"
        "    importlib.import_module(name)\n"
        "print(sorted(m for m in sys.modules if m.startswith('unsteady_frames.core.published')))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == "[]", done.stdout


def test_no_core_module_outside_the_package_names_it() -> None:
    """Static check: no module of the core outside core.published imports it."""
    offenders = []
    for path in (ROOT / "src" / "unsteady_frames" / "core").rglob("*.py"):
        if "published" in path.relative_to(ROOT / "src" / "unsteady_frames" / "core").parts:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = []
            if isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            elif isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            offenders += [
                f"{path.name}: {n}" for n in names if n.startswith("unsteady_frames.core.published")
            ]
    assert offenders == []


def test_every_public_function_says_it_reproduces_an_error_on_purpose() -> None:
    for name in ("formulas", "ablation", "measures"):
        tree = ast.parse(
            (ROOT / "src" / "unsteady_frames" / "core" / "published" / f"{name}.py").read_text(
                encoding="utf-8"
            )
        )
        for node in tree.body:
            if isinstance(node, ast.FunctionDef):
                doc = (ast.get_docstring(node) or "").replace("\n", " ")
                assert "on purpose" in doc, f"{name}.{node.name}"


def test_published_series_match_the_matlab_transcription_at_every_sample() -> None:
    """Not only the peaks: every sample of v and a, both approaches, as published."""
    result = _errata()
    m = _reference(frozenset(NAMES))
    k = result.published
    pairs = (
        (k.velocity_transport, m.velocity_transport, m.velocity_truth),
        (k.velocity_direct, m.velocity_direct, m.velocity_truth),
        (k.acceleration_transport, m.acceleration_transport, m.acceleration_truth),
        (k.acceleration_direct, m.acceleration_direct, m.acceleration_truth),
    )
    for got, expected, truth in pairs:
        scale = np.linalg.norm(truth, axis=1).max()
        assert np.linalg.norm(got - expected, axis=1).max() <= AGREEMENT * scale
