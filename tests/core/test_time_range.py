"""The one extrapolation rule (unsteady_frames.core.time_range.outside) and its two users."""

from __future__ import annotations

import math

import numpy as np

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.time_range import TIME_RANGE_RTOL, outside

SPAN = 2.0 * math.pi


def test_nothing_lies_outside_an_expression() -> None:
    np.testing.assert_array_equal(outside(None, np.array([-1e300, 0.0, 1e300])), [False] * 3)


def test_rounding_at_the_ends_is_inside_and_real_excursions_are_outside() -> None:
    t = np.array([-1e-3, -1e-12 * SPAN, 0.0, 3.0, SPAN, SPAN * (1 + 1e-12), 6.3])
    np.testing.assert_array_equal(
        outside((0.0, SPAN), t), [True, False, False, False, False, False, True]
    )


def test_the_slack_grows_with_the_times_magnitude_not_only_the_length() -> None:
    # Range of length 1 at t = 1e6: the slack is 1e-9 * 1e6 = 1e-3, not 1e-9 * 1.
    lo, hi = 1e6, 1e6 + 1.0
    slack = TIME_RANGE_RTOL * hi
    t = np.array([lo - 0.5 * slack, lo - 2.0 * slack, hi + 0.5 * slack, hi + 2.0 * slack])
    np.testing.assert_array_equal(outside((lo, hi), t), [False, True, False, True])


def test_a_single_sample_range_flags_everything_but_its_time() -> None:
    np.testing.assert_array_equal(
        outside((2.0, 2.0), np.array([2.0, 2.0 + 1e-6, 2.0 - 1e-6])), [False, True, True]
    )


def test_the_fit_and_the_analysis_flag_the_same_samples() -> None:
    t_data = np.linspace(0.0, SPAN, 60)
    rbar = np.column_stack([np.cos(t_data), np.sin(2 * t_data), np.cos(2 * t_data)])
    fit = fit_polynomial(Samples(t_data, rbar), 6)
    grid = np.linspace(-0.5, SPAN + 0.5, 101)
    result = analyze(compile_trajectory(["10*cos(t/5)", "10*sin(t/5)", "t"]), fit, grid)
    flagged = np.zeros(grid.size, dtype=bool)
    for interval in result.consistency.degenerate:
        if (interval.body, interval.reason) == ("mav_relative", "extrapolated"):
            flagged |= (grid >= interval.start) & (grid <= interval.stop)
    expected = (grid < 0.0) | (grid > SPAN)  # the grid's step 0.07 is far above the slack
    np.testing.assert_array_equal(fit.extrapolated(grid), expected)
    np.testing.assert_array_equal(flagged, expected)
