"""What every frame kind returns: the frame, its rotation, and where it is defined."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


@dataclass(frozen=True)
class FrameSolution:
    """A moving orthonormal frame Q = [e1 e2 e3] and its rotation at N samples.

    Every array is finite at every sample; where the frame is undefined its
    entries are those of a regular stand-in, and the caller masks them.

    Attributes
    ----------
    frame_q : ndarray, shape (N, 3, 3)
        Q, columns e1, e2, e3 in GS components: maps frame components to GS
        components (G = Q^T maps GS components to frame components).
    omega_gs : ndarray, shape (N, 3)
        Angular velocity of the frame (e_i' = omega x e_i), rad/time, GS components.
    alpha_gs : ndarray, shape (N, 3)
        Angular acceleration omega', rad/time^2, GS components.
    valid : ndarray of bool, shape (N,)
        Where the frame, omega and alpha are defined.
    reasons : tuple of (str, ndarray of bool, shape (N,))
        Why the frame is undefined, per reason; the masks are disjoint and
        their union is ``~valid``.
    """

    frame_q: FloatArray
    omega_gs: FloatArray
    alpha_gs: FloatArray
    valid: BoolArray
    reasons: tuple[tuple[str, BoolArray], ...]

    @property
    def rotation_g(self) -> FloatArray:
        """G = Q^T, shape (N, 3, 3), rows e1, e2, e3: maps GS to frame components."""
        return np.swapaxes(self.frame_q, -1, -2)

    @property
    def omega_frame(self) -> FloatArray:
        """Angular velocity in frame components, G omega, shape (N, 3), rad/time."""
        return frame_components(self.frame_q, self.omega_gs)


def frame_components(frame_q: FloatArray, vectors_gs: FloatArray) -> FloatArray:
    """``Q^T x``: GS components (N, 3) to components along the frame's columns (N, 3)."""
    return np.stack([vec.dot(frame_q[:, :, i], vectors_gs) for i in range(3)], axis=-1)


def disjoint_reasons(*reasons: tuple[str, BoolArray]) -> tuple[tuple[str, BoolArray], ...]:
    """Reasons in order of precedence, each without the samples of those before it.

    Reasons that flag no sample are left out.
    """
    out = []
    taken: BoolArray | None = None
    for name, mask in reasons:
        own = mask if taken is None else mask & ~taken
        taken = mask if taken is None else taken | mask
        if own.any():
            out.append((name, np.asarray(own)))
    return tuple(out)
