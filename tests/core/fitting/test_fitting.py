"""Fitting samples: exact recovery, accuracy against the noise, degree selection, reports."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial import Polynomial
from numpy.polynomial.polynomial import polyvander
from scipy.interpolate import BSpline

from repo_scripts import load_script
from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.errors import DataError
from unsteady_frames.core.fitting.noise import estimate_noise
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.fitting.spline import fit_spline
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.fitting.warnings import (
    NEEDED_ORDER,
    derivative_warnings,
    quality_warnings,
)
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[3]
SIGMA = 0.01
N_REPORT = 60
T_REPORT = np.linspace(0.0, 2.0 * math.pi, N_REPORT)


def rbar_exact(t: np.ndarray) -> np.ndarray:
    """Return the report's rbar = (cos t, sin 2t, cos 2t) and two derivatives, (3, N, 3)."""
    return np.stack(
        [
            np.column_stack([np.cos(t), np.sin(2 * t), np.cos(2 * t)]),
            np.column_stack([-np.sin(t), 2 * np.cos(2 * t), -2 * np.sin(2 * t)]),
            np.column_stack([-np.cos(t), -4 * np.sin(2 * t), -4 * np.cos(2 * t)]),
        ]
    )


def noisy_rbar(seed: int) -> Samples:
    rng = np.random.default_rng(seed)
    return Samples(T_REPORT, rbar_exact(T_REPORT)[0] + SIGMA * rng.standard_normal((N_REPORT, 3)))


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


# Polynomials with known raw-t coefficients (lowest order first), degrees 3, 5 and 0.
RAW_COEFFICIENTS = ([2.0, -1.0, 0.5, 0.25], [0.3, 1.0, -1.5, 0.8, -0.1, 0.02], [4.0])
T_POLY = np.linspace(0.5, 3.0, 40)


def polynomial_samples() -> Samples:
    return Samples(T_POLY, np.column_stack([Polynomial(c)(T_POLY) for c in RAW_COEFFICIENTS]))


# ----------------------------------------------------------------------------
# exact data


def test_noiseless_polynomial_coefficients_are_recovered_in_raw_t() -> None:
    fit = fit_polynomial(polynomial_samples(), [3, 5, 0])
    for component, raw in zip(fit.report.components, RAW_COEFFICIENTS, strict=True):
        assert component.domain is not None
        assert component.window is not None
        rebuilt = Polynomial(component.coefficients, component.domain, component.window)
        # Converting a well-conditioned scaled fit back to t on [0.5, 3] loses a few digits
        # at most (|coefficients| <= 4, t^5 <= 243): 1e-9 absolute is far from rounding.
        np.testing.assert_allclose(rebuilt.convert().coef, raw, rtol=0, atol=1e-9)


def test_noiseless_polynomial_derivatives_match_closed_forms() -> None:
    fit = fit_polynomial(polynomial_samples(), [3, 5, 0])
    t = np.linspace(0.5, 3.0, 17)
    got = fit.derivatives(t, 5)  # one past what the core asks, to see the quintic's last one
    for j, raw in enumerate(RAW_COEFFICIENTS):
        exact = np.stack([Polynomial(raw).deriv(k)(t) for k in range(6)])
        degree = len(raw) - 1
        for k in range(degree + 1):
            # Rounding of the fit and the domain map; 1e-9 relative to the derivative's size.
            scale = np.max(np.abs(exact[k]))
            np.testing.assert_allclose(got[k, :, j], exact[k], rtol=0, atol=1e-9 * scale)
        # Above the degree the derivatives are never computed: exactly zero, not rounding.
        assert np.all(got[degree + 1 :, :, j] == 0.0)


def test_auto_finds_the_degree_of_noiseless_polynomials() -> None:
    # Exact fits (residual at rounding) tie at the RSS floor, so the penalty picks the lowest.
    fit = fit_polynomial(polynomial_samples())
    assert [c.degree for c in fit.report.components] == [3, 5, 0]


