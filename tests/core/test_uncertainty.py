"""Uncertainty of fits and of the analysis: covariances, propagation, calibration, cost.

Independent paths: the spline's derivative covariance against the dense
basis matrix, the polynomial's against the closed form of least squares,
:func:`unsteady_frames.core.uncertainty.propagate` against brute force (the analysis re-run
on coefficients drawn from their covariance), and the bands against the
truth by Monte Carlo over noise draws.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pytest
from numpy.polynomial import Polynomial
from scipy.interpolate import BSpline
from scipy.optimize import brentq

from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.fitting.bands import band_warnings, derivative_bands
from unsteady_frames.core.fitting.penalized_spline import (
    BAND_EXTRA_PARAMETERS,
    MAX_SPLINE_INTERVALS,
    band_shrink,
    penalized_spline,
    penalty_matrix,
    penalty_order,
)
from unsteady_frames.core.fitting.polynomial import fit_polynomial
from unsteady_frames.core.fitting.spline import fit_spline
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.uncertainty import propagate

SIGMA = 1e-3
MOTHERSHIP = ["10*cos(t/5)", "10*sin(t/5)", "t"]
"""A slow helix: its frame is regular everywhere, so every MAV series is defined."""


def rbar_truth(t: np.ndarray) -> np.ndarray:
    """Issue 15's rbar = [0.6 + 0.2 sin 0.8t, 0.3 cos 0.6t, 0.1t - 0.3] and 2 derivatives."""
    zero = np.zeros_like(t)
    return np.stack(
        [
            np.column_stack([0.6 + 0.2 * np.sin(0.8 * t), 0.3 * np.cos(0.6 * t), 0.1 * t - 0.3]),
            np.column_stack([0.16 * np.cos(0.8 * t), -0.18 * np.sin(0.6 * t), zero + 0.1]),
            np.column_stack([-0.128 * np.sin(0.8 * t), -0.108 * np.cos(0.6 * t), zero]),
        ]
    )


def noisy(n: int, sigma: float, rng: np.random.Generator) -> tuple[np.ndarray, Samples]:
    t = np.linspace(0.0, 2.0 * math.pi, n)
    return t, Samples(t, rbar_truth(t)[0] + sigma * rng.standard_normal((n, 3)))


def interior(n: int) -> slice:
    """Return the interior 90 % of n samples."""
    return slice(int(0.05 * n), n - int(0.05 * n))


# ----------------------------------------------------------------------------
# covariances of the fitted derivatives


def test_spline_derivative_covariance_matches_the_dense_basis() -> None:
    _, samples = noisy(120, SIGMA, np.random.default_rng(11))
    fitted = fit_spline(samples)
    t = np.linspace(-0.3, 2 * math.pi + 0.3, 57)  # inside and extrapolated
    got = fitted.derivative_covariance(t, 4)
    for j, model in enumerate(fitted._models):
        spline = model.spline  # type: ignore[attr-defined]
        n_c = spline.c.shape[0]
        basis = BSpline(spline.t, np.eye(n_c), spline.k, extrapolate=True)
        rows = np.stack([basis(t)] + [basis.derivative(m)(t) for m in range(1, 5)], axis=1)
        want = np.einsum("ikp,pq,ilq->ikl", rows, model.covariance, rows)  # type: ignore[attr-defined]
        scale = np.sqrt(np.einsum("ikk->ik", want))
        np.testing.assert_allclose(
            got[:, j], want, rtol=0, atol=1e-10 * float(np.max(scale[:, :, None] * scale[:, None]))
        )


def test_polynomial_derivative_covariance_is_least_squares() -> None:
    # A fixed degree: C = s^2 (V^T V)^-1 in raw t, s^2 = RSS / (n - d - 1); derivative k of the
    # monomial basis t^p is p!/(p-k)! t^(p-k).  Independent of the window variable used inside.
    t, samples = noisy(80, SIGMA, np.random.default_rng(12))
    d = 6
    fitted = fit_polynomial(samples, d)
    vander = np.vander(t, d + 1, increasing=True)
    tq = np.linspace(0.5, 6.0, 9)
    got = fitted.derivative_covariance(tq, 2)
    for j in range(3):
        s2 = float(np.sum(fitted.residuals[:, j] ** 2)) / (80 - d - 1)
        cov = s2 * np.linalg.inv(vander.T @ vander)
        rows = np.zeros((tq.size, 3, d + 1))
        for k in range(3):
            for p in range(k, d + 1):
                rows[:, k, p] = math.perm(p, k) * tq ** (p - k)
        want = np.einsum("ikp,pq,ilq->ikl", rows, cov, rows)
        # The raw-t Vandermonde matrix of degree 6 on [0, 2 pi] has condition ~1e8.
        np.testing.assert_allclose(got[:, j], want, rtol=1e-5)


