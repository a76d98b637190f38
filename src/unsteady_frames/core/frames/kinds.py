"""The frame kinds behind one interface, for the pipeline.

A :class:`MovingFrame` answers three questions at the samples of a chunk:

- ``solve``: the frame Q, its omega and alpha (for the transport theorem),
  and where it is defined;
- ``direct``: r, v and a of the MAV by differentiating r = R + Q rbar (jets
  for the closed-form kinds, stencils on the dense representation for the
  integrated and interpolated ones), never through omega or alpha;
- ``orientation``: Q at any times (the finite-difference check of r, figures).

The pipeline builds its frame step from a :data:`FrameSpec` with
:func:`unsteady_frames.core.frames.outputs.frame_step` (Bishop integrates
from the grid's start, so it needs the trajectory and the grid).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal, Protocol

import numpy as np

from unsteady_frames.core import jets, vec
from unsteady_frames.core.frames.attitude import AttitudeFrame
from unsteady_frames.core.frames.attitude_fit import (
    AttitudeFitChoice,
    AttitudeFitMethod,
    choose_attitude_fit,
)
from unsteady_frames.core.frames.bishop import BishopFrame
from unsteady_frames.core.frames.flight_path import (
    flight_path_derivatives,
    flight_path_frame,
    flight_path_orientation,
    unit_up,
)
from unsteady_frames.core.frames.frenet import frenet_frame, frenet_orientation
from unsteady_frames.core.frames.solution import FrameSolution
from unsteady_frames.core.kinematics.direct_dense import (
    ROUNDING,
    DenseDirectKinematics,
    dense_direct_kinematics,
)
from unsteady_frames.core.kinematics.direct_reference import direct_kinematics, frame_jet
from unsteady_frames.core.kinematics.frenet_reference import substitute_benign
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

FrameKind = Literal["frenet", "flight_path", "bishop", "attitude"]
FRAME_KINDS: tuple[FrameKind, ...] = ("frenet", "flight_path", "bishop", "attitude")

DirectMethod = Literal["jets", "central_stencil", "one_sided_stencil"]


@dataclass(frozen=True)
class FrenetSpec:
    """The mothership's Frenet-Serret frame [T N B]."""

    kind: Literal["frenet"] = "frenet"


@dataclass(frozen=True)
class FlightPathSpec:
    """Along track, horizontal left, up; ``up`` (GS components) replaces GS z."""

    up: tuple[float, float, float] | None = None
    kind: Literal["flight_path"] = "flight_path"


@dataclass(frozen=True)
class BishopSpec:
    """The rotation-minimising frame; ``initial_normal`` (GS components) starts it."""

    initial_normal: tuple[float, float, float] | None = None
    kind: Literal["bishop"] = "bishop"


@dataclass(frozen=True)
class AttitudeSpec:
    """Measured attitude, already read (:mod:`unsteady_frames.core.frames.attitude`).

    ``fit`` is ``interpolate`` (the exact RotationSpline), ``smooth`` or
    ``auto`` (smooth when the samples' noise is above rounding), see
    :mod:`unsteady_frames.core.frames.attitude_fit`.
    """

    attitude: AttitudeFrame
    kind: Literal["attitude"] = "attitude"
    fit: AttitudeFitMethod = "auto"

    @cached_property
    def choice(self) -> AttitudeFitChoice:
        """Return what ``fit`` chose (smoothed once, for the analysis and its bands)."""
        return choose_attitude_fit(self.attitude, self.fit)


FrameSpec = FrenetSpec | FlightPathSpec | BishopSpec | AttitudeSpec


@dataclass(frozen=True)
class DirectMotion:
    """The MAV by direct differentiation, GS components.

    Attributes
    ----------
    position_gs, velocity_gs, acceleration_gs : ndarray, shape (N, 3)
        r, v, a.
    frame_rate : ndarray, shape (N, 3, 3)
        Q' by the same method (for the Euler rates), 1/time.
    velocity_bound, acceleration_bound : ndarray, shape (N,), or None
        Error estimates of v and a where they come from stencils; None when
        exact (jets).
    method : str
        ``jets``, ``central_stencil`` or ``one_sided_stencil``.
    """

    position_gs: FloatArray
    velocity_gs: FloatArray
    acceleration_gs: FloatArray
    frame_rate: FloatArray
    velocity_bound: FloatArray | None
    acceleration_bound: FloatArray | None
    method: DirectMethod


