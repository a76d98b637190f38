"""The fitted trajectory: three fitted components behind the Trajectory protocol.

A fit (:mod:`unsteady_frames.core.fitting.polynomial`, :mod:`unsteady_frames.core.fitting.spline`)
turns
:class:`~unsteady_frames.core.samples.Samples` into a :class:`FittedTrajectory`, which
implements :class:`~unsteady_frames.core.trajectory.Trajectory`, so the rest of the core
differentiates it like an expression.  Each component is a :class:`Model`
(a fitted scalar function of time with the covariance of its derivatives).

Derivatives are those of the fitted functions, exact to rounding; above the
fit's degree they are exactly zero.  Every fit is linear in the data, so it
carries the covariance its noise gives the derivatives
(:meth:`FittedTrajectory.derivative_covariance`, math.md section 12).
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from unsteady_frames.core.fitting.report import FitReport
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.time_range import outside
from unsteady_frames.core.trajectory import FloatArray


class Model(Protocol):
    """A fitted scalar function of time, with the covariance of its derivatives."""

    def __call__(self, t: FloatArray) -> FloatArray:
        """Evaluate at t, shape (N,) to (N,)."""
        ...

    def derivative(self, k: int) -> Model:
        """Return the k-th derivative, a model of its own (without covariance)."""
        ...

    def derivative_covariance(self, t: FloatArray, order: int) -> FloatArray:
        """Covariance of (f, f', ..., f^(order)) at each t, shape (N, order + 1, order + 1)."""
        ...


class FittedTrajectory:
    """A trajectory fitted to samples; implements :class:`~core.trajectory.Trajectory`.

    Built by :func:`fit_polynomial` and :func:`fit_spline`, not by hand.

    Attributes
    ----------
    time_range : tuple of float
        (t_min, t_max) of the samples, time.  Evaluating outside it
        extrapolates; :meth:`extrapolated` says where.
    report : FitReport
        What was fitted and how well.
    samples : Samples
        The data that was fitted.
    residuals : ndarray, shape (N, 3)
        ``samples.position - fit(samples.t)``, length, per component.
    """

    time_range: tuple[float, float] | None

    def __init__(self, samples: Samples, models: Sequence[Model], report: FitReport) -> None:
        self.samples = samples
        self.report = report
        self.time_range = (float(samples.t[0]), float(samples.t[-1]))
        # _derivatives[j][k] is the k-th derivative of component j, k = 0 .. degree; built
        # once here so that evaluating never mutates the object (safe to share across threads).
        self._derivatives = tuple(
            tuple([model] + [model.derivative(k) for k in range(1, fit.degree + 1)])
            for model, fit in zip(models, report.components, strict=True)
        )
        self._models = tuple(models)
        fitted = np.column_stack([derivatives[0](samples.t) for derivatives in self._derivatives])
        self.residuals: FloatArray = samples.position - fitted
        self.residuals.flags.writeable = False

    def __repr__(self) -> str:
        """Show each component's method and degree, and the time range."""
        methods = ", ".join(f"{c.method} {c.degree}" for c in self.report.components)
        return f"FittedTrajectory({methods}; time_range={self.time_range})"

    def derivatives(self, t: FloatArray, order: int) -> FloatArray:
        """Position and its time derivatives, exact for the fitted functions.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Times, in the data's time unit.  Times outside ``time_range``
            extrapolate the fit (see :meth:`extrapolated`).
        order : int
            Highest derivative wanted, >= 0 (the core asks for up to 4).

        Returns
        -------
        ndarray, shape (order + 1, N, 3)
            ``out[k]`` is d^k X / dt^k in length/time^k.  Derivatives above a
            component's degree are exactly zero.
        """
        order = operator.index(order)
        if order < 0:
            raise ValueError(f"expected a derivative order >= 0, got {order}")
        t = np.asarray(t, dtype=np.float64)
        if t.ndim != 1:
            raise ValueError(f"expected t of shape (N,), got shape {t.shape}")
        out = np.zeros((order + 1, t.shape[0], 3))
        for j, derivatives in enumerate(self._derivatives):
            for k, model in enumerate(derivatives[: order + 1]):
                out[k, :, j] = model(t)
        return out

    @property
    def covariance_known(self) -> bool:
        """False when a component's covariance was not computed (see ``MAX_DENSE_COEFFICIENTS``)."""
        return all(getattr(m, "covariance_known", True) for m in self._models)

    def derivative_covariance(self, t: FloatArray, order: int) -> FloatArray:
        """Covariance of the fitted derivatives caused by the data's noise.

        The fit is linear in the data, so the coefficients have a covariance
        (least squares for a polynomial, for an automatic spline that of the
        smoother one effective parameter rougher, ``BAND_EXTRA_PARAMETERS``;
        :class:`ComponentFitReport` ``noise_sigma`` scales it) and each
        derivative is a linear function of them.  Components are fitted
        independently, so they are uncorrelated.

        Parameters
        ----------
        t : ndarray, shape (N,)
        order : int
            Highest derivative, >= 0.

        Returns
        -------
        ndarray, shape (N, 3, order + 1, order + 1)
            ``out[i, j, k, m]`` = Cov(d^k X_j/dt^k, d^m X_j/dt^m) at t[i],
            length^2/time^(k + m).
        """
        order = operator.index(order)
        t = np.asarray(t, dtype=np.float64)
        return np.stack([m.derivative_covariance(t, order) for m in self._models], axis=1)

    def extrapolated(self, t: FloatArray) -> NDArray[np.bool_]:
        """Flag the times that lie outside the data's time range.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Times, in the data's time unit.

        Returns
        -------
        ndarray of bool, shape (N,)
            True where t is below t_min or above t_max by more than the
            rounding-level slack of :func:`unsteady_frames.core.time_range.outside` (the rule
            the analysis flags ``extrapolated`` samples with).
        """
        return outside(self.time_range, t)
