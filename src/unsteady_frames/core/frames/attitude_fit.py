"""Measured attitude smoothed: a penalised spline per quaternion component (math.md section 13).

Interpolating noisy attitude exactly differentiates its noise: with noise
sigma (rad) and step h, omega errs by about sigma / h and alpha by
sigma / h^2.  :class:`SmoothAttitude` fits instead, after making the
samples continuous (q_i . q_(i-1) >= 0), each of the four quaternion
components with the penalised spline of
:func:`~unsteady_frames.core.fitting.penalized_spline.penalized_spline`
(quintic, smoothing by GCV, linear in the number of samples), and
normalises: q(t) = p(t) / |p(t)|.

Why the four components and not the rotation vector of R_ref(t)^T R_i
near a smooth reference: with continuous signs the components are a
global chart (no reference to fit first, no singular angle), the fit is
linear in the data, so its covariance is the spline's own and the bands
follow from it exactly as for positions, and q, q', q'' of the normalised
curve need only the quotient rule
(:mod:`~unsteady_frames.core.frames.quaternion_motion`), where the
rotation-vector chart needs the exponential map's derivative to second
order.  Normalising discards the noise along q itself; a rotation of
theta moves the vector components by about theta / 2.

:func:`choose_attitude_fit` picks the method: ``interpolate`` (scipy's
RotationSpline, :class:`~unsteady_frames.core.frames.attitude.AttitudeFrame`),
``smooth``, or ``auto``: smooth when :func:`attitude_noise` finds noise
above rounding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from scipy.spatial.transform import Rotation

from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.fitting.noise import EXACT_RESIDUAL_RTOL
from unsteady_frames.core.fitting.penalized_spline import PenalizedSpline, penalized_spline
from unsteady_frames.core.fitting.spline import SplineModel
from unsteady_frames.core.frames.attitude import AttitudeFrame
from unsteady_frames.core.frames.quaternion_motion import (
    QuaternionMotion,
    body_axis_angles,
    quaternion_motion,
)
from unsteady_frames.core.trajectory import FloatArray

AttitudeFitMethod = Literal["interpolate", "smooth", "auto"]
ATTITUDE_FIT_METHODS: tuple[AttitudeFitMethod, ...] = get_args(AttitudeFitMethod)

SPLINE_DEGREE = 5
"""Degree of each component's spline: q'' is then C^3, alpha smooth."""

ATTITUDE_ORDER = 2
"""Derivatives of q the frame uses (q'' for alpha)."""

NOISE_ORDERS = (6, 8)
"""Difference orders of :func:`attitude_noise`: the lower tells signal from noise."""

NOISE_FLATNESS = 0.5
"""Noise when the order-8 estimate is at least this fraction of the order-6 one (see there)."""

NOISE_FLOOR = EXACT_RESIDUAL_RTOL
"""Rounding: a noise estimate (rad) at or below this counts as none (quaternions are unit)."""

MIN_SMOOTH_SAMPLES = 2 * (SPLINE_DEGREE + 1)
"""Fewest samples the smoother fits (``auto`` interpolates below)."""


@dataclass(frozen=True)
class AttitudeNoise:
    """Noise of attitude samples, from their high differences in body axes.

    Attributes
    ----------
    per_axis : tuple of 3 float
        sigma about the body x, y, z axes, rad (the order-8 estimate).
    above_rounding : bool
        The noise dominates the high differences and exceeds ``NOISE_FLOOR``.
    """

    per_axis: tuple[float, float, float]
    above_rounding: bool


def continuous_quaternions(rotations: Rotation) -> FloatArray:
    """Return the rotations' quaternions (M, 4), scalar last, signed so q_i . q_(i-1) >= 0."""
    q = np.asarray(rotations.as_quat(), dtype=np.float64)
    turn = np.sum(q[1:] * q[:-1], axis=1) < 0.0
    sign = np.cumprod(np.where(turn, -1.0, 1.0))
    q[1:] *= sign[:, None]
    return q