def test_spline_covariance_is_that_of_the_smoother_one_parameter_rougher() -> None:
    # Dense and direct: S = (B^T B + lambda_b P)^-1 B^T maps the data to coefficients, its
    # sampling covariance is sigma^2 S S^T, and lambda_b is where tr(B S) = tr A(lambda) + 1.
    t, samples = noisy(50, 1e-2, np.random.default_rng(4))
    y = samples.position[:, 1]
    fit = penalized_spline(t, y, 5)
    knots, k = fit.spline.t, fit.spline.k
    basis = BSpline.design_matrix(t, knots, k).toarray()
    penalty = penalty_matrix(knots, k, penalty_order(k))

    def smoother(lam: float) -> np.ndarray:
        return np.linalg.solve(basis.T @ basis + lam * penalty, basis.T)

    assert np.trace(basis @ smoother(fit.penalty)) == pytest.approx(fit.effective_parameters)
    target = fit.effective_parameters + BAND_EXTRA_PARAMETERS
    log_b = brentq(
        lambda x: np.trace(basis @ smoother(10.0**x)) - target, -12, math.log10(fit.penalty)
    )
    s = smoother(10.0**log_b)
    want = fit.sigma**2 * s @ s.T
    np.testing.assert_allclose(fit.covariance, want, rtol=0, atol=1e-6 * np.max(np.abs(want)))
    # Wider than the estimate's own sampling covariance, which leaves out the smoothing's bias.
    own = smoother(fit.penalty)
    rows = BSpline(knots, np.eye(knots.size - k - 1), k).derivative(2)(t)
    assert np.all(
        np.einsum("ip,pq,iq->i", rows, want, rows)
        > np.einsum("ip,pq,iq->i", rows, fit.sigma**2 * own @ own.T, rows)
    )


def test_band_shrink_reaches_its_trace_and_stops_at_least_squares() -> None:
    d = np.concatenate([np.zeros(5), np.logspace(-2, 6, 30)])
    for target in (5.0, 6.5, 20.0):
        shrink = band_shrink(d, 3.0, target)
        assert float(np.sum(shrink)) == pytest.approx(max(target, float(np.sum(1 / (1 + 1e3 * d)))))
    assert np.all(band_shrink(d, 3.0, 35.0) == 1.0)  # n_c: nothing left to lift
    assert np.all(band_shrink(np.zeros(4), 3.0, 5.0) == 1.0)


def test_exact_data_has_no_uncertainty() -> None:
    t = np.linspace(0.0, 3.0, 50)
    samples = Samples(t, np.column_stack([t**3, t**2, np.ones_like(t)]))
    assert np.all(fit_spline(samples).derivative_covariance(t, 4) == 0.0)


# ----------------------------------------------------------------------------
# propagation through the analysis


_FACTORS: dict[int, tuple[np.ndarray, np.ndarray]] = {}
"""Square roots of the coefficient covariances, by id (the covariance is kept alive with it)."""


def _draw(fitted: FittedTrajectory, rng: np.random.Generator) -> FittedTrajectory:
    """Draw the fit with coefficients from their covariance (same class, same samples)."""
    models = []
    for model in fitted._models:
        covariance = model.covariance  # type: ignore[attr-defined]
        if id(covariance) not in _FACTORS:
            values, vectors = np.linalg.eigh(covariance)
            _FACTORS[id(covariance)] = (vectors * np.sqrt(np.clip(values, 0, None)), covariance)
        factor = _FACTORS[id(covariance)][0]
        shift = factor @ rng.standard_normal(factor.shape[1])
        if hasattr(model, "polynomial"):
            p = model.polynomial
            coef = np.zeros(covariance.shape[0])
            coef[: p.coef.size] = p.coef
            models.append(type(model)(Polynomial(coef + shift, p.domain, p.window)))
        else:
            s = model.spline  # type: ignore[attr-defined]
            models.append(type(model)(BSpline(s.t, s.c + shift, s.k)))
    report = fitted.report
    degrees = [
        int(m.polynomial.degree()) if hasattr(m, "polynomial") else m.spline.k for m in models
    ]
    report = dataclasses.replace(
        report,
        components=tuple(
            dataclasses.replace(c, degree=d)
            for c, d in zip(report.components, degrees, strict=True)
        ),
    )
    return FittedTrajectory(fitted.samples, models, report)


