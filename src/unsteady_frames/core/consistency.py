"""Comparisons of the consistency report, accumulated chunk by chunk.

Each accumulator keeps only combinable statistics (maxima, scaled sums,
counts), so a grid processed in chunks gives the same report as one
processed whole.  Sums of squares are kept relative to the running maximum
(as LAPACK's nrm2 does), so that they cannot overflow.  The statistics of one
chunk come from :func:`unsteady_frames.core.kinematics.steps.compare` and
:func:`~unsteady_frames.core.kinematics.steps.orthonormality` (kernel or reference).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.consistency_report import Agreement, Orthonormality
from unsteady_frames.core.degeneracy import BoolArray
from unsteady_frames.core.kinematics import steps
from unsteady_frames.core.thresholds import BOUND_SAFETY, NO_DIGIT, ORTHONORMALITY_TOLERANCE
from unsteady_frames.core.trajectory import FloatArray


def _above(bound: float, than: float) -> bool:
    """Whether ``bound`` replaces ``than`` as the largest bound (a NaN is the largest)."""
    return bound > than or (np.isnan(bound) and not np.isnan(than))


@dataclass
class ComparisonAccumulator:
    """Running statistics of ``|value - reference|`` (Euclidean norm per sample).

    ``bound_max`` optionally tracks the largest expected error, at ``bound_time``
    (bounded checks: the stencils', the exact comparisons' rounding).
    ``scaled_sum_squares`` is the sum of ``(|delta| / max_abs)^2``.
    """

    max_abs: float = 0.0
    at_time: float | None = None
    reference_max: float = 0.0
    scaled_sum_squares: float = 0.0
    count: int = 0
    bound_max: float = 0.0
    bound_time: float | None = None

    def add(
        self,
        time: FloatArray,
        value: FloatArray,
        reference: FloatArray,
        valid: BoolArray,
        bound: FloatArray | None = None,
    ) -> None:
        """Add the samples where ``valid``.

        Parameters
        ----------
        time : ndarray, shape (N,)
        value, reference : ndarray, shape (N,) or (N, ...)
        valid : ndarray of bool, shape (N,)
        bound : ndarray, shape (N,), optional
            Expected error per sample.
        """
        if not valid.any():
            return
        count, peak, at_time, sum_squares, reference_max = steps.compare(
            time, value, reference, valid
        )
        self._merge_squares(peak, sum_squares)
        if self.at_time is None or peak > self.max_abs:
            self.max_abs, self.at_time = peak, at_time
        self.count += count
        self.reference_max = max(self.reference_max, reference_max)
        self._fold_bound(time, valid, bound)

    def _fold_bound(self, time: FloatArray, valid: BoolArray, bound: FloatArray | None) -> None:
        """Keep the largest ``bound`` where ``valid``, and its time (a NaN counts as largest)."""
        if bound is None:
            return
        bounds, times = vec.select(bound, valid), vec.select(time, valid)
        worst = int(np.argmax(np.where(np.isnan(bounds), np.inf, bounds)))
        largest = float(bounds[worst])
        if _above(largest, self.bound_max):
            self.bound_max, self.bound_time = largest, float(times[worst])

    def _merge_squares(self, peak: float, sum_squares: float) -> None:
        """Fold a sum of squares relative to ``peak`` into ours (relative to max_abs)."""
        if peak > self.max_abs:
            ratio = self.max_abs / peak
            self.scaled_sum_squares = self.scaled_sum_squares * ratio * ratio + sum_squares
        elif peak > 0.0:
            ratio = peak / self.max_abs
            self.scaled_sum_squares += sum_squares * ratio * ratio

    def merge(self, other: ComparisonAccumulator) -> None:
        """Fold another chunk's statistics into this one."""
        if other.count == 0:
            return
        self._merge_squares(other.max_abs, other.scaled_sum_squares)
        if self.at_time is None or other.max_abs > self.max_abs:
            self.max_abs, self.at_time = other.max_abs, other.at_time
        self.count += other.count
        self.reference_max = max(self.reference_max, other.reference_max)
        if _above(other.bound_max, self.bound_max):
            self.bound_max, self.bound_time = other.bound_max, other.bound_time

    def max_rel(self) -> float:
        """Return max |delta| / max |reference| (0 when both are 0)."""
        if self.max_abs == 0.0:
            return 0.0
        return self.max_abs / self.reference_max if self.reference_max > 0 else float("inf")

    def finish(self, tolerance: float) -> Agreement:
        """Return the :class:`Agreement`, with the verdict ``max_rel <= tolerance``."""
        max_rel = self.max_rel()
        rms = (
            self.max_abs * float(np.sqrt(self.scaled_sum_squares / self.count))
            if self.count
            else 0.0
        )
        return Agreement(
            max_abs=self.max_abs,
            max_rel=max_rel,
            rms=rms,
            at_time=self.at_time,
            tolerance=tolerance,
            passed=bool(max_rel <= tolerance),
            samples=self.count,
        )

    def finish_with_bound(self, floor: float) -> Agreement:
        """As :meth:`finish`, the tolerance being ``floor`` plus the error bound times a safety."""
        tolerance = floor
        if self.reference_max > 0:
            tolerance += BOUND_SAFETY * self.bound_max / self.reference_max
        return self.finish(tolerance)

    def finish_exact(self, floor: float) -> Agreement:
        """As :meth:`finish_with_bound`, for a comparison of two exact paths.

        A tolerance of :data:`NO_DIGIT` or more (or not a number) fails the check
        with the tolerance ``NO_DIGIT``: a bound that wide proves nothing.  (The
        stencil checks of the inputs keep theirs: a derivative a fit does not
        determine has a bound as large as itself.)
        """
        found = self.finish_with_bound(floor)
        if not found.tolerance < NO_DIGIT:
            return replace(found, tolerance=NO_DIGIT, passed=False)
        return found


@dataclass
class OrthonormalityAccumulator:
    """Running max |Q^T Q - I| and range of det Q."""

    max_deviation: float = 0.0
    det_min: float = float("inf")
    det_max: float = float("-inf")

    def add(self, frame_q: FloatArray, valid: BoolArray) -> None:
        """Add the frames ``frame_q`` (shape (N, 3, 3)) where ``valid``."""
        if not valid.any():
            return
        _, deviation, det_min, det_max = steps.orthonormality(frame_q, valid)
        self.max_deviation = max(self.max_deviation, deviation)
        self.det_min = min(self.det_min, det_min)
        self.det_max = max(self.det_max, det_max)

    def merge(self, other: OrthonormalityAccumulator) -> None:
        """Fold another chunk's statistics into this one."""
        self.max_deviation = max(self.max_deviation, other.max_deviation)
        self.det_min = min(self.det_min, other.det_min)
        self.det_max = max(self.det_max, other.det_max)

    def finish(self) -> Orthonormality:
        """Return the :class:`Orthonormality` with its verdict."""
        det_error = max(abs(self.det_min - 1.0), abs(self.det_max - 1.0))
        passed = max(self.max_deviation, det_error) <= ORTHONORMALITY_TOLERANCE
        return Orthonormality(
            max_deviation=self.max_deviation,
            det_min=self.det_min,
            det_max=self.det_max,
            tolerance=ORTHONORMALITY_TOLERANCE,
            passed=bool(passed),
        )