def test_noiseless_quintic_is_reproduced_by_an_interpolating_spline() -> None:
    quintic = Polynomial(RAW_COEFFICIENTS[1])
    samples = Samples(T_POLY, np.column_stack([quintic(T_POLY)] * 3))
    fit = fit_spline(samples, smoothing=0.0)
    t = np.linspace(0.6, 2.9, 11)
    got = fit.derivatives(t, 4)
    for k in range(5):
        exact = quintic.deriv(k)(t)
        # A quintic spline contains every quintic, so interpolation is exact up to the
        # conditioning of the collocation system (knots 0.06 apart; h^-4 ~ 8e4 for k = 4).
        np.testing.assert_allclose(got[k, :, 0], exact, rtol=0, atol=1e-7 * np.max(np.abs(exact)))


def test_spline_can_be_rebuilt_from_its_report() -> None:
    fit = fit_spline(noisy_rbar(0))
    t = np.linspace(0.0, 2 * math.pi, 23)
    for c in fit.report.components:
        assert c.knots is not None
        assert c.n_knots == len(c.knots)
        rebuilt = BSpline(np.array(c.knots), np.array(c.coefficients), c.degree)
        # Same knots, coefficients and evaluation routine: identical to rounding.
        np.testing.assert_allclose(rebuilt(t), fit.derivatives(t, 0)[0, :, c.component], atol=1e-14)


# ----------------------------------------------------------------------------
# noisy samples of the report's rbar


def polynomial_noise_sd(t: np.ndarray, fit: FittedTrajectory, j: int, k: int) -> np.ndarray:
    """Compute the standard deviation of the fit's k-th derivative from noise SIGMA, shape (N,).

    For a least-squares fit of degree d in x = off + scl t, the coefficients c have
    covariance SIGMA^2 (V^T V)^-1 with V = polyvander(x, d), and the k-th t-derivative
    at x_n is D_k[n] . c with D_k[n, i] = scl^k i!/(i-k)! x_n^(i-k).
    """
    c = fit.report.components[j]
    assert c.domain is not None
    assert c.window is not None
    off, scl = Polynomial([0.0], c.domain, c.window).mapparms()
    x = off + scl * t
    d = c.degree
    _, r = np.linalg.qr(polyvander(x, d))
    i = np.arange(d + 1)
    falling = np.array([math.perm(int(m), k) for m in i], dtype=float)
    powers = np.where(i >= k, x[:, None] ** np.clip(i - k, 0, None), 0.0)
    dk = scl**k * falling * powers
    return SIGMA * np.linalg.norm(np.linalg.solve(r.T, dk.T), axis=0)


@pytest.mark.parametrize("seed", range(5))
def test_polynomial_auto_fit_of_noisy_rbar_is_within_the_noise_bound(seed: int) -> None:
    samples = noisy_rbar(seed)
    fit = fit_polynomial(samples)
    degrees = [c.degree for c in fit.report.components]
    clean = fit_polynomial(Samples(T_REPORT, rbar_exact(T_REPORT)[0]), degrees)
    exact = rbar_exact(T_REPORT)
    error = fit.derivatives(T_REPORT, 2) - exact
    bias = clean.derivatives(T_REPORT, 2) - exact
    for j, d in enumerate(degrees):
        # Position: the mean leverage of a (d+1)-parameter fit is (d+1)/n, so the noise part
        # of the error has rms SIGMA sqrt((d+1)/n) (0.004 for d = 11); its square is a sum
        # of d + 1 weighted chi^2_1 terms, so 3x the rms is a safe margin.  The bias is the
        # fit's error on exact data at the same degree (the fit is linear in the data).
        assert rms(error[0, :, j]) <= rms(bias[0, :, j]) + 3 * SIGMA * math.sqrt((d + 1) / N_REPORT)
        # v and a: the same with the exact covariance of the k-th derivative of the fit.
        for k in (1, 2):
            sd = polynomial_noise_sd(T_REPORT, fit, j, k)
            assert rms(error[k, :, j]) <= rms(bias[k, :, j]) + 3 * rms(sd)