class MovingFrame(Protocol):
    """One frame kind, ready for the samples of any chunk of one grid."""

    kind: FrameKind
    direct_method: DirectMethod

    def solve(
        self, t: FloatArray, mothership: FloatArray, dt: FloatArray, finite: BoolArray
    ) -> FrameSolution:
        """Q, omega, alpha and validity at ``t`` from R .. R'''' (5, N, 3)."""
        ...

    def direct(
        self,
        t: FloatArray,
        mothership: FloatArray,
        rbar: FloatArray,
        valid: BoolArray,
        time_scale: FloatArray,
        omega_norm: FloatArray,
    ) -> DirectMotion:
        """r, v, a from R .. R'''' (5, N, 3) and rbar .. rbar'' (3, N, 3), without omega.

        ``time_scale`` (N,) sets the stencils' step; ``omega_norm`` (N,) only
        their error bound.
        """
        ...

    def orientation(self, t: FloatArray, mothership: FloatArray) -> FloatArray:
        """Q (N, 3, 3) at times ``t`` given R, R', R'' there (3, N, 3)."""
        ...


def _compose(mothership: FloatArray, rbar: FloatArray, q_derivatives: FloatArray) -> FloatArray:
    """r, r', r'' (3, N, 3) of r = R + Q rbar by jet products of R, Q and rbar."""
    q_jet = jets.from_derivatives(q_derivatives[:3])
    rbar_jet = jets.from_derivatives(rbar[:3])
    position = jets.from_derivatives(mothership[:3])
    for axis in range(3):
        position = position + jets.scale_vector(rbar_jet[:, :, axis], q_jet[:, :, :, axis])
    return jets.to_derivatives(position)


def _from_stencils(motion: DenseDirectKinematics, method: DirectMethod) -> DirectMotion:
    """Return the direct motion of a dense frame (stencils on Q; see :mod:`.dense_direct`)."""
    return DirectMotion(
        motion.position_gs,
        motion.velocity_gs,
        motion.acceleration_gs,
        motion.frame_rate,
        motion.velocity_bound,
        motion.acceleration_bound,
        method,
    )


class FrenetMovingFrame:
    """Frenet: closed form, direct path by jets of T, N, B (today's analysis)."""

    kind: FrameKind = "frenet"
    direct_method: DirectMethod = "jets"

    def solve(
        self, t: FloatArray, mothership: FloatArray, dt: FloatArray, finite: BoolArray
    ) -> FrameSolution:
        """See :func:`unsteady_frames.core.frames.frenet.frenet_frame`."""
        return frenet_frame(mothership, dt, finite=finite)

    def direct(
        self,
        t: FloatArray,
        mothership: FloatArray,
        rbar: FloatArray,
        valid: BoolArray,
        time_scale: FloatArray,
        omega_norm: FloatArray,
    ) -> DirectMotion:
        """Jets of T, N, B (:mod:`unsteady_frames.core.kinematics.direct_reference`)."""
        regular = mothership if valid.all() else substitute_benign(mothership, ~valid)
        norms = [vec.norm(x) for x in regular[1:]]
        frame = frame_jet(regular, order=2, scale=not vec.in_safe_range(*norms))
        motion = direct_kinematics(regular, rbar, frame)
        return DirectMotion(
            motion.position_gs,
            motion.velocity_gs,
            motion.acceleration_gs,
            frame.derivatives_q()[1],
            None,
            None,
            "jets",
        )

    def orientation(self, t: FloatArray, mothership: FloatArray) -> FloatArray:
        """[T N B] from R', R''."""
        return frenet_orientation(mothership[1], mothership[2])


