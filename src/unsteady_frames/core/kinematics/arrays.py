"""The output arrays of the steps: plain float64 arrays and bool masks, written in place.

Each dataclass groups what one step writes (its kernel and its reference alike).
:meth:`allocate` makes fresh arrays for N samples; callers that hold one allocation for
a whole grid pass views of it instead (any C-contiguous slice along the samples). Every
value is 0 where its mask is False.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Self

import numpy as np

from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

_SHAPES: dict[str, tuple[type, tuple[int, ...]]] = {
    "Scalar": (np.float64, ()),
    "Vector": (np.float64, (3,)),
    "Matrix": (np.float64, (3, 3)),
    "Mask": (np.bool_, ()),
}
Scalar = FloatArray
"""Shape (N,)."""
Vector = FloatArray
"""Shape (N, 3)."""
Matrix = FloatArray
"""Shape (N, 3, 3)."""
Mask = BoolArray
"""Shape (N,)."""


class _Arrays:
    """Base of the output groups: allocation from the fields' annotations."""

    @classmethod
    def allocate(cls, n: int) -> Self:
        """Fresh, uninitialised arrays of each field's shape for ``n`` samples."""
        values: dict[str, np.ndarray] = {}
        for f in fields(cls):  # type: ignore[arg-type]
            dtype, tail = _SHAPES[str(f.type)]
            values[f.name] = np.empty((n, *tail), dtype=dtype)
        return cls(**values)

    def columns(self) -> tuple[np.ndarray, ...]:
        """Return the arrays in field order: a kernel's output arguments."""
        return tuple(getattr(self, f.name) for f in fields(self))  # type: ignore[arg-type]


def put(out: np.ndarray, values: np.ndarray, valid: BoolArray) -> None:
    """Write ``values`` into ``out`` where ``valid`` (shape (N,)), 0 elsewhere."""
    shape = valid.shape + (1,) * (values.ndim - 1)
    np.copyto(out, np.where(valid.reshape(shape), values, 0.0))


def put_fields(out: object, source: object, valid: BoolArray, *names: str) -> None:
    """:func:`put` each array ``name`` of ``source`` into ``out``'s array of the same name."""
    for name in names:
        put(getattr(out, name), getattr(source, name), valid)


@dataclass(frozen=True)
class PathInputs:
    """What the transport and the direct steps both read, and nothing else.

    Attributes
    ----------
    mothership : ndarray, shape (5, N, 3)
        R .. R'''' in GS components (non-finite samples zeroed).
    mav_relative : ndarray, shape (K + 1, N, 3), K >= 2
        rbar, rbar', rbar'' (, ...) in frame components.
    frame_valid, mav_relative_finite : ndarray of bool, shape (N,)
        Where the mothership's frame is defined, and where rbar is finite.
    scaled : bool
        Whether R's magnitudes need unit-scaling before products.
    """

    mothership: FloatArray
    mav_relative: FloatArray
    frame_valid: BoolArray
    mav_relative_finite: BoolArray
    scaled: bool

    def columns(self) -> tuple[FloatArray, FloatArray, BoolArray, BoolArray, bool]:
        """Return the fields in order: a kernel's input arguments."""
        return (
            self.mothership,
            self.mav_relative,
            self.frame_valid,
            self.mav_relative_finite,
            self.scaled,
        )


@dataclass(frozen=True)
class InputArrays(_Arrays):
    """X, X', X'' where every derivative is finite (0 elsewhere), and where that is."""

    position: Vector
    velocity: Vector
    acceleration: Vector
    finite: Mask


@dataclass(frozen=True)
class CurveArrays(_Arrays):
    """Intrinsic kinematics of a curve (:func:`core.kinematics.steps.curve`).

    ``speed`` is valid where the derivatives are finite; ``tangential_acceleration``,
    ``normal_acceleration``, ``curvature`` and ``tangent`` where ``moving``;
    ``torsion``, ``normal`` and ``binormal`` where ``curved``.
    """

    speed: Scalar
    tangential_acceleration: Scalar
    normal_acceleration: Scalar
    curvature: Scalar
    torsion: Scalar
    tangent: Vector
    normal: Vector
    binormal: Vector
    moving: Mask
    curved: Mask


@dataclass(frozen=True)
class TransportArrays(_Arrays):
    """The rotating-frame approach (:func:`core.kinematics.steps.transport`), GS components.

    ``omega_gs``, ``omega_frenet`` (Frenet components) and ``alpha_gs`` are valid
    where the frame is; rho, r, v and a where the MAV's position is too.
    """

    omega_gs: Vector
    omega_frenet: Vector
    alpha_gs: Vector
    relative_position_gs: Vector
    position_gs: Vector
    velocity_gs: Vector
    acceleration_gs: Vector


@dataclass(frozen=True)
class DirectArrays(_Arrays):
    """The direct approach (:func:`unsteady_frames.core.kinematics.steps.direct`), GS components.

    r, v and a valid where the frame and the MAV's position are; Q = [T N B]
    and its derivative Q' where the frame is.
    """

    position_gs: Vector
    velocity_gs: Vector
    acceleration_gs: Vector
    frame_q: Matrix
    frame_q_rate: Matrix


@dataclass(frozen=True)
class EulerArrays(_Arrays):
    """3-1-3 angles (rad), rates (rad/time) and the Euler-rate angular velocity.

    ``theta`` is valid where the frame is; everything else where ``regular``.
    """

    phi: Scalar
    theta: Scalar
    psi: Scalar
    phi_rate: Scalar
    theta_rate: Scalar
    psi_rate: Scalar
    angular_velocity_frenet: Vector
    angular_velocity_gs: Vector
    regular: Mask


@dataclass(frozen=True)
class MotionArrays(_Arrays):
    """Speed (valid where v and a are), a_T and a_N (where ``moving``) of a pair v, a."""

    speed: Scalar
    tangential_acceleration: Scalar
    normal_acceleration: Scalar
    moving: Mask
