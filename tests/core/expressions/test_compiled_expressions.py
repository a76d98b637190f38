"""The numba loop of an expression trajectory: same derivatives, and used only where it pays."""

from __future__ import annotations

import numpy as np
import pytest

from unsteady_frames.core import kernels
from unsteady_frames.core.expressions import compiled
from unsteady_frames.core.expressions.trajectory import compile_trajectory

pytestmark = pytest.mark.skipif(not kernels.NUMBA_AVAILABLE, reason="numba is not installed")

TIMES = np.linspace(0.05, 6.0, 257)


@pytest.mark.parametrize(
    "components",
    [
        ("t*cos(t)", "t*sin(2*t)", "t"),
        ("exp(-t/3)*cos(2*t)", "sqrt(t)", "log(t)"),
        ("sinh(t/4)", "atan(t)", "1/t + t**3"),
        ("a*cos(t)", "a*sin(t)", "b*t"),
    ],
)
def test_loop_derivatives_equal_numpy_to_rounding(components: tuple[str, str, str]) -> None:
    """Check that the loop gives numpy's derivatives to rounding."""
    trajectory = compile_trajectory(list(components), {"a": 3.0, "b": 4.0}, max_order=4)
    expected = trajectory.derivatives(TIMES, 4)
    assert trajectory.compile_loop() is not None
    got = trajectory.derivatives(TIMES, 4)
    scale = np.abs(expected).max(axis=(0, 2), keepdims=True)
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-13 * scale.max())
    assert trajectory.derivatives(TIMES, 2).shape == (3, TIMES.size, 3)


def test_loop_is_compiled_only_past_the_break_even(monkeypatch: pytest.MonkeyPatch) -> None:
    """Below the break-even a trajectory evaluates with numpy; past it, with the loop."""
    monkeypatch.setattr(compiled, "LOAD_SECONDS", 500 * compiled.SAMPLE_SAVING_SECONDS)
    monkeypatch.setattr(compiled, "COMPILE_SECONDS", 1000 * compiled.SAMPLE_SAVING_SECONDS)
    monkeypatch.setattr(compiled, "CALL_SAVING_SECONDS", 0.0)
    trajectory = compile_trajectory(["cos(t/7)", "sin(t/7)", "t/7"], max_order=3)
    assert trajectory._loop is None  # the cold path compiles nothing
    trajectory.derivatives(TIMES, 3)
    assert trajectory._loop is None
    for _ in range(4):
        trajectory.derivatives(TIMES, 3)
    assert trajectory._loop is not None


def test_numpy_backend_keeps_the_lambdified_functions(monkeypatch: pytest.MonkeyPatch) -> None:
    """Check that no loop is compiled with the numpy backend."""
    monkeypatch.setenv(kernels.BACKEND_VARIABLE, "numpy")
    trajectory = compile_trajectory(["cos(t/11)", "sin(t/11)", "t/11"], max_order=2)
    assert trajectory.compile_loop() is None
    assert trajectory.derivatives(TIMES, 2).shape == (3, TIMES.size, 3)


def test_undefined_values_stay_undefined() -> None:
    """Where numpy gives NaN or inf (log of 0 and below), so does the loop."""
    trajectory = compile_trajectory(["log(t)", "1/t", "sqrt(t)"], max_order=2)
    times = np.array([-1.0, 0.0, 1.0])
    expected = trajectory.derivatives(times, 2)
    assert trajectory.compile_loop() is not None
    got = trajectory.derivatives(times, 2)
    np.testing.assert_array_equal(np.isnan(got), np.isnan(expected))
    np.testing.assert_array_equal(np.isinf(got), np.isinf(expected))
    finite = np.isfinite(expected)
    np.testing.assert_allclose(got[finite], expected[finite], rtol=1e-14)
