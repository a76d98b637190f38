"""The frame kinds' names and specifications: what a request asks for.

A :data:`FrameSpec` names one kind of :data:`FRAME_KINDS` with its parameters
(an up vector, an initial normal, a measured attitude).  The pipeline builds
its frame step from it with :func:`unsteady_frames.core.frames.outputs.frame_step`,
once per grid (Bishop integrates from the grid's start, so it needs the
trajectory and the grid); each kind's mathematics lives in its own module
(:mod:`~unsteady_frames.core.frames.frenet`, ``flight_path``, ``bishop``, ``attitude``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal

from unsteady_frames.core.frames.attitude import AttitudeFrame
from unsteady_frames.core.frames.attitude_fit import (
    AttitudeFitChoice,
    AttitudeFitMethod,
    choose_attitude_fit,
)

FrameKind = Literal["frenet", "flight_path", "bishop", "attitude"]
FRAME_KINDS: tuple[FrameKind, ...] = ("frenet", "flight_path", "bishop", "attitude")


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
