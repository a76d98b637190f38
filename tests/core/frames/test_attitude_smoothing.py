"""Measured attitude smoothed (core.frames.attitude_fit): accuracy, noise, auto, bands."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from attitude_truth import noisy_quaternions, truth
from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.frames import AttitudeSpec, attitude_from_quaternions
from unsteady_frames.core.frames.attitude_fit import (
    attitude_noise,
    choose_attitude_fit,
    continuous_quaternions,
)
from unsteady_frames.core.uncertainty import propagate

MOTHERSHIP = compile_trajectory(["10*cos(0.1*t)", "10*sin(0.1*t)", "0.5*t"])
MAV = compile_trajectory(["1", "0.5", "-0.2"])
OMEGA = "frame_motion.angular_velocity.darboux"
ALPHA = "frame_motion.angular_acceleration"


def _errors(grid: np.ndarray, omega: np.ndarray, alpha: np.ndarray) -> tuple[float, float]:
    """Median |omega - truth| and |alpha - truth| on the grid."""
    _, true_omega, true_alpha = truth(grid)
    return (
        float(np.median(np.linalg.norm(omega - true_omega, axis=1))),
        float(np.median(np.linalg.norm(alpha - true_alpha, axis=1))),
    )


def test_smoothing_recovers_omega_and_alpha_of_noisy_attitude() -> None:
    # 100 Hz for 60 s, 1e-3 rad of noise per axis.  Measured (seed 1): omega 1.7e-4 rad/s,
    # alpha 3.0e-4 rad/s^2 (median |omega| 0.23); the exact interpolation: 0.23 and 50.
    t = np.arange(6000) * 0.01
    attitude = attitude_from_quaternions(t, noisy_quaternions(t, 1e-3, np.random.default_rng(1)))
    choice = choose_attitude_fit(attitude, "auto")
    assert choice.method == "smooth"
    assert choice.smoothed is not None
    grid = np.linspace(1.0, 59.0, 2000)
    motion = choice.smoothed.motion(grid)
    omega_error, alpha_error = _errors(grid, motion.omega_gs, motion.alpha_gs)
    assert omega_error < 1e-3
    assert alpha_error < 1e-2
    exact = attitude.frame(grid)
    interpolated = _errors(grid, exact.omega_gs, exact.alpha_gs)
    assert interpolated[0] > 100 * omega_error
    assert interpolated[1] > 1000 * alpha_error
    body = Rotation.from_matrix(motion.frame_q).inv().apply(motion.omega_gs)
    assert np.abs(body - motion.omega_body).max() < 1e-12


def test_quaternion_signs_do_not_matter() -> None:
    t = np.linspace(0.0, 20.0, 400)
    q = noisy_quaternions(t, 1e-3, np.random.default_rng(2))
    flipped = q * np.where(np.arange(t.size) % 3 == 0, -1.0, 1.0)[:, None]
    continuous = continuous_quaternions(Rotation.from_quat(flipped))
    assert np.all(np.sum(continuous[1:] * continuous[:-1], axis=1) > 0)
    one, two = (
        choose_attitude_fit(attitude_from_quaternions(t, x), "smooth").smoothed
        for x in (q, flipped)
    )
    assert one is not None
    assert two is not None
    grid = np.linspace(1.0, 19.0, 50)
    assert np.abs(one.motion(grid).alpha_gs - two.motion(grid).alpha_gs).max() < 1e-9


def test_noise_is_estimated_per_body_axis() -> None:
    t = np.arange(6000) * 0.01
    sigma = np.array([1e-3, 2e-4, 5e-3])
    noise = Rotation.from_rotvec(np.random.default_rng(3).normal(0.0, sigma, (t.size, 3)))
    q = continuous_quaternions(truth(t)[0] * noise)
    found = attitude_noise(q)
    assert found.above_rounding
    np.testing.assert_allclose(found.per_axis, sigma, rtol=0.1)


@pytest.mark.parametrize(
    "t",
    [np.linspace(0.0, 4.0, 21), np.arange(6000) * 0.01, np.linspace(0.0, 60.0, 50)],
    ids=["21 samples over 4 s", "100 Hz", "50 samples over 60 s"],
)
def test_exact_attitude_has_no_noise_above_rounding(t: np.ndarray) -> None:
    assert not attitude_noise(continuous_quaternions(truth(t)[0])).above_rounding


def test_auto_keeps_exact_attitude_exact() -> None:
    t = np.arange(2000) * 0.01
    attitude = attitude_from_quaternions(t, truth(t)[0].as_quat())
    grid = np.linspace(0.5, 19.5, 300)
    auto = analyze(MOTHERSHIP, MAV, grid, frame=AttitudeSpec(attitude))
    exact = analyze(MOTHERSHIP, MAV, grid, frame=AttitudeSpec(attitude, fit="interpolate"))
    assert auto.consistency.frame.attitude.fit_method == "interpolate"
    for name, values in exact.series.arrays.items():
        np.testing.assert_allclose(auto.series.data(name), values, rtol=0, atol=1e-9)


def test_smoothed_attitude_passes_its_checks_and_reports_its_fit() -> None:
    t = np.arange(3000) * 0.01
    attitude = attitude_from_quaternions(t, noisy_quaternions(t, 1e-3, np.random.default_rng(4)))
    grid = np.linspace(1.0, 29.0, 400)
    interpolated = analyze(MOTHERSHIP, MAV, grid, frame=AttitudeSpec(attitude, fit="interpolate"))
    assert not interpolated.consistency.consistent  # the noise differentiated twice
    result = analyze(MOTHERSHIP, MAV, grid, frame=AttitudeSpec(attitude))
    assert result.consistency.consistent
    frame = result.consistency.frame
    assert frame.direct_method == "jets"
    report = frame.attitude
    assert (report.fit_method, report.requested_fit) == ("smooth", "auto")
    np.testing.assert_allclose(report.noise, 1e-3, rtol=0.1)
    assert [s.component for s in report.smoothing] == ["x", "y", "z", "w"]
    assert report.rms_residual_angle == pytest.approx(np.sqrt(3) * 1e-3, rel=0.1)
    omega_error, alpha_error = _errors(grid, result.series.data(OMEGA), result.series.data(ALPHA))
    assert omega_error < 1e-3
    assert alpha_error < 1e-2


def test_interpolated_attitude_has_null_bands_with_a_reason() -> None:
    t = np.arange(600) * 0.01
    attitude = attitude_from_quaternions(t, noisy_quaternions(t, 1e-3, np.random.default_rng(5)))
    spec = AttitudeSpec(attitude, fit="interpolate")
    grid = np.linspace(0.5, 5.5, 100)
    result = analyze(MOTHERSHIP, MAV, grid, frame=spec)
    bands = propagate(MOTHERSHIP, MAV, result, frame=spec)
    for name in (OMEGA, ALPHA, "mav.velocity.transport", "frame_motion.euler_angles.theta"):
        assert result.series.valid(name).all()
        assert not bands.series.valid(name).any(), name
    assert bands.series.valid("mothership.velocity").all()  # not built on the frame: 0
    assert result.consistency.frame.attitude.bands.startswith("null: the attitude is interpolated")


def test_smoothing_needs_a_dozen_samples() -> None:
    t = np.linspace(0.0, 1.0, 8)
    attitude = attitude_from_quaternions(t, truth(t)[0].as_quat())
    assert choose_attitude_fit(attitude, "auto").method == "interpolate"
    with pytest.raises(FrameError, match="at least 12"):
        choose_attitude_fit(attitude, "smooth")


def coverage(samples: int, span: float, draws: int, seed: int) -> dict[str, float]:
    """Share of the truth's omega_gs and alpha_gs components inside the 2-sigma band.

    ``draws`` noisy attitudes (1e-3 rad per axis) of ``samples`` samples over
    ``span`` s, smoothed, analysed and propagated on 100 times of the
    interior 90 %.
    """
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, span, samples)
    grid = np.linspace(0.05 * span, 0.95 * span, 100)
    _, omega, alpha = truth(grid)
    inside: dict[str, list[np.ndarray]] = {OMEGA: [], ALPHA: []}
    for _ in range(draws):
        attitude = attitude_from_quaternions(t, noisy_quaternions(t, 1e-3, rng))
        spec = AttitudeSpec(attitude, fit="smooth")
        result = analyze(MOTHERSHIP, MAV, grid, frame=spec)
        bands = propagate(MOTHERSHIP, MAV, result, frame=spec)
        for name, true in ((OMEGA, omega), (ALPHA, alpha)):
            error = np.abs(result.series.data(name) - true)
            inside[name].append(error <= 2.0 * bands.series.data(name))
    return {name: float(np.mean(values)) for name, values in inside.items()}


@pytest.mark.parametrize(
    ("samples", "span", "draws"),
    [
        (50, 10.0, 40),
        (2000, 60.0, 20),
        pytest.param(100_000, 60.0, 20, marks=pytest.mark.slow),
    ],
)
def test_smoothed_attitude_bands_are_calibrated(samples: int, span: float, draws: int) -> None:
    # Measured (seed 11): 50 samples 0.927 / 0.933 (omega / alpha), 2 000 samples 0.931 / 0.936,
    # 100 000 samples 0.940 / 0.945.  The bands ignore model error: 50 samples over 60 s
    # (up to 0.6 rad per step) do not resolve this motion and cover 0.41 / 0.29.
    found = coverage(samples, span, draws, seed=11)
    for name, share in found.items():
        assert 0.90 <= share <= 0.98, (name, share)
