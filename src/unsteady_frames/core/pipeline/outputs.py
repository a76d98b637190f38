"""What a chunk returns besides its series: the report's statistics, and what the checks read.

The protocols say what :mod:`.checks`, :mod:`.stencil_checks` and :mod:`.flagged_runs`
read of a classified curve, of the frame and of the Euler step, so that the
Frenet chunk (:mod:`.frenet_chunk`, whose steps write straight into the store) and
the chunk of any frame kind (:mod:`.any_frame`) share them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from unsteady_frames.core import degeneracy
from unsteady_frames.core.consistency import ComparisonAccumulator, OrthonormalityAccumulator
from unsteady_frames.core.names import Reason
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


class Classified(Protocol):
    """What the checks read of a classified curve (``kinematics.frenet_reference.CurveState``)."""

    @property
    def derivatives(self) -> FloatArray:
        """X, X', ..., X^(K), shape (K + 1, N, 3)."""
        ...

    @property
    def finite(self) -> BoolArray:
        """Where every derivative is finite, shape (N,)."""
        ...

    @property
    def moving(self) -> BoolArray:
        """Where T is defined, shape (N,)."""
        ...

    @property
    def curved(self) -> BoolArray:
        """Where N and B are defined too, shape (N,)."""
        ...

    @property
    def scaled(self) -> bool:
        """Whether vectors are unit-scaled before squaring."""
        ...


class FrameOnGrid(Protocol):
    """What the checks read of the frame (:class:`core.moving_frame.FrameOutput`)."""

    @property
    def q(self) -> FloatArray:
        """Q = [e1 e2 e3] as columns, shape (N, 3, 3)."""
        ...

    @property
    def omega_gs(self) -> FloatArray:
        """Angular velocity, GS components (rad/T), shape (N, 3)."""
        ...

    @property
    def valid(self) -> BoolArray:
        """Where the frame is defined, shape (N,)."""
        ...

    @property
    def rotation_rate(self) -> FloatArray:
        """|omega| (rad/T), shape (N,)."""
        ...

    @property
    def mothership(self) -> FloatArray:
        """R to R'''' with a regular stand-in where the frame is undefined."""
        ...

    @property
    def kind(self) -> str:
        """The frame kind's name (``frenet``, ``flight_path``, ``bishop``, ``attitude``)."""
        ...

    @property
    def rate_bounds(self) -> tuple[FloatArray, FloatArray] | None:
        """Bounds of the errors of Q' (1/T) and Q'' (1/T^2), each (N,); None when exact."""
        ...

    @property
    def reasons(self) -> tuple[tuple[Reason, BoolArray], ...]:
        """Flags of the frame beyond the mothership's own, each (N,)."""
        ...

    @property
    def orientation(self) -> Callable[[FloatArray, FloatArray], FloatArray] | None:
        """Q (M, 3, 3) at times (M,) given R, R', R'' (3, M, 3); None for Frenet."""
        ...

    @property
    def knots(self) -> FloatArray | None:
        """Times where ``orientation`` is only piecewise smooth; None if smooth."""
        ...


class EulerOnGrid(Protocol):
    """What the checks read of the Euler step (:class:`EulerOutput`)."""

    @property
    def omega_gs(self) -> FloatArray:
        """Angular velocity from the Euler rates, GS components (rad/T), shape (N, 3)."""
        ...

    @property
    def regular(self) -> BoolArray:
        """Where the Euler angles are regular, shape (N,)."""
        ...

    @property
    def frame_rate(self) -> FloatArray:
        """Q', exact, shape (N, 3, 3)."""
        ...


@dataclass(frozen=True)
class DerivativeAccumulators:
    """Per-chunk statistics of one body's derivative checks (orders 1 .. K)."""

    method: str
    orders: list[ComparisonAccumulator]
    unsmooth: int = 0


@dataclass
class ChunkChecks:
    """The consistency report's statistics of one chunk (math.md section 11)."""

    velocity: ComparisonAccumulator
    acceleration: ComparisonAccumulator
    angular_velocity: ComparisonAccumulator
    position: ComparisonAccumulator
    orthonormality: OrthonormalityAccumulator
    mothership_derivatives: DerivativeAccumulators = field(
        default_factory=lambda: DerivativeAccumulators("none", [])
    )
    mav_relative_derivatives: DerivativeAccumulators = field(
        default_factory=lambda: DerivativeAccumulators("none", [])
    )
    mav_velocity: ComparisonAccumulator = field(default_factory=ComparisonAccumulator)
    mav_acceleration: ComparisonAccumulator = field(default_factory=ComparisonAccumulator)
    identities: dict[str, ComparisonAccumulator] = field(default_factory=dict)
    unsmooth_samples: int = 0
    """Samples left out of a stencil check: not smooth within t +- 2h."""


@dataclass(frozen=True)
class ChunkOutput:
    """One chunk's series (written into ``store`` at ``offset``) and statistics."""

    offset: int
    time: FloatArray
    checks: ChunkChecks
    usable_samples: int
    runs: list[degeneracy.Run]