def attitude_noise(q: FloatArray) -> AttitudeNoise:
    """Estimate the attitude noise per body axis from m-th differences, m = 6 and 8.

    The m-th differences of the continuous quaternions, turned into body-axis
    angles at the window's middle sample (:func:`body_axis_angles`), give
    sigma_m^2 = mean(angle^2) / C(2m, m), as
    :func:`~unsteady_frames.core.fitting.noise.estimate_noise` does for
    positions.  For white noise sigma_6 and sigma_8 agree; for a smooth
    signal sampled at step h, whose components' fastest frequency is w (half
    the rotation rate), sigma_8 / sigma_6 is about 1.07 sin(w h / 2)^2, so
    sigma_8 < ``NOISE_FLATNESS`` sigma_6 means the differences are still
    signal (measured: exact yaw at 2.0 rad per step with a slow pitch stays
    exact, at 2.2 it reads as noise).  Noise is above rounding on an axis
    where neither holds: sigma_8 >= ``NOISE_FLATNESS`` sigma_6 and
    sigma_8 > ``NOISE_FLOOR``.

    Parameters
    ----------
    q : ndarray, shape (M, 4)
        Continuous unit quaternions, scalar last, in time order.
    """
    sigma = []
    for m in NOISE_ORDERS:
        if q.shape[0] <= m:
            return AttitudeNoise((math.inf, math.inf, math.inf), False)
        middle = q[m // 2 : q.shape[0] - m + m // 2]
        angles = body_axis_angles(middle, np.diff(q, m, axis=0))
        sigma.append(np.sqrt(np.mean(angles**2, axis=0) / math.comb(2 * m, m)))
    low, high = sigma
    noisy = (high >= NOISE_FLATNESS * low) & (high > NOISE_FLOOR)
    x, y, z = (float(s) for s in high)
    return AttitudeNoise((x, y, z), bool(noisy.any()))


class SmoothAttitude:
    """The smoothed attitude q(t) = p(t) / |p(t)|, p a penalised spline per component.

    Parameters
    ----------
    times : ndarray, shape (M,)
        Strictly increasing sample times (T).
    quaternions : ndarray, shape (M, 4)
        Continuous unit quaternions, scalar last, body to GS.

    Raises
    ------
    FrameError
        Fewer than ``MIN_SMOOTH_SAMPLES`` samples.

    Attributes
    ----------
    fits : tuple of 4 PenalizedSpline
        Each component's fit (x, y, z, w) and what its GCV chose.
    time_range : tuple of float
        First and last sample time; outside, the splines are extrapolated.
    """

    def __init__(self, times: FloatArray, quaternions: FloatArray) -> None:
        if times.shape[0] < MIN_SMOOTH_SAMPLES:
            raise FrameError(
                f"Expected at least {MIN_SMOOTH_SAMPLES} attitude samples to smooth them; got "
                f"{times.shape[0]} (use fit method interpolate).",
                field="frame.fit.method",
            )
        self.fits: tuple[PenalizedSpline, ...] = tuple(
            penalized_spline(times, quaternions[:, j], SPLINE_DEGREE) for j in range(4)
        )
        self._models = [SplineModel(fit.spline, fit.covariance) for fit in self.fits]
        self.time_range = (float(times[0]), float(times[-1]))

    @property
    def knots(self) -> FloatArray:
        """Breakpoints of the splines (T): q is smooth between two of them."""
        return np.asarray(np.unique(self.fits[0].spline.t))

    def derivatives(self, t: FloatArray, order: int) -> FloatArray:
        """Return p and its derivatives up to ``order`` at ``t`` (N,), shape (order + 1, N, 4)."""
        out = np.empty((order + 1, t.shape[0], 4))
        for j, fit in enumerate(self.fits):
            out[0, :, j] = fit.spline(t)
            for k in range(1, order + 1):
                out[k, :, j] = fit.spline.derivative(k)(t)
        return out

    def derivative_covariance(self, t: FloatArray, order: int) -> FloatArray:
        """Covariance of (p_j, ..., p_j^(order)) at ``t``, shape (N, 4, order + 1, order + 1)."""
        return np.stack([m.derivative_covariance(t, order) for m in self._models], axis=1)

    def motion(self, t: FloatArray) -> QuaternionMotion:
        """Q, Q', Q'', omega and alpha of the smoothed attitude at ``t`` (N,)."""
        return quaternion_motion(self.derivatives(t, ATTITUDE_ORDER))

    def rotation(self, t: FloatArray) -> Rotation:
        """Return the normalised fit at ``t`` (N,), body to GS."""
        return Rotation.from_quat(self.derivatives(np.asarray(t, dtype=np.float64), 0)[0])

    def orientation(self, t: FloatArray) -> FloatArray:
        """Q at ``t`` (N,), shape (N, 3, 3): the normalised fit, body to GS."""
        return np.asarray(self.rotation(t).as_matrix())


@dataclass(frozen=True)
class AttitudeFitChoice:
    """What the attitude's fit method chose: the ``requested`` one, on the samples' ``noise``.

    ``requested`` is ``interpolate``, ``smooth`` or ``auto``; ``noise`` the
    samples' estimate (:func:`attitude_noise`); ``smoothed`` the smoother, or
    None where the RotationSpline interpolates.
    """

    requested: AttitudeFitMethod
    noise: AttitudeNoise
    smoothed: SmoothAttitude | None

    @property
    def method(self) -> Literal["interpolate", "smooth"]:
        """Return the method used."""
        return "interpolate" if self.smoothed is None else "smooth"


def choose_attitude_fit(attitude: AttitudeFrame, requested: AttitudeFitMethod) -> AttitudeFitChoice:
    """Smooth the attitude samples or keep the exact interpolation, as ``requested`` says.

    ``auto`` smooths when :func:`attitude_noise` finds noise above rounding
    and there are at least ``MIN_SMOOTH_SAMPLES``; exact attitude then stays
    the exact RotationSpline.

    Raises
    ------
    FrameError
        ``smooth`` with fewer than ``MIN_SMOOTH_SAMPLES`` samples, or an unknown method.
    """
    if requested not in ATTITUDE_FIT_METHODS:
        raise FrameError(
            f"Expected an attitude fit method in {ATTITUDE_FIT_METHODS}; got {requested!r}.",
            field="frame.fit.method",
        )
    q = continuous_quaternions(attitude.rotations)
    noise = attitude_noise(q)
    enough = attitude.times.shape[0] >= MIN_SMOOTH_SAMPLES
    smooth = requested == "smooth" or (requested == "auto" and noise.above_rounding and enough)
    smoothed = SmoothAttitude(attitude.times, q) if smooth else None
    return AttitudeFitChoice(requested, noise, smoothed)