class FlightPathMovingFrame:
    """Flight path: closed form, direct path by jets of e1, e2, e3."""

    kind: FrameKind = "flight_path"
    direct_method: DirectMethod = "jets"

    def __init__(self, up: FloatArray | None = None) -> None:
        self.up = unit_up(up)

    def stand_in(self, mothership: FloatArray, valid: BoolArray) -> FloatArray:
        """R's derivatives with undefined samples replaced by a level track normal to ``up``."""
        if valid.all():
            return mothership
        out = mothership.copy()
        side = np.array([1.0, 0.0, 0.0]) if abs(self.up[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        along = vec.cross(self.up[None], side[None])[0]
        along /= np.sqrt(along @ along)
        out[:, ~valid] = 0.0
        out[1, ~valid] = along
        out[2, ~valid] = vec.cross(self.up[None], along[None])[0]
        return out

    def solve(
        self, t: FloatArray, mothership: FloatArray, dt: FloatArray, finite: BoolArray
    ) -> FrameSolution:
        """See :func:`unsteady_frames.core.frames.flight_path.flight_path_frame`."""
        return flight_path_frame(mothership, dt, up=self.up, finite=finite)

    def direct(
        self,
        t: FloatArray,
        mothership: FloatArray,
        rbar: FloatArray,
        valid: BoolArray,
        time_scale: FloatArray,
        omega_norm: FloatArray,
    ) -> DirectMotion:
        """Jets of e1 = T, e2 = k x T / |k x T|, e3 = e1 x e2."""
        regular = self.stand_in(mothership, valid)
        q = flight_path_derivatives(regular, 2, up=self.up)
        r = _compose(regular, rbar, q)
        return DirectMotion(r[0], r[1], r[2], q[1], None, None, "jets")

    def orientation(self, t: FloatArray, mothership: FloatArray) -> FloatArray:
        """[e1 e2 e3] from R'."""
        return flight_path_orientation(mothership[1], self.up)


class BishopMovingFrame:
    """Bishop: integrated once from the grid's start, direct path by central stencils."""

    kind: FrameKind = "bishop"
    direct_method: DirectMethod = "central_stencil"

    def __init__(self, frame: BishopFrame) -> None:
        self.frame = frame

    def solve(
        self, t: FloatArray, mothership: FloatArray, dt: FloatArray, finite: BoolArray
    ) -> FrameSolution:
        """See :meth:`unsteady_frames.core.frames.bishop.BishopFrame.frame`."""
        return self.frame.frame(t, mothership, dt, finite=finite)

    def direct(
        self,
        t: FloatArray,
        mothership: FloatArray,
        rbar: FloatArray,
        valid: BoolArray,
        time_scale: FloatArray,
        omega_norm: FloatArray,
    ) -> DirectMotion:
        """Central stencils on the integrated frame (:mod:`core.kinematics.direct_dense`)."""
        motion = dense_direct_kinematics(
            self.frame.orientation,
            t,
            mothership[:3],
            rbar,
            time_scale,
            frame_noise=ROUNDING,
            drift_rate=self.frame.drift_rate,
            omega_norm=omega_norm,
        )
        return _from_stencils(motion, "central_stencil")

    def orientation(self, t: FloatArray, mothership: FloatArray) -> FloatArray:
        """[T e2 e3] from R' and the integrated normal."""
        return self.frame.orientation(t, mothership[1])


class AttitudeMovingFrame:
    """Measured attitude: a rotation spline, direct path by one-sided stencils in its pieces."""

    kind: FrameKind = "attitude"
    direct_method: DirectMethod = "one_sided_stencil"

    def __init__(self, attitude: AttitudeFrame) -> None:
        self.attitude = attitude

    def solve(
        self, t: FloatArray, mothership: FloatArray, dt: FloatArray, finite: BoolArray
    ) -> FrameSolution:
        """See :meth:`unsteady_frames.core.frames.attitude.AttitudeFrame.frame` (R is not used)."""
        return self.attitude.frame(t)

    def direct(
        self,
        t: FloatArray,
        mothership: FloatArray,
        rbar: FloatArray,
        valid: BoolArray,
        time_scale: FloatArray,
        omega_norm: FloatArray,
    ) -> DirectMotion:
        """One-sided stencils on the spline, inside one interval between samples."""
        motion = dense_direct_kinematics(
            self.attitude.orientation,
            t,
            mothership[:3],
            rbar,
            time_scale,
            frame_noise=ROUNDING,
            knots=self.attitude.knots,
        )
        return _from_stencils(motion, "one_sided_stencil")

    def orientation(self, t: FloatArray, mothership: FloatArray) -> FloatArray:
        """Return the spline's Q."""
        return self.attitude.orientation(t)
