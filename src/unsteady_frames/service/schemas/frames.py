"""The request's ``frame``: which moving frame of the mothership rbar is given in.

A string shorthand (``"frenet"``, ``"flight_path"``, ``"bishop"``,
``"attitude"``) or an object with ``kind`` and that kind's options.  Left
out, ``"frenet"``: today's analysis, unchanged.  These models only check
shapes and limits; :mod:`unsteady_frames.service.inputs.frames` turns them into the core's
frame specifications (:mod:`unsteady_frames.core.frames.kinds`), where the numbers are
checked (a zero up vector, a non-unit quaternion, times not increasing).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, get_args

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PrivateAttr,
    Strict,
    Tag,
    model_validator,
)
from pydantic_core import PydanticCustomError

from unsteady_frames.core.frames import FRAME_KINDS, FrameKind
from unsteady_frames.core.frames.attitude_fit import AttitudeFitMethod
from unsteady_frames.core.logs import LogSeries
from unsteady_frames.service.ops.settings import get_settings

_LIMITS = get_settings()

FiniteFloat = Annotated[float, Strict(), Field(allow_inf_nan=False)]
"""A JSON number (an integer is fine), finite; never a boolean or a numeric string."""
Vector3 = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]
"""Three such numbers."""


def sample_times() -> Any:
    """Return the field of sample times (one per row) that every kind of samples has."""
    return Field(
        min_length=2,
        max_length=_LIMITS.max_data_rows,
        description=(
            "Sample times (time units), strictly increasing; at most "
            f"UNSTEADY_FRAMES_MAX_DATA_ROWS ({_LIMITS.max_data_rows})."
        ),
    )


def _without_null(schema: dict[str, Any]) -> None:
    """Document an optional field by its type alone: leaving it out, not null, is the way."""
    branches = schema.pop("anyOf", None)
    if branches is not None:
        schema.update(next(branch for branch in branches if branch.get("type") != "null"))
    schema.pop("default", None)


def _optional_direction(description: str) -> Any:
    """Return the field of an optional direction in GS components (example: GS z)."""
    return Field(
        None,
        description=description,
        examples=[[0.0, 0.0, 1.0]],
        json_schema_extra=_without_null,
    )


class FrenetFrameInput(BaseModel):
    """The mothership's Frenet-Serret frame [T N B] (the report's): undefined where straight."""

    model_config = ConfigDict(extra="forbid")

    kind: Literal["frenet"]


class FlightPathFrameInput(BaseModel):
    """Along track, horizontal left, up: e1 = T, e2 = k x T / |k x T|, e3 = e1 x e2."""

    model_config = ConfigDict(extra="forbid")

    kind: Literal["flight_path"]
    up: Vector3 | None = _optional_direction(
        "The up vector k in GS components (any nonzero length); left out, GS z. "
        "The frame is undefined where the track is within 1 mrad of k."
    )


class BishopFrameInput(BaseModel):
    """The rotation-minimising frame: e1 = T, omega = R' x R'' / |R'|^2 (no twist about T)."""

    model_config = ConfigDict(extra="forbid")

    kind: Literal["bishop"]
    initial_normal: Vector3 | None = _optional_direction(
        "e2 at the grid's first moving sample, GS components, projected onto the "
        "plane normal to T there. Left out: the Frenet N there if it exists, else "
        "GS z projected, else GS x. The frame's values depend on this start."
    )


class QuaternionSeries(BaseModel):
    """Attitude samples as unit quaternions that map body components to GS components."""

    model_config = ConfigDict(extra="forbid")

    t: list[FiniteFloat] = sample_times()
    q: list[Annotated[list[FiniteFloat], Field(min_length=4, max_length=4)]] = Field(
        min_length=2,
        max_length=_LIMITS.max_data_rows,
        description=(
            "One quaternion per time, [x, y, z, w] (scalar last, as scipy's "
            "Rotation.from_quat), or [w, x, y, z] with `scalar_first`; norm within 1e-3 of 1."
        ),
    )


class EulerSeries(BaseModel):
    """Attitude samples as 3-2-1 Euler angles: Q = R3(yaw) R2(pitch) R1(roll), body to GS."""

    model_config = ConfigDict(extra="forbid")

    t: list[FiniteFloat] = sample_times()
    angles: list[Vector3] = Field(
        min_length=2,
        max_length=_LIMITS.max_data_rows,
        description="One [yaw, pitch, roll] per time, rad (intrinsic z, y', x'').",
    )


class AttitudeFitInput(BaseModel):
    """How the attitude samples become a smooth rotation."""

    model_config = ConfigDict(extra="forbid")

    method: AttitudeFitMethod = Field(
        "auto",
        description=(
            "`interpolate`: scipy's RotationSpline through every sample (exact data). "
            "`smooth`: a penalised spline per quaternion component, its smoothing chosen by "
            "GCV, normalised; omega and alpha then get bands in `uncertainty`. `auto` (left "
            "out): `smooth` when the samples' noise is above rounding, else `interpolate`."
        ),
    )


class AttitudeFrameInput(BaseModel):
    """The mothership's measured body axes, interpolated or smoothed (`fit`).

    Give `quaternions` or `euler_321` inline, or neither and upload the
    samples as the form part `attitude_file` (time plus 4 quaternion or 3
    angle columns).
    """

    model_config = ConfigDict(extra="forbid")

    kind: Literal["attitude"]
    quaternions: QuaternionSeries | None = Field(
        None, description="Samples as quaternions.", json_schema_extra=_without_null
    )
    euler_321: EulerSeries | None = Field(
        None, description="Samples as 3-2-1 Euler angles.", json_schema_extra=_without_null
    )
    scalar_first: Annotated[bool, Strict()] = Field(
        False, description="Quaternions are [w, x, y, z] (inline or in the uploaded file)."
    )
    fit: AttitudeFitInput | None = Field(
        None,
        description='How the samples become a rotation; left out, {"method": "auto"}.',
        examples=[{"method": "smooth"}],
        json_schema_extra=_without_null,
    )
    _file: bytes | None = PrivateAttr(None)
    _log: LogSeries | None = PrivateAttr(None)

    def with_file(self, data: bytes) -> AttitudeFrameInput:
        """Return a copy holding the upload's ``attitude_file`` (read by the runner)."""
        copy = self.model_copy()
        copy._file = data
        return copy

    def with_log(self, series: LogSeries) -> AttitudeFrameInput:
        """Return a copy holding the quaternions read from an uploaded flight log.

        ``series.values`` has shape (n, 4), ``wxyz`` (scalar first), rotating body components
        into ground components; ``series.t`` is in s of the log's clock.
        """
        copy = self.model_copy()
        copy._file = None
        copy._log = series
        return copy

    @property
    def log(self) -> LogSeries | None:
        """Return the attitude read from an uploaded flight log, None otherwise."""
        return self._log

    @property
    def file(self) -> bytes | None:
        """Return the uploaded ``attitude_file``'s content, None for samples given inline."""
        return self._file

    @model_validator(mode="after")
    def _one_series(self) -> AttitudeFrameInput:
        if self.quaternions is not None and self.euler_321 is not None:
            raise PydanticCustomError(
                "quaternions_or_euler",
                "Expected at most one of quaternions and euler_321; got both",
            )
        return self


