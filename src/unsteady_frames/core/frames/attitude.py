"""Measured attitude: the mothership's body axes from quaternions or 3-2-1 Euler angles.

The samples are rotations that map body-axis components to GS components
(Q = [e1 e2 e3], the body x, y, z axes in GS components), at strictly
increasing times.  They are given as unit quaternions, scalar-last
``(x, y, z, w)`` as in ``scipy.spatial.transform.Rotation.from_quat`` (or
scalar-first with ``scalar_first``), or as 3-2-1 Euler angles
``(yaw, pitch, roll)`` in rad: Q = R3(yaw) R2(pitch) R1(roll), the intrinsic
z-y'-x'' sequence (``Rotation.from_euler("ZYX", ...)``).

``scipy.spatial.transform.RotationSpline`` interpolates them: a cubic in the
rotation vector on each interval, with continuous angular rate and
acceleration.  Its rates come in body components; the frame's
``omega_gs = Q omega_body`` and ``alpha_gs = Q alpha_body`` (the Q' term of
d/dt (Q omega_body) is Q (omega_body x omega_body) = 0).

The spline passes through the samples: its residual angles there (the angle
of ``spline(t_i) R_i^-1``) are rounding, reported as for data fits, and so
are the grid's runs outside the samples' time range (the spline is
extrapolated there).  Between the samples its error is that of a cubic,
O(dt^4) in angle, O(dt^3) in omega and O(dt^2) in alpha, except in the first
and last intervals: scipy's spline has zero angular acceleration at its
ends, which costs O(dt^2) in angle there when the true alpha is not zero.
:attr:`AttitudeFit.interpolation_error` estimates the largest angle error from
a spline through every other sample.  Consecutive samples must be less than
pi apart (a larger turn between two samples cannot be told from the shorter
one the other way).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.spatial.transform import Rotation, RotationSpline

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.columnar import Table
from unsteady_frames.core.errors import DataError
from unsteady_frames.core.frames.solution import FrameSolution
from unsteady_frames.core.samples import MIN_ROWS
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.time_range import outside
from unsteady_frames.core.trajectory import FloatArray

UNIT_TOLERANCE = thresholds.QUATERNION_UNIT_TOL
"""A quaternion's norm may differ from 1 by this (:data:`core.thresholds.QUATERNION_UNIT_TOL`)."""

LARGE_STEP = thresholds.ATTITUDE_LARGE_STEP
"""A turn between consecutive samples above this (rad) draws a warning."""


@dataclass(frozen=True)
class AttitudeFit:
    """How the attitude spline meets its samples.

    Attributes
    ----------
    residual_angles : ndarray, shape (M,)
        Angle (rad) between the spline and each sample at its time.
    max_residual, rms_residual : float
        Their maximum and root mean square, rad.
    interpolation_error : float
        Estimated largest angle (rad) between the spline and the true attitude
        between samples; inf with fewer than 5 samples.
    largest_step : float
        Largest turn between consecutive samples, rad.
    """

    residual_angles: FloatArray
    max_residual: float
    rms_residual: float
    interpolation_error: float
    largest_step: float


class AttitudeFrame:
    """The mothership's body axes interpolated from attitude samples.

    Build with :func:`attitude_from_quaternions` or :func:`attitude_from_euler_321`.

    Attributes
    ----------
    times : ndarray, shape (M,)
        The sample times.
    rotations : scipy.spatial.transform.Rotation, length M
        The samples, body to GS.
    time_range : tuple of float
        ``(times[0], times[-1])``.
    """

    def __init__(self, times: FloatArray, rotations: Rotation, *, field: str = "attitude") -> None:
        self.times = times
        self.rotations = rotations
        self.time_range = (float(times[0]), float(times[-1]))
        # Steps of 1e-300 or spans of 1e300 overflow the spline's coefficients: refused.
        with np.errstate(all="ignore"):
            try:
                self._spline = RotationSpline(times, rotations)
                check = self._spline(times, 2)
            except ValueError as exc:
                check = np.array([np.nan])
                reason = str(exc)
            else:
                reason = "its coefficients overflow"
        if not np.isfinite(check).all():
            raise DataError(
                f"The attitude samples cannot be interpolated ({reason}): their times are "
                "too close together or too far apart for floating point.",
                entry=f"{field}.t",
            )

    @property
    def knots(self) -> FloatArray:
        """Sample times: the spline is smooth between two of them."""
        return self.times

    def orientation(self, t: FloatArray) -> FloatArray:
        """Q at times ``t`` (N,), shape (N, 3, 3): columns e1 e2 e3 in GS components."""
        return np.asarray(self._spline(np.asarray(t, dtype=np.float64)).as_matrix())

    def outside(self, t: FloatArray) -> BoolArray:
        """Flag where ``t`` (N,) lies outside the samples' time range (the data fits' rule)."""
        return outside(self.time_range, t)

    def frame(self, t: FloatArray) -> FrameSolution:
        """Q, omega_gs and alpha_gs at ``t`` (N,); defined everywhere (extrapolated outside)."""
        t = np.asarray(t, dtype=np.float64)
        q = self.orientation(t)
        omega_body = np.asarray(self._spline(t, 1))
        alpha_body = np.asarray(self._spline(t, 2))
        return FrameSolution(
            frame_q=q,
            omega_gs=vec.columns_times(q, omega_body),
            alpha_gs=vec.columns_times(q, alpha_body),
            valid=np.ones(t.shape, dtype=bool),
            reasons=(),
        )

    @cached_property
    def fit(self) -> AttitudeFit:
        """Residual angles at the samples and the interpolation error estimate."""
        residual = (self._spline(self.times) * self.rotations.inv()).magnitude()
        steps = (self.rotations[:-1].inv() * self.rotations[1:]).magnitude()
        return AttitudeFit(
            residual_angles=np.asarray(residual),
            max_residual=float(residual.max()),
            rms_residual=float(np.sqrt(np.mean(residual**2))),
            interpolation_error=self._interpolation_error(),
            largest_step=float(steps.max()),
        )

    def _interpolation_error(self) -> float:
        """Return the every-other-sample spline's largest angle error at the left-out samples, / 4.

        The largest error is in the end intervals, where it scales as dt^2: the
        spline on twice the spacing errs about 4 times more than this one there
        (16 times in the interior, where this estimate is then pessimistic).
        """
        if self.times.size < 5:
            return float("inf")
        coarse = RotationSpline(self.times[::2], self.rotations[::2])
        left_out = self.times[1::2]
        inside = left_out < self.times[::2][-1]
        if not inside.any():
            return float("inf")
        error = (coarse(left_out[inside]) * self.rotations[1::2][inside].inv()).magnitude()
        return float(error.max()) / 4.0