def _get(result: AnalysisResult, name: str) -> np.ndarray:
    """Return the series ``name`` (its catalogue name, ``mav.velocity.direct``), unmasked."""
    node: object = result
    for part in name.split("."):
        node = getattr(node, part)
    return np.asarray(np.ma.getdata(node))


PROPAGATED = (
    "mav_relative.acceleration",
    "mav.position",
    "mav.velocity.transport",
    "mav.velocity.direct",
    "mav.acceleration.transport",
    "mav.acceleration.direct",
    "mav.speed.direct",
    "mav.tangential_acceleration.transport",
    "mav.normal_acceleration.direct",
    "mav_relative.curvature",
)


@pytest.mark.parametrize("method", ["polynomial", "spline"])
def test_propagation_matches_brute_force(method: str) -> None:
    # Brute force: re-run the whole analysis on fits whose coefficients are drawn from their
    # covariance; the sample standard deviation over 150 draws scatters by 1/sqrt(300) ~ 6 %.
    rng = np.random.default_rng(21)
    t, samples = noisy(120, SIGMA, rng)
    fitted = fit_polynomial(samples) if method == "polynomial" else fit_spline(samples)
    mothership = compile_trajectory(MOTHERSHIP)
    result = analyze(mothership, fitted, t)
    bands = propagate(mothership, fitted, result)
    draws = [analyze(mothership, _draw(fitted, rng), t) for _ in range(150)]
    for series in PROPAGATED:
        empirical = np.std([_get(d, series) for d in draws], axis=0)
        band = _get(bands, series)
        ratio = empirical / band
        assert 0.9 < float(np.median(ratio)) < 1.1, series
        assert np.percentile(ratio, 2) > 0.75, series
        assert np.percentile(ratio, 98) < 1.25, series


def test_a_fitted_mothership_gives_bands_for_the_frame_and_rotation() -> None:
    # The mothership fitted from samples of the helix (exact: no noise) plus noise 1e-4.
    rng = np.random.default_rng(5)
    t = np.linspace(0.0, 2.0 * math.pi, 150)
    helix = np.column_stack([10 * np.cos(t / 5), 10 * np.sin(t / 5), t])
    fitted = fit_spline(Samples(t, helix + 1e-4 * rng.standard_normal(helix.shape)))
    mav = compile_trajectory(["0.5", "0.2*cos(t)", "0"])
    result = analyze(fitted, mav, t)
    bands = propagate(fitted, mav, result)
    draws = [analyze(_draw(fitted, rng), mav, t) for _ in range(100)]
    for series in (
        "mothership.frame.tangent",
        "frame_motion.angular_velocity.darboux",
        "frame_motion.angular_acceleration",
        "mav.acceleration.direct",
    ):
        ratio = np.std([_get(d, series) for d in draws], axis=0) / _get(bands, series)
        assert 0.85 < float(np.median(ratio)) < 1.15, series
    # The relative position is an expression: its own bands are exactly zero.
    assert np.all(_get(bands, "mav_relative.acceleration") == 0.0)


def test_forward_differences_are_in_their_linear_regime(monkeypatch: pytest.MonkeyPatch) -> None:
    # The Jacobian of the analysis along each principal direction is a forward difference of
    # STEP = 1e-3 sigma; ten times that step moves no band by more than 0.5 % of its series'
    # largest band (measured 7e-4, at the torsion of rbar; 7e-5 from 1e-4 to 1e-3: the
    # truncation error is linear in the step), so the default's is below 0.05 %.
    rng = np.random.default_rng(9)
    t = np.linspace(0.0, 2.0 * math.pi, 150)
    helix = np.column_stack([10 * np.cos(t / 5), 10 * np.sin(t / 5), t])
    mothership = fit_spline(Samples(t, helix + 1e-4 * rng.standard_normal(helix.shape)))
    mav = fit_spline(noisy(150, SIGMA, rng)[1])
    result = analyze(mothership, mav, t)
    bands = propagate(mothership, mav, result)
    monkeypatch.setattr("unsteady_frames.core.uncertainty.STEP", 1e-2)
    coarse = propagate(mothership, mav, result)
    checked = 0
    for name in bands.series.arrays:
        band = bands.series.masked(name)
        valid = ~np.ma.getmaskarray(band)
        values = np.ma.getdata(band)
        if not valid.any() or np.max(values[valid]) == 0:
            continue
        difference = np.abs(values - np.ma.getdata(coarse.series.masked(name)))[valid]
        assert float(difference.max()) < 5e-3 * float(np.max(values[valid])), name
        checked += 1
    assert checked > 30


