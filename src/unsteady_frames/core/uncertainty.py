"""Uncertainty bands: the fits' noise pushed linearly through the analysis (math.md section 12).

A fitted body's derivatives at a sample t_i are linear in its coefficients,
so they have a covariance C_i
(:meth:`~unsteady_frames.core.fitting.trajectory.FittedTrajectory.derivative_covariance`, per
component, shape (K + 1, K + 1)).  Every output of the analysis at t_i
depends only on the two bodies' derivatives at t_i, so to first order

    Var(f_i) = g_i^T C_i g_i = sum_p (g_i . sqrt(lambda_p) u_p)^2,

with C_i = sum_p lambda_p u_p u_p^T.  :func:`propagate` gets each term
g_i . sqrt(lambda_p) u_p by re-running the whole chunk analysis, vectorised
over the samples, with the body's derivatives shifted along u_p by a small
fraction ``STEP`` of sqrt(lambda_p) (a forward difference): one run per
principal direction, (K + 1) x 3 for each fitted body, plus the base run.
A smoothed attitude (:mod:`unsteady_frames.core.frames.attitude_fit`) is
one more source, the same way: its four quaternion components' p, p', p''
are shifted (3 x 4 runs); an interpolated one has no noise model, and the
bands of the frame and of what is built on it are null.

Why differences, not an exact Jacobian: the shifts are exact (the jets are
linear in the fit's coefficients, so a shift of the coefficients is a
shift of the derivatives); only the analysis's own nonlinearity is
differenced.  An exact Jacobian would push the same (K + 1) x 3 tangent
directions through every step of the analysis (forward-mode jets carrying
a dual part): a differentiated twin of the pipeline, whose cost per
direction is that of a re-run or more (forward mode costs one to three
times the primal work per tangent), so it would buy accuracy, not time.
The differences are in their linear regime: from STEP to 10 STEP no band
moves by more than 7e-4 of its series' largest band, and 7e-5 from
STEP / 10 to STEP
(``test_forward_differences_are_in_their_linear_regime``), far below the
Monte Carlo's resolution of the calibration (about 1 %).

The bands are 1-sigma and linear: they say how much the data's noise moves
each number, not whether the fitted model is right (a degree too low, a
smoothing too strong).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from unsteady_frames.core import degeneracy
from unsteady_frames.core.catalogue import mask_names
from unsteady_frames.core.frames.attitude_fit import ATTITUDE_ORDER
from unsteady_frames.core.frames.kinds import FrameSpec
from unsteady_frames.core.frames.outputs import AttitudeStep, SmoothAttitudeStep, frame_step
from unsteady_frames.core.grid import validate_grid
from unsteady_frames.core.moving_frame import FrameKind, frenet
from unsteady_frames.core.pipeline import MAV_RELATIVE_ORDER, MOTHERSHIP_ORDER, run_chunk
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.thresholds import DEFAULT_CHUNK_SIZE
from unsteady_frames.core.trajectory import FloatArray, Trajectory

STEP = 1e-3
"""Forward-difference step along a principal direction, as a fraction of its 1-sigma."""

STEP_FLOOR = 1e-9
"""Smallest step, as a fraction of the direction's typical derivative magnitude (rounding)."""

ANGLES = {"frame_motion.euler_angles.phi", "frame_motion.euler_angles.psi"}
"""Series that wrap at +-pi: their differences are wrapped before squaring."""


class _Shifted:
    """A trajectory whose derivatives on one chunk are given arrays (base plus a shift)."""

    def __init__(self, derivatives: FloatArray, time_range: tuple[float, float] | None) -> None:
        self._derivatives = derivatives
        self.time_range = time_range

    def derivatives(self, t: FloatArray, order: int) -> FloatArray:
        assert t.shape[0] == self._derivatives.shape[1]
        assert order < self._derivatives.shape[0]
        return self._derivatives[: order + 1]


def _has_covariance(trajectory: Trajectory) -> bool:
    return callable(getattr(trajectory, "derivative_covariance", None))


def _series(
    bodies: Sequence[_Shifted], t: FloatArray, dt: FloatArray, frame: FrameKind
) -> dict[str, FloatArray]:
    """Every series of one pipeline run on the chunk ``t`` (no checks), by name.

    ``bodies``: the mothership's and rbar's derivatives on the chunk, in that order.
    """
    store = SeriesStore(t.size)
    run_chunk(bodies[0], bodies[1], t, dt, store, with_checks=False, frame_kind=frame)
    return store.arrays


def _directions(
    covariance: FloatArray, derivatives: FloatArray
) -> list[tuple[int, FloatArray, FloatArray]]:
    """Principal 1-sigma shifts of one body, per component and direction.

    Returns a list of (component j, shift (K + 1, N), step (N,)): the
    1-sigma shift sqrt(lambda_p) u_p of component j's derivatives, and the
    step (in units of that shift) the forward difference takes.
    """
    values, vectors = np.linalg.eigh(covariance)  # (N, 3, K+1), (N, 3, K+1, K+1)
    amplitude = np.sqrt(np.clip(values, 0.0, None))
    scale = np.sqrt(np.mean(np.square(derivatives), axis=(1, 2)))  # (K + 1,) typical |d_k|
    out = []
    for j in range(covariance.shape[1]):
        largest = float(amplitude[:, j].max(initial=0.0))
        for p in range(covariance.shape[2]):
            a = amplitude[:, j, p]
            if largest == 0.0 or float(a.max()) <= 1e-12 * largest:
                continue  # no noise in this direction (a derivative above the degree)
            u = vectors[:, j, :, p]  # (N, K + 1)
            typical = np.abs(u) @ scale  # (N,)
            step = np.maximum(STEP * a, STEP_FLOOR * typical)
            out.append((j, (a[:, None] * u).T, step / np.where(a > 0, a, 1.0)))
    return out


