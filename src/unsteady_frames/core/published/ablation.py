"""The report's method beside the corrected one, and which error does what (issue 14).

:func:`errata_analysis` runs the corrected analysis (:func:`unsteady_frames.core.analysis.analyze`,
the truth) and the report's formulas (:mod:`unsteady_frames.core.published.formulas`) with every
combination the ablation table needs: the report as published, each error
fixed alone, each left in alone, and all fixed.  For each it measures the
largest difference of v and of a between the report's two approaches and
against the truth, relative to the truth's largest value:

    max_n |x_n - y_n| / max_n |truth_n|      (Euclidean norms per sample)

over the samples where the truth and the variant are both defined, with the
time and index of the peak (:mod:`unsteady_frames.core.published.measures`).
Everything here compares reproductions of the report's errors, made on purpose.

Where the report moves its first sample: its MATLAB sets ``time(1) = 1e-4``
because its ``atan`` divides by zero at t = 0.  A variant that keeps the
``euler_atan`` error is evaluated on the grid with a first sample of 0 moved
to 1e-4 (when the second sample is later than that, and the truth is
defined somewhere on the moved grid), and compared with the truth at the
same times; every other variant, and the corrected series, use the grid as
given.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import degeneracy
from unsteady_frames.core.analysis import analyze, validate_grid
from unsteady_frames.core.errors import NoUsableSampleError
from unsteady_frames.core.kinematics.frenet_reference import substitute_benign
from unsteady_frames.core.published.errors import (
    DATA_ERROR,
    FORMULA_ERRORS,
    PUBLISHED_FIRST_SAMPLE,
    PublishedError,
)
from unsteady_frames.core.published.formulas import (
    FrameParts,
    PublishedKinematics,
    published_kinematics,
)
from unsteady_frames.core.published.measures import (
    PublishedMotion,
    QuantityDiscrepancies,
    published_motion,
    quantity_discrepancies,
)
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.trajectory import FloatArray, Trajectory

MOTHERSHIP_ORDER = 4
MAV_ORDER = 2


@dataclass(frozen=True)
class AblationRow:
    """One variant of the report's method and how far it is off.

    Attributes
    ----------
    kind : str
        ``published`` (every error in), ``fixed_alone``, ``left_in_alone`` or
        ``corrected`` (every error fixed).
    error : str or None
        The error fixed alone or left in alone; None for the other kinds.
    errors_in : tuple of str
        The errors left in, in math.md's order.
    first_sample_moved : bool
        Whether the variant ran on the grid with its first sample moved to 1e-4.
    samples : int
        Samples compared.
    velocity, acceleration : QuantityDiscrepancies
    """

    kind: str
    error: str | None
    errors_in: tuple[str, ...]
    first_sample_moved: bool
    samples: int
    velocity: QuantityDiscrepancies
    acceleration: QuantityDiscrepancies

    @property
    def label(self) -> str:
        """A short name: ``published``, ``fixed: transpose``, ``only: transpose``, ``corrected``."""
        if self.kind == "fixed_alone":
            return f"fixed: {self.error}"
        if self.kind == "left_in_alone":
            return f"only: {self.error}"
        return self.kind


@dataclass(frozen=True)
class ErrataResult:
    """The report's series, the corrected ones, and the ablation table.

    Attributes
    ----------
    time : ndarray, shape (N,)
        The grid as given (the corrected series' times).
    published_time : ndarray, shape (N,)
        The report's grid: ``time`` with a first sample of 0 moved to 1e-4.
    published : PublishedKinematics
        Every error left in (the data reading too, when the MAV was read as published).
    published_defined : ndarray of bool, shape (N,)
        Where the published series are defined (and the corrected frame is).
    published_transport, published_direct : PublishedMotion
        The report's Fig. 5 quantities of its two approaches.
    corrected : AnalysisResult
        The corrected analysis on ``time``.
    errors : tuple of PublishedError
        The errors in play: the four formula errors, and the data-code
        error when the MAV was read as published.
    rows : list of AblationRow
        published, each error fixed alone, each left in alone, corrected.
    """

    time: FloatArray
    published_time: FloatArray
    published: PublishedKinematics
    published_defined: degeneracy.BoolArray
    published_transport: PublishedMotion
    published_direct: PublishedMotion
    corrected: AnalysisResult
    errors: tuple[PublishedError, ...]
    rows: list[AblationRow]


def published_grid(times: FloatArray) -> FloatArray:
    """Return the report's grid, reproducing its ``time(1,:) = .0001`` on purpose.

    A first sample of exactly 0 becomes 1e-4 when the grid stays strictly
    increasing; any other grid is returned as it is (a copy).
    """
    moved = np.array(times, dtype=np.float64)
    if moved[0] == 0.0 and (moved.size == 1 or moved[1] > PUBLISHED_FIRST_SAMPLE):
        moved[0] = PUBLISHED_FIRST_SAMPLE
    return moved


def variants(errors: Sequence[str]) -> list[tuple[str, str | None, frozenset[str]]]:
    """List the ablation's variants, ``(kind, error, errors left in)``, of the errors in play.

    Published (all in), each fixed alone, each left in alone, corrected (none in):
    the table of reproductions of the report's errors, made on purpose.
    """
    every = frozenset(errors)
    rows: list[tuple[str, str | None, frozenset[str]]] = [("published", None, every)]
    rows += [("fixed_alone", e, every - {e}) for e in errors]
    rows += [("left_in_alone", e, frozenset({e})) for e in errors]
    rows.append(("corrected", None, frozenset()))
    return rows


@dataclass(frozen=True)
class _Grid:
    """One grid's inputs and truth, shared by the variants that run on it."""

    time: FloatArray
    truth: AnalysisResult
    usable: degeneracy.BoolArray
    mothership: FloatArray
    rbar: dict[bool, FloatArray]
    parts: FrameParts


def _derivatives(trajectory: Trajectory, t: FloatArray, order: int) -> FloatArray:
    """Return derivatives (order + 1, N, 3), non-finite ones 0 (masked by the truth's usable rows).

    The inputs of the variants that reproduce the report's errors on purpose.
    """
    with np.errstate(all="ignore"):
        values = np.asarray(trajectory.derivatives(t, order), dtype=np.float64)
    return np.where(np.isfinite(values), values, 0.0)


def _grid(
    mothership: Trajectory,
    mav_relative: Trajectory,
    mav_as_published: Trajectory | None,
    t: FloatArray,
    truth: AnalysisResult | None = None,
) -> _Grid:
    """Evaluate the truth and the inputs on one grid, for variants with errors in on purpose."""
    if truth is None:
        truth = analyze(mothership, mav_relative, t)
    usable: degeneracy.BoolArray = truth.series.valid("mav.velocity.direct")
    ms = substitute_benign(_derivatives(mothership, t, MOTHERSHIP_ORDER), ~usable)
    rbar = {False: _derivatives(mav_relative, t, MAV_ORDER)}
    if mav_as_published is not None:
        rbar[True] = _derivatives(mav_as_published, t, MAV_ORDER)
    with np.errstate(all="ignore"):  # overflow is caught where the series are answered
        parts = FrameParts(ms)
    return _Grid(t, truth, usable, ms, rbar, parts)


def _row(
    kind: str, error: str | None, errors_in: frozenset[str], grid: _Grid, moved: bool
) -> AblationRow:
    """One variant of the report's errors, reproduced on purpose, against the truth.

    Overflow inside a variant is not an error here: its series are checked
    for finiteness where they are answered, and an infinite discrepancy is
    reported as such.
    """
    with np.errstate(all="ignore"):
        return _measure(kind, error, errors_in, grid, moved)


def _measure(
    kind: str, error: str | None, errors_in: frozenset[str], grid: _Grid, moved: bool
) -> AblationRow:
    """:func:`_row`'s work: reproduce the variant's errors on purpose and measure it."""
    data_error = DATA_ERROR.name in errors_in
    formula_errors = errors_in - {DATA_ERROR.name}
    kinematics = published_kinematics(
        grid.mothership, grid.rbar[data_error], formula_errors, parts=grid.parts
    )
    valid = grid.usable & kinematics.defined
    v_truth = grid.truth.series.data("mav.velocity.direct")
    a_truth = grid.truth.series.data("mav.acceleration.direct")
    order = [e.name for e in (*FORMULA_ERRORS, DATA_ERROR) if e.name in errors_in]
    return AblationRow(
        kind=kind,
        error=error,
        errors_in=tuple(order),
        first_sample_moved=moved,
        samples=int(valid.sum()),
        velocity=quantity_discrepancies(
            grid.time, kinematics.velocity_transport, kinematics.velocity_direct, v_truth, valid
        ),
        acceleration=quantity_discrepancies(
            grid.time,
            kinematics.acceleration_transport,
            kinematics.acceleration_direct,
            a_truth,
            valid,
        ),
    )


def errata_analysis(
    mothership: Trajectory,
    mav_relative: Trajectory,
    times: FloatArray | Collection[float],
    *,
    mav_as_published: Trajectory | None = None,
    corrected: AnalysisResult | None = None,
) -> ErrataResult:
    """Compute the report's series (its errors in on purpose), the corrected ones, the table.

    Parameters
    ----------
    mothership : Trajectory
        R(t), GS components.
    mav_relative : Trajectory
        rbar(t) as it should be read, components along T, N, B: the truth's input.
    times : array_like, shape (N,)
        Strictly increasing sample times.
    mav_as_published : Trajectory, optional
        rbar(t) as the report's data code reads its file (rbar_B from the
        time column).  Given, the data-code error joins the four formula
        errors in the table and in the published series.
    corrected : AnalysisResult, optional
        ``analyze(mothership, mav_relative, times)``, when the caller has it already.

    Raises
    ------
    GridError, NoUsableSampleError
        As :func:`unsteady_frames.core.analysis.analyze`.
    """
    t = validate_grid(np.asarray(times, dtype=np.float64))
    grids = {False: _grid(mothership, mav_relative, mav_as_published, t, corrected)}
    grids[True] = grids[False]
    moved_t = published_grid(t)
    moved = bool(moved_t[0] != t[0])
    if moved:
        try:
            grids[True] = _grid(mothership, mav_relative, mav_as_published, moved_t)
        except NoUsableSampleError:  # nothing defined at 1e-4 and after: do not move
            moved, moved_t = False, t

    errors = FORMULA_ERRORS + ((DATA_ERROR,) if mav_as_published is not None else ())
    rows = []
    for kind, error, errors_in in variants([e.name for e in errors]):
        on_moved = moved and "euler_atan" in errors_in
        rows.append(_row(kind, error, errors_in, grids[on_moved], on_moved))

    grid = grids[moved]
    with np.errstate(all="ignore"):
        published = published_kinematics(
            grid.mothership,
            grid.rbar[mav_as_published is not None],
            [e.name for e in FORMULA_ERRORS],
            parts=grid.parts,
        )
    defined = grid.usable & published.defined
    return ErrataResult(
        time=t,
        published_time=moved_t,
        published=published,
        published_defined=defined,
        published_transport=published_motion(
            published.velocity_transport, published.acceleration_transport, defined, grid.time
        ),
        published_direct=published_motion(
            published.velocity_direct, published.acceleration_direct, defined, grid.time
        ),
        corrected=grids[False].truth,
        errors=errors,
        rows=rows,
    )