@pytest.mark.parametrize("seed", range(5))
def test_spline_auto_fit_of_noisy_rbar_is_within_the_noise_bound(seed: int) -> None:
    fit = fit_spline(noisy_rbar(seed))
    error = fit.derivatives(T_REPORT, 2) - rbar_exact(T_REPORT)
    span = T_REPORT[-1] - T_REPORT[0]
    for c in fit.report.components:
        # s = n sigma^2 lets the fit leave residuals of rms sigma, so its position error is at
        # most about sigma (margin 1.5: the sigma estimate scatters by 15 %; over 40 seeds the
        # worst rms error was 1.17 sigma, where sigma was overestimated by 34 %).  With n_c
        # coefficients the spline resolves angular frequencies up to omega = pi n_c / span,
        # and (Bernstein's inequality) each derivative multiplies an error of that band by at
        # most omega.  Margin 3 for the ends, where the error is largest (over 40 seeds the
        # ratio rms(error_k) / (sigma omega^k) peaked at 1.6 and 2.4 for k = 1, 2).
        omega = math.pi * (c.n_knots - c.degree - 1) / span
        assert rms(error[0, :, c.component]) <= 1.5 * SIGMA
        for k in (1, 2):
            assert rms(error[k, :, c.component]) <= 3 * SIGMA * omega**k


def test_noise_estimate_is_close_to_the_true_sigma() -> None:
    y = noisy_rbar(3).position
    estimates = [estimate_noise(y[:, j]) for j in range(3)]
    # 4th differences of 60 samples: relative scatter of the estimate about 15 %, and the
    # signal's part (h^4 |f''''| ~ 2e-3 / sqrt(70) < 3e-4) is negligible: 40 % is 2.5 sd.
    np.testing.assert_allclose(estimates, SIGMA, rtol=0.4)


def test_auto_finds_the_true_degree_on_noisy_polynomial_data() -> None:
    t = np.linspace(-1.0, 3.0, 60)
    true = [Polynomial([1.0, -2.0, 0.5]), Polynomial([0.3, 1.0, -1.5, 0.8, -0.1])]
    true.append(Polynomial([0.0, 1.0, 0.0, -1.0, 0.0, 0.2, 0.05]))
    chosen = np.array(
        [
            [c.degree for c in fit_polynomial(Samples(t, y)).report.components]
            for y in (
                np.column_stack([p(t) for p in true])
                + SIGMA * np.random.default_rng(seed).standard_normal((60, 3))
                for seed in range(30)
            )
        ]
    )
    for j, p in enumerate(true):
        # The top coefficients are >= 5 sigma-sized effects, so dropping one raises RSS far
        # more than the penalty saves: AICc never underfits here.
        assert chosen[:, j].min() == p.degree()
        # AICc is not consistent: an extra degree gets in with probability ~0.16 each, so
        # about 80 % of draws find the true degree (measured: 83, 84, 80 % of 100 seeds).
        # 60 % is 2.7 binomial sd below 80 % for 30 draws.
        assert np.mean(chosen[:, j] == p.degree()) >= 0.6


def test_report_degrees_4_7_2_are_reproduced() -> None:
    samples = noisy_rbar(0)
    fit = fit_polynomial(samples, [4, 7, 2])
    components = fit.report.components
    assert [c.degree for c in components] == [4, 7, 2]
    assert [len(c.coefficients) for c in components] == [5, 8, 3]
    assert all(c.selection is None for c in components)
    # The report's poly2 for the binormal fitted its time column (math.md 8.5); fitted to the
    # real cos 2t, a parabola cannot follow two periods: R^2 is near 0 (0.08 measured).
    assert components[2].r_squared is not None
    assert components[2].r_squared < 0.2
    # Degrees 4 and 7 follow cos t and sin 2t to a few percent of their unit amplitude.
    assert components[0].rms_residual < 0.05
    assert components[1].rms_residual < 0.1