def _chunk_variance(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    dt: FloatArray,
    frame: FrameKind = frenet,
) -> dict[str, FloatArray]:
    """Variance of every series on the chunk ``t`` (shape (N,)), by series name."""
    with np.errstate(all="ignore"):
        ms = np.nan_to_num(np.asarray(mothership.derivatives(t, MOTHERSHIP_ORDER)))
        rb = np.nan_to_num(np.asarray(mav_relative.derivatives(t, MAV_RELATIVE_ORDER)))
    given = (_Shifted(ms, mothership.time_range), _Shifted(rb, mav_relative.time_range))
    base = _series(given, t, dt, frame)
    variance = {path: np.zeros_like(value) for path, value in base.items()}
    bodies = ((0, mothership, ms), (1, mav_relative, rb))
    for index, trajectory, derivatives in bodies:
        if not _has_covariance(trajectory):
            continue
        order = derivatives.shape[0] - 1
        covariance = trajectory.derivative_covariance(t, order)  # type: ignore[attr-defined]
        for j, shift, step in _directions(covariance, derivatives):
            shifted = derivatives.copy()
            shifted[:, :, j] += step * shift
            pair = list(given)
            pair[index] = _Shifted(shifted, trajectory.time_range)
            with np.errstate(all="ignore"):
                run = _series(pair, t, dt, frame)
            _add_direction(variance, base, run, step)
    if isinstance(frame, SmoothAttitudeStep):  # the smoothed attitude's own noise
        smoothed = frame.smoothed
        p = smoothed.derivatives(t, ATTITUDE_ORDER)
        for j, shift, step in _directions(smoothed.derivative_covariance(t, ATTITUDE_ORDER), p):
            shifted = p.copy()
            shifted[:, :, j] += step * shift
            moved = frame.with_derivatives(_Shifted(shifted, smoothed.time_range))
            with np.errstate(all="ignore"):
                run = _series(given, t, dt, moved)
            _add_direction(variance, base, run, step)
    return variance


def _add_direction(
    variance: dict[str, FloatArray],
    base: dict[str, FloatArray],
    run: dict[str, FloatArray],
    step: FloatArray,
) -> None:
    """Add one direction's squared forward difference (run - base) / step to ``variance``."""
    for path, value in run.items():
        difference = value - base[path]
        if path in ANGLES:
            difference = np.remainder(difference + math.pi, 2 * math.pi) - math.pi
        factor = (1.0 / step).reshape((-1,) + (1,) * (difference.ndim - 1))
        variance[path] += np.square(np.nan_to_num(difference * factor))


def propagate(
    mothership: Trajectory,
    mav_relative: Trajectory,
    result: AnalysisResult,
    *,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    frame: FrameSpec | None = None,
) -> AnalysisResult:
    """Propagate the fits' noise: the 1-sigma of every series of ``result``, in a like result.

    Parameters
    ----------
    mothership, mav_relative : Trajectory
        The trajectories ``result`` was computed from.  A fitted one (with
        ``derivative_covariance``) contributes its noise; an expression none.
    result : AnalysisResult
        ``analyze(mothership, mav_relative, result.time, frame=frame)``.
    frame : FrameSpec, optional
        The mothership's frame (Frenet when left out).  A Bishop frame's
        integrated normal is taken as given: the noise moves its T, not its start.
        A smoothed attitude contributes its noise; an interpolated one nulls
        the frame's bands (:func:`_unbanded_masks`).

    Returns
    -------
    AnalysisResult
        Same dataclasses, same shapes and units: each array holds the
        standard deviation of the matching array of ``result``, component by
        component, masked where ``result``'s is.  Its ``consistency`` is
        ``result.consistency``.
    """
    t = validate_grid(result.time)
    if not all(getattr(body, "covariance_known", True) for body in (mothership, mav_relative)):
        return _unknown(result)
    step = frame_step(frame, mothership, t)
    unbanded = _unbanded_masks(step)
    bands = SeriesStore(t.size)  # one allocation; each chunk written in place
    for start in range(0, t.size, chunk_size):
        stop = min(start + chunk_size, t.size)
        dt = degeneracy.local_step(
            t[start:stop],
            before=float(t[start - 1]) if start > 0 else None,
            after=float(t[stop]) if stop < t.size else None,
        )
        variance = _chunk_variance(mothership, mav_relative, t[start:stop], dt, step)
        sigma = {name: np.sqrt(value) for name, value in variance.items()}
        masks = {
            name: mask[start:stop] & (name not in unbanded)
            for name, mask in result.series.masks.items()
        }
        bands.write(start, sigma, masks)
    bands.find_non_finite()
    return AnalysisResult(time=result.time, series=bands, consistency=result.consistency)


def _unbanded_masks(step: object) -> frozenset[str]:
    """Return the masks whose series have no band: the frame's, on interpolated attitude.

    An attitude interpolated exactly (:class:`AttitudeStep`) has no noise
    model, so the frame and every series built on it (the masks not of the
    mothership's or rbar's own curve) are null in the bands, not 0; the
    reason is in ``consistency.frame.attitude.bands``.
    """
    if not isinstance(step, AttitudeStep):
        return frozenset()
    own = ("mothership", "mav_relative")
    return frozenset(name for name in mask_names() if name.split(".")[0] not in own)


def _unknown(result: AnalysisResult) -> AnalysisResult:
    """Return every band undefined: a fitted body's covariance is unknown."""
    bands = SeriesStore(result.time.shape[0])
    return AnalysisResult(time=result.time, series=bands, consistency=result.consistency)