def test_bands_are_masked_where_the_series_is_undefined() -> None:
    # A MAV at rest relative to the mothership has no tangent: its a_T is null, so is its band.
    rng = np.random.default_rng(8)
    t = np.linspace(0.0, 2.0 * math.pi, 60)
    fitted = fit_polynomial(Samples(t, np.ones((60, 3)) + 0.0 * rng.standard_normal((60, 3))))
    mothership = compile_trajectory(MOTHERSHIP)
    result = analyze(mothership, fitted, t)
    bands = propagate(mothership, fitted, result)
    a_t = result.mav_relative.tangential_acceleration
    assert np.ma.getmaskarray(a_t).all()
    assert np.ma.getmaskarray(bands.mav_relative.tangential_acceleration).all()


# ----------------------------------------------------------------------------
# calibration: the truth inside the 2-sigma band


def coverage(
    method: str, n: int, sigma: float, draws: int, seed: int, *, mav: bool
) -> dict[str, float]:
    """Fraction of interior samples (and nonzero components) whose truth is within 2 sigma."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 2.0 * math.pi, n)
    exact = rbar_truth(t)
    inner = interior(n)
    mothership = compile_trajectory(MOTHERSHIP)
    truth = analyze(mothership, compile_trajectory(_RBAR), t) if mav else None
    hits: dict[str, list[float]] = {}
    for _ in range(draws):
        samples = Samples(t, exact[0] + sigma * rng.standard_normal((n, 3)))
        fitted = fit_polynomial(samples) if method == "polynomial" else fit_spline(samples)
        values = fitted.derivatives(t, 2)
        bands = derivative_bands(fitted, t, 2)
        for k, name in enumerate(("position", "velocity", "acceleration")):
            nonzero = np.any(exact[k] != 0, axis=0)  # rbar_B'' = 0: trivially covered
            inside = np.abs(values[k] - exact[k]) <= 2 * bands[k]
            hits.setdefault(name, []).append(float(inside[inner][:, nonzero].mean()))
        if truth is not None:
            result = analyze(mothership, fitted, t)
            sigma_result = propagate(mothership, fitted, result)
            for name, path in (
                ("mav.v", "mav.velocity.direct"),
                ("mav.a", "mav.acceleration.direct"),
            ):
                error = np.abs(_get(result, path) - _get(truth, path))
                inside = error <= 2 * _get(sigma_result, path)
                hits.setdefault(name, []).append(float(inside[inner].mean()))
    return {name: float(np.mean(v)) for name, v in hits.items()}


_RBAR = ["0.6 + 0.2*sin(0.8*t)", "0.3*cos(0.6*t)", "0.1*t - 0.3"]


@pytest.mark.parametrize("method", ["polynomial", "spline"])
@pytest.mark.parametrize(
    ("n", "sigma", "draws", "mav"), [(200, 1e-3, 30, True), (50, 1e-2, 100, False)]
)
def test_bands_are_calibrated_fast(
    method: str, n: int, sigma: float, draws: int, mav: bool
) -> None:
    # The 2-sigma band (95.4 % for a Gaussian error) holds the truth at 90 % to 99 % of the
    # interior samples: issue 15's case (with the MAV's v and a), and the fits alone at the
    # corner where GCV often smooths the spline down to a quartic (its bands once held
    # rbar'' at 81.8 %, see BAND_EXTRA_PARAMETERS).
    for name, fraction in coverage(method, n, sigma, draws, 3, mav=mav).items():
        assert 0.90 <= fraction <= 0.99, (name, fraction)


@pytest.fixture
def slow_requested(request: pytest.FixtureRequest) -> None:
    """Skip unless the slow tests are asked for: ``python -m pytest -m slow``."""
    expression = request.config.getoption("markexpr") or ""
    if "slow" not in expression or "not slow" in expression:
        pytest.skip("slow: run with -m slow")


CALIBRATION_SAMPLES = (50, 200, 2000)
CALIBRATION_NOISE = (1e-4, 1e-3, 1e-2)


@pytest.mark.slow
@pytest.mark.usefixtures("slow_requested")
@pytest.mark.parametrize("method", ["polynomial", "spline"])
@pytest.mark.parametrize("sigma", CALIBRATION_NOISE)
@pytest.mark.parametrize("n", CALIBRATION_SAMPLES)
def test_bands_are_calibrated(method: str, n: int, sigma: float) -> None:
    # Issue 15's grid, 200 draws each, the MAV's v and a through the whole analysis
    # (scripts/calibration_table.py prints the same numbers as a table).
    for name, fraction in coverage(method, n, sigma, 200, 17, mav=True).items():
        assert 0.90 <= fraction <= 0.99, (name, fraction)


# ----------------------------------------------------------------------------
# honest smoothing and cost


def test_spline_second_derivative_is_no_worse_than_the_polynomials() -> None:
    # Issue 15's case: 200 samples, sigma 1e-3; the interior 90 %, error relative to the
    # truth's largest |rbar''|, the mean over 10 seeds (0.060 vs 0.068 over seeds 100-129).
    errors: dict[str, list[float]] = {"polynomial": [], "spline": []}
    for seed in range(40, 50):
        t, samples = noisy(200, SIGMA, np.random.default_rng(seed))
        exact = rbar_truth(t)[2]
        inner = interior(200)
        for name, fitted in (
            ("polynomial", fit_polynomial(samples)),
            ("spline", fit_spline(samples)),
        ):
            error = fitted.derivatives(t, 2)[2] - exact
            errors[name].append(float(np.max(np.abs(error[inner])) / np.max(np.abs(exact))))
    assert np.mean(errors["spline"]) <= np.mean(errors["polynomial"])
    assert max(errors["spline"]) < 0.25  # the old FITPACK s = n sigma^2 gave 0.64


def hard_rows(n: int) -> Samples:
    """Issue 8's hard upload: rows ``i, i%7, i%5, 1``."""
    i = np.arange(n, dtype=np.float64)
    return Samples(i, np.column_stack([i % 7, i % 5, np.ones(n)]))