def test_aicc_scores_follow_the_documented_formula() -> None:
    samples = noisy_rbar(1)
    fit = fit_polynomial(samples)
    selection = fit.report.components[1].selection
    assert selection is not None
    assert selection.criterion == "AICc"
    n = samples.n
    assert sorted(selection.scores) == list(range(13))  # 0 .. min(12, n - 4)
    for d in (0, 5, 12):
        rss = float(
            np.sum(
                (
                    samples.position[:, 1]
                    - Polynomial.fit(samples.t, samples.position[:, 1], d)(samples.t)
                )
                ** 2
            )
        )
        k = d + 2
        expected = n * math.log(rss / n) + 2 * k + 2 * k * (k + 1) / (n - k - 1)
        # Same arithmetic, same order: equal to rounding.
        assert selection.scores[d] == pytest.approx(expected, rel=1e-12)
    assert selection.chosen == min(selection.scores, key=selection.scores.__getitem__)
    assert fit.report.components[1].degree == selection.chosen


def test_auto_candidates_stop_at_n_minus_4() -> None:
    samples = Samples(np.arange(7.0), np.column_stack([np.arange(7.0) ** 2] * 3))
    selection = fit_polynomial(samples).report.components[0].selection
    assert selection is not None
    assert sorted(selection.scores) == [0, 1, 2, 3]


# ----------------------------------------------------------------------------
# the trajectory interface


def test_fitted_trajectory_implements_the_protocol() -> None:
    fit = fit_spline(noisy_rbar(0))
    assert isinstance(fit, Trajectory)
    assert fit.time_range == (0.0, 2 * math.pi)
    assert fit.derivatives(np.linspace(0, 1, 7), 4).shape == (5, 7, 3)
    assert fit.derivatives(np.linspace(0, 1, 7), 0).shape == (1, 7, 3)
    assert fit.residuals.shape == (N_REPORT, 3)


def test_residuals_are_data_minus_fit() -> None:
    samples = noisy_rbar(2)
    fit = fit_polynomial(samples, 6)
    # Definition; identical arithmetic.
    np.testing.assert_array_equal(
        fit.residuals, samples.position - fit.derivatives(samples.t, 0)[0]
    )
    for c in fit.report.components:
        assert c.rms_residual == pytest.approx(rms(fit.residuals[:, c.component]), rel=1e-12)
        assert c.max_residual == np.max(np.abs(fit.residuals[:, c.component]))


def test_extrapolated_marks_times_outside_the_data_range() -> None:
    fit = fit_polynomial(noisy_rbar(0), 5)
    span = 2 * math.pi
    t = np.array([-1e-3, -1e-12 * span, 0.0, 3.0, 2 * math.pi, 2 * math.pi * (1 + 1e-12), 6.3])
    # 1e-12 relative is inside the 1e-9 tolerance; 1e-3 and 6.3 are genuinely outside.
    np.testing.assert_array_equal(
        fit.extrapolated(t), [True, False, False, False, False, False, True]
    )


def test_derivatives_reject_a_negative_order() -> None:
    with pytest.raises(ValueError, match="order >= 0"):
        fit_polynomial(noisy_rbar(0), 3).derivatives(T_REPORT, -1)


# ----------------------------------------------------------------------------
# bad requests


def test_too_few_points_for_the_degree_are_rejected() -> None:
    samples = Samples(np.arange(5.0), np.zeros((5, 3)))
    with pytest.raises(
        DataError, match=r"^component 2 needs at least 8 points for degree 7, got 5$"
    ):
        fit_polynomial(samples, [4, 7, 2])