def _checked_times(times: FloatArray, field: str) -> FloatArray:
    t = np.asarray(times, dtype=np.float64)
    if t.ndim != 1 or t.size < MIN_ROWS:
        raise DataError(
            f"Expected at least {MIN_ROWS} attitude samples; got {t.size}.", entry=f"{field}.t"
        )
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise DataError(f"Expected finite times; got {t[bad[0]]}.", entry=f"{field}.t[{bad[0]}]")
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise DataError(
            f"Expected strictly increasing times; t={t[i]:.17g} is not after t={t[i - 1]:.17g}.",
            entry=f"{field}.t[{i}]",
        )
    return t


def _checked_values(values: FloatArray, rows: int, width: int, field: str, name: str) -> FloatArray:
    v = np.asarray(values, dtype=np.float64)
    if v.shape != (rows, width):
        raise DataError(
            f"Expected {rows} rows of {width} numbers (one per time); got shape {v.shape}.",
            entry=f"{field}.{name}",
        )
    bad = np.argwhere(~np.isfinite(v))
    if bad.size:
        i, j = (int(x) for x in bad[0])
        raise DataError(
            f"Expected finite numbers; got {v[i, j]}.", entry=f"{field}.{name}[{i}][{j}]"
        )
    return v


def attitude_from_quaternions(
    times: FloatArray,
    quaternions: FloatArray,
    *,
    scalar_first: bool = False,
    field: str = "quaternions",
    lines: tuple[int, ...] = (),
) -> AttitudeFrame:
    """Build the attitude frame from unit quaternions (body to GS) at ``times``.

    Parameters
    ----------
    times : ndarray, shape (M,), M >= 2
        Strictly increasing, finite.
    quaternions : ndarray, shape (M, 4)
        ``(x, y, z, w)``, or ``(w, x, y, z)`` with ``scalar_first``; unit to
        ``UNIT_TOLERANCE`` (then normalised).  q and -q are the same rotation.
    field : str
        Name for the messages (``entry`` of the errors: ``quaternions.q[3]``).
    lines : tuple of int, optional
        The file line of each sample (an uploaded file): errors then carry it.

    Raises
    ------
    DataError
        Naming the offending entry.
    """
    t = _checked_times(times, field)
    q = _checked_values(quaternions, t.size, 4, field, "q")
    norm = np.sqrt(np.sum(q * q, axis=1))
    bad = np.flatnonzero(np.abs(norm - 1.0) > UNIT_TOLERANCE)
    if bad.size:
        i = int(bad[0])
        raise DataError(
            f"Expected a unit quaternion (norm within {UNIT_TOLERANCE:g} of 1); its norm is "
            f"{norm[i]:.6g}.",
            entry=None if lines else f"{field}.q[{i}]",
            line=lines[i] if lines else None,
            column=2 if lines else None,
        )
    if scalar_first:
        q = q[:, [1, 2, 3, 0]]
    return AttitudeFrame(t, Rotation.from_quat(q / norm[:, None]), field=field)


def attitude_from_euler_321(
    times: FloatArray, angles: FloatArray, *, field: str = "euler_321"
) -> AttitudeFrame:
    """Build the attitude frame from 3-2-1 Euler angles ``(yaw, pitch, roll)``, rad.

    Q = R3(yaw) R2(pitch) R1(roll) maps body components to GS components.

    Raises
    ------
    DataError
        Naming the offending entry (``euler_321.angles[2][1]``).
    """
    t = _checked_times(times, field)
    a = _checked_values(angles, t.size, 3, field, "angles")
    return AttitudeFrame(t, Rotation.from_euler("ZYX", a), field=field)


ATTITUDE_LAYOUTS: tuple[tuple[str, ...], ...] = (
    ("t", "yaw", "pitch", "roll"),
    ("t", "qx", "qy", "qz", "qw"),
)
"""The two layouts of an attitude file: 3-2-1 angles (rad) or quaternions (body to GS)."""


def attitude_from_table(table: Table, *, scalar_first: bool = False) -> AttitudeFrame:
    """Build the attitude frame from an attitude file read with :data:`ATTITUDE_LAYOUTS`.

    Four columns are ``t, yaw, pitch, roll``; five are ``t`` and a quaternion
    (``qx, qy, qz, qw``, or ``qw, qx, qy, qz`` with ``scalar_first``).  The
    reader has checked the times and the cells; a non-unit quaternion is
    reported at its line.
    """
    if table.values.shape[1] == 3:
        return AttitudeFrame(table.t, Rotation.from_euler("ZYX", table.values))
    return attitude_from_quaternions(
        table.t, table.values, scalar_first=scalar_first, lines=table.lines
    )