def test_automatic_spline_of_hard_data_is_bounded() -> None:
    # 100 000 rows: was minutes (FITPACK adding knots one by one); now one sparse pass and a
    # bounded number of knots.  The bound is generous (measured 0.5 s on a loaded machine).
    samples = hard_rows(100_000)
    start = time.process_time()
    fitted = fit_spline(samples)
    elapsed = time.process_time() - start
    for component in fitted.report.components[:2]:
        assert component.n_knots is not None
        assert component.n_knots <= MAX_SPLINE_INTERVALS + 2 * 5 + 1
        assert component.penalty is not None
        assert component.effective_parameters is not None
    assert elapsed < 5.0


def test_band_warning_names_the_body_the_derivative_and_the_worst_time() -> None:
    t, samples = noisy(60, 3e-2, np.random.default_rng(2))
    fitted = fit_spline(samples)
    messages = band_warnings(fitted, t, "mav", 2)
    assert any(
        m.startswith("mav: the 1-sigma band of the fitted acceleration exceeds 10%") and "t=" in m
        for m in messages
    ), messages
    quiet = fit_spline(noisy(200, 1e-6, np.random.default_rng(2))[1])
    assert band_warnings(quiet, t, "mav", 2) == []


def test_a_given_smoothing_on_many_rows_has_unknown_bands_not_a_dense_matrix() -> None:
    # s = 0 on 3 000 noisy rows interpolates: 3 006 coefficients, a covariance of 72 MB that
    # is not computed.  The bands are null (masked) throughout, and no warning claims them.
    t, samples = noisy(3000, SIGMA, np.random.default_rng(6))
    fitted = fit_spline(samples, smoothing=0.0)
    assert not fitted.covariance_known
    mothership = compile_trajectory(MOTHERSHIP)
    result = analyze(mothership, fitted, t)
    bands = propagate(mothership, fitted, result)
    assert np.ma.getmaskarray(bands.mav.acceleration.direct).all()
    assert np.ma.getmaskarray(bands.mothership.position).all()
    assert band_warnings(fitted, t, "mav", 2) == []
    # A given smoothing on few rows: the least-squares covariance at FITPACK's knots.
    small = fit_spline(noisy(100, SIGMA, np.random.default_rng(6))[1], smoothing=100 * SIGMA**2)
    assert small.covariance_known
    assert np.all(derivative_bands(small, t[:50], 2) > 0)