def test_auto_needs_four_points() -> None:
    samples = Samples(np.arange(3.0), np.zeros((3, 3)))
    with pytest.raises(DataError, match="component 1 needs at least 4 points for an automatic"):
        fit_polynomial(samples)


@pytest.mark.parametrize("degree", [-1, 2.5, "cubic", True, [1, 2]])
def test_bad_degrees_are_rejected(degree: object) -> None:
    with pytest.raises(DataError, match="expected"):
        fit_polynomial(noisy_rbar(0), degree)  # type: ignore[arg-type]


def test_mixed_auto_and_fixed_degrees_are_accepted() -> None:
    fit = fit_polynomial(noisy_rbar(0), [4, "auto", 2])
    components = fit.report.components
    assert components[0].selection is None
    assert components[1].selection is not None
    assert components[1].degree == components[1].selection.chosen


def test_bad_spline_parameters_are_rejected() -> None:
    samples = noisy_rbar(0)
    with pytest.raises(DataError, match="spline degree from 1 to 5, got 6"):
        fit_spline(samples, degree=6)
    with pytest.raises(DataError, match="smoothing to be a number >= 0"):
        fit_spline(samples, smoothing=-1.0)
    with pytest.raises(DataError, match="smoothing to be a number >= 0"):
        fit_spline(samples, smoothing=float("nan"))
    few = Samples(np.arange(4.0), np.zeros((4, 3)))
    with pytest.raises(
        DataError, match="component 1 needs at least 6 points for a spline of degree 5, got 4"
    ):
        fit_spline(few)


# ----------------------------------------------------------------------------
# reports and warnings


def test_report_is_json_ready() -> None:
    for fit in (fit_polynomial(noisy_rbar(0)), fit_spline(noisy_rbar(0))):
        data = json.loads(json.dumps(fit.report.to_dict(), allow_nan=False))
        assert len(data["components"]) == 3
    poly = fit_polynomial(polynomial_samples()).report.to_dict()["components"]
    # The constant component: R^2 is undefined (TSS = 0) and reported as null.
    assert poly[2]["r_squared"] is None
    assert poly[0]["selection"]["chosen"] == 3
    assert "3" in poly[0]["selection"]["scores"]


def test_cubic_mothership_fit_warns_about_the_angular_acceleration() -> None:
    report = fit_polynomial(noisy_rbar(0), [3, 5, 4]).report
    assert derivative_warnings(report, NEEDED_ORDER["mothership"], "mothership") == [
        "mothership component x: polynomial degree 3 makes the 4th derivative identically zero;"
        " the angular acceleration will miss it"
    ]


def test_linear_mav_fit_warns_about_the_relative_acceleration() -> None:
    report = fit_polynomial(noisy_rbar(0), [5, 1, 2]).report
    assert derivative_warnings(report, NEEDED_ORDER["mav"], "mav") == [
        "mav component N: polynomial degree 1 makes the 2nd derivative identically zero;"
        " the relative acceleration will miss it"
    ]


def test_quartic_spline_warns_that_the_fourth_derivative_jumps() -> None:
    report = fit_spline(noisy_rbar(0), degree=4).report
    warnings = derivative_warnings(report, 4, "mothership")
    assert len(warnings) == 3
    assert warnings[0].startswith(
        "mothership component x: spline degree 4 makes the 4th derivative piecewise constant"
    )


def test_exact_low_degree_data_chosen_automatically_needs_no_warning() -> None:
    # The report's z = t, sampled without noise: AICc picks degree 1, which is the
    # data's own law, so the zero higher derivatives are true, not a fitting artefact.
    t = np.linspace(0.0, 2.0 * np.pi, 50)
    position = np.column_stack([t * np.cos(t), t * np.sin(2 * t), t])
    report = fit_polynomial(Samples(t, position), ["auto", "auto", "auto"], max_degree=20).report
    assert report.components[2].degree == 1
    assert derivative_warnings(report, NEEDED_ORDER["mothership"], "mothership") == []
    # The same degree given by hand is still flagged: nothing showed it is enough.
    fixed = fit_polynomial(Samples(t, position), [20, 20, 1]).report
    warnings = derivative_warnings(fixed, NEEDED_ORDER["mothership"], "mothership")
    assert [w.split(":")[0] for w in warnings] == ["mothership component z"]


