"""The catalogue drives the result: every series allocated once, named once, written in place."""

from __future__ import annotations

import numpy as np
import pytest

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.catalogue import BY_NAME, CATALOGUE, MASKS
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.moving_frame import frenet
from unsteady_frames.core.pipeline import any_frame
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.thresholds import local_step

GRID = np.linspace(0.0, 2.0 * np.pi, 50)


def test_the_assemble_step_names_exactly_the_catalogue(monkeypatch: pytest.MonkeyPatch) -> None:
    """Check that no series is computed without a declaration, nor declared without a value."""
    seen: list[tuple[set[str], set[str]]] = []
    original = any_frame.assemble

    def spy(*args: object, **kwargs: object) -> object:
        series, masks = original(*args, **kwargs)  # type: ignore[arg-type]
        seen.append((set(series), set(masks)))
        return series, masks

    monkeypatch.setattr(any_frame, "assemble", spy)
    # The chunk of any frame kind names its series; the Frenet chunk's steps write theirs
    # (tests/core/kernels/test_kernels.py, test_frenet_chunk_writes_every_series_and_mask).
    bodies = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    store = SeriesStore(GRID.size)
    any_frame.run_chunk(frenet, bodies, GRID, local_step(GRID), store, 0, True)

    assert seen
    for series, masks in seen:
        assert series == set(BY_NAME)
        assert masks == set(MASKS)


def test_each_series_is_one_owned_array_for_the_whole_grid() -> None:
    """Check the one-allocation layout: chunks are written into arrays of shape (N, *shape)."""
    result = analyze(
        compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV), GRID, chunk_size=7
    )
    for spec in CATALOGUE:
        data = result.series.data(spec.name)
        assert data.shape == (GRID.size, *spec.shape), spec.name
        assert data.dtype == np.float64
        assert data.flags.c_contiguous, spec.name
        assert data.base is result.series.buffer, spec.name  # one allocation, not joined chunks
        assert result.series.valid(spec.name).shape == (GRID.size,)
    assert not result.series.non_finite


def test_undefined_samples_hold_zero_even_in_a_reused_store() -> None:
    """Check that a store written twice at the same place keeps 0 where undefined."""
    store = SeriesStore(3)
    ones = {spec.name: np.ones((3, *spec.shape)) for spec in CATALOGUE}
    everywhere = {name: np.ones(3, dtype=bool) for name in MASKS}
    store.write(0, ones, everywhere)
    nowhere = {name: np.array([True, False, True]) for name in MASKS}
    store.write(0, ones, nowhere)
    for spec in CATALOGUE:
        assert np.all(store.data(spec.name)[1] == 0.0), spec.name
        assert store.masked(spec.name).mask[1].all()