_TAGS = {
    "frenet": "FrenetFrame",
    "flight_path": "FlightPathFrame",
    "bishop": "BishopFrame",
    "attitude": "AttitudeFrame",
}


def _frame_kind(value: Any) -> str | None:
    if isinstance(value, str):
        return "FrameName"
    kind = value.get("kind") if isinstance(value, dict) else getattr(value, "kind", None)
    return _TAGS.get(kind) if isinstance(kind, str) else None


FrameName = Literal["frenet", "flight_path", "bishop", "attitude"]
"""The string shorthand: the kind with its default options."""

FrameInput = Annotated[
    Annotated[FrameName, Tag("FrameName")]
    | Annotated[FrenetFrameInput, Tag("FrenetFrame")]
    | Annotated[FlightPathFrameInput, Tag("FlightPathFrame")]
    | Annotated[BishopFrameInput, Tag("BishopFrame")]
    | Annotated[AttitudeFrameInput, Tag("AttitudeFrame")],
    Discriminator(
        _frame_kind,
        custom_error_type="frame_kind",
        custom_error_message=(
            "Expected a frame kind (frenet, flight_path, bishop or attitude), as a string "
            'or as {"kind": ...}'
        ),
    ),
]
"""The request's ``frame`` field (string shorthand or object)."""

FRAME_TAGS = frozenset(
    {"FrameName", "FrenetFrame", "FlightPathFrame", "BishopFrame", "AttitudeFrame"}
)
"""Tags of the ``frame`` union; left out of error field paths."""

FRAME_DESCRIPTION = (
    "The mothership's moving frame, in whose components `mav` (rbar) is given and whose "
    "omega and alpha the transport theorem uses: `frenet` (left out: the report's [T N B]), "
    "`flight_path` (along track, horizontal left, up), `bishop` (rotation-minimising) or "
    "`attitude` (measured body axes). A string names the kind with its defaults; an object "
    'sets its options, e.g. {"kind": "flight_path", "up": [0, 0, 1]}.'
)

if set(FRAME_KINDS) != set(get_args(FrameName)):  # one list of kinds
    raise ImportError(
        "unsteady_frames.service.schemas.frames.FrameName differs from "
        "unsteady_frames.core.frames.FRAME_KINDS"
    )


def frame_kind(value: FrameInput | None) -> FrameKind:
    """Return the kind named by a ``frame`` value (``frenet`` when left out)."""
    if value is None:
        return "frenet"
    if isinstance(value, str):
        return value
    return value.kind