def test_default_fits_of_rbar_need_no_warning() -> None:
    for fit in (fit_polynomial(noisy_rbar(0)), fit_spline(noisy_rbar(0))):
        assert derivative_warnings(fit.report, NEEDED_ORDER["mothership"], "mothership") == []


# ----------------------------------------------------------------------------
# the example file


def test_example_file_is_what_the_script_makes() -> None:
    generator = load_script("make_mav_data")
    text = generator.render(*generator.mav_samples())
    assert (ROOT / "examples" / "mav_data.txt").read_text(encoding="utf-8") == text


def test_example_file_reads_and_fits() -> None:
    samples = read_columnar((ROOT / "examples" / "mav_data.txt").read_bytes())
    assert samples.n == 60
    assert samples.header == ("t", "T", "N", "B")
    # Times are written with 6 significant digits: 2 pi becomes 6.28319.
    assert samples.t[0] == 0.0
    assert samples.t[-1] == pytest.approx(2 * math.pi, abs=5e-6)
    exact = rbar_exact(samples.t)[0]
    for fit in (fit_polynomial(samples), fit_spline(samples)):
        for c in fit.report.components:
            # Residuals are the noise less what the fit absorbs: rms sigma sqrt(1 - p/n) with
            # p <= 13 parameters, 0.89 to 1 sigma, give or take 1/sqrt(2n) = 9 % scatter.
            assert 0.6 * SIGMA <= c.rms_residual <= 1.3 * SIGMA
            # A good fit is closer to the truth than the data (rms error sigma): see the
            # noise bounds above (sigma sqrt(p/n) ~ 0.45 sigma for polynomials).
            assert (
                rms(fit.derivatives(samples.t, 0)[0, :, c.component] - exact[:, c.component])
                < SIGMA
            )
        assert derivative_warnings(fit.report, NEEDED_ORDER["mav"], "mav") == []


def test_exact_cubic_gets_an_interpolating_spline_without_warnings() -> None:
    # The 4th differences of a cubic are rounding noise; s must be 0, not a tiny s FITPACK
    # cannot meet.
    t = np.linspace(0.0, 3.0, 50)
    samples = Samples(t, np.column_stack([t**3, t**2, np.ones_like(t)]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fit = fit_spline(samples)
    assert [c.smoothing for c in fit.report.components] == [0.0, 0.0, 0.0]
    assert all(c.notes == () for c in fit.report.components)


def test_unreachable_smoothing_becomes_a_note_not_a_warning() -> None:
    t = np.linspace(0.0, 3.0, 50)
    noise = np.random.default_rng(0).standard_normal((50, 3))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fit = fit_spline(Samples(t, noise), smoothing=1e-30)
    assert all("s too small" in c.notes[0] for c in fit.report.components)


def test_the_reports_quadratic_for_rbar_b_is_flagged_as_a_poor_fit() -> None:
    # math.md section 8.5 aside: degree 2 cannot follow cos 2t over a full period.
    report = fit_polynomial(
        read_columnar((ROOT / "examples" / "mav_data.txt").read_bytes()), [4, 7, 2]
    ).report
    warnings = quality_warnings(report, "mav")
    assert len(warnings) == 1
    assert warnings[0].startswith("mav component B: the polynomial of")
    assert "R^2 = 0.0757" in warnings[0]
    assert (
        quality_warnings(
            fit_polynomial(read_columnar((ROOT / "examples" / "mav_data.txt").read_bytes())).report,
            "mav",
        )
        == []
    )
