"""The upload's ``sources``: which part of an uploaded flight log each file part reads.

``{"sources": {"attitude_file": {"topic": "vehicle_attitude", "start": 10, "stop": 60}}}`` in the
upload's ``request`` field; each key is a file part holding a log, each value a
:class:`LogSourceInput`, mapped onto core's :class:`~unsteady_frames.core.logs.Source` (every
field left out takes the format's default, listed in ``docs/logs.md``).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, StrictFloat, StrictInt, model_validator

from unsteady_frames.core.logs import Source

FiniteFloat = Annotated[StrictFloat | StrictInt, Field(allow_inf_nan=False)]


class LogSourceInput(BaseModel):
    """One log part's selection: topic, instance, fields, TF child frame, window, origin."""

    model_config = ConfigDict(extra="forbid")

    topic: Annotated[str, Field(min_length=1, max_length=200)] | None = Field(
        None, description="ULog topic, DataFlash or MAVLink message, or ROS topic."
    )
    instance: Annotated[StrictInt, Field(ge=0, le=255)] | None = Field(
        None, description="ULog multi_id, DataFlash instance, or MAVLink system id."
    )
    fields: list[Annotated[str, Field(min_length=1, max_length=100)]] | None = Field(
        None,
        min_length=3,
        max_length=4,
        description="Field names: 3 for a position or 3-2-1 angles, 4 for a quaternion w, x, y, z.",
    )
    child_frame: Annotated[str, Field(min_length=1, max_length=200)] | None = Field(
        None, description="child_frame_id of a tf2_msgs/TFMessage topic."
    )
    start: FiniteFloat | None = Field(None, description="Window start, log seconds (included).")
    stop: FiniteFloat | None = Field(None, description="Window stop, log seconds (included).")
    origin: list[FiniteFloat] | None = Field(
        None,
        min_length=3,
        max_length=3,
        description="Latitude (deg), longitude (deg), altitude (m) of the local tangent plane.",
    )

    @model_validator(mode="after")
    def _core_rules(self) -> LogSourceInput:
        self.to_source()  # core's checks (window order, origin range, repeated fields)
        return self

    def to_source(self) -> Source:
        """Return core's :class:`~unsteady_frames.core.logs.Source` (ValueError if it refuses)."""
        origin = None
        if self.origin is not None:
            latitude, longitude, altitude = (float(value) for value in self.origin)
            origin = (latitude, longitude, altitude)
        return Source(
            topic=self.topic,
            instance=self.instance,
            fields=None if self.fields is None else tuple(self.fields),
            child_frame=self.child_frame,
            start=None if self.start is None else float(self.start),
            stop=None if self.stop is None else float(self.stop),
            origin=origin,
        )


class LogSources(BaseModel):
    """The request's ``sources``: a selection per file part holding a log."""

    model_config = ConfigDict(extra="forbid")

    mav_file: LogSourceInput | None = None
    mothership_file: LogSourceInput | None = None
    attitude_file: LogSourceInput | None = None

    def given(self) -> dict[str, LogSourceInput]:
        """Return the selections given, by file part."""
        return {
            name: value
            for name, value in (
                ("mav_file", self.mav_file),
                ("mothership_file", self.mothership_file),
                ("attitude_file", self.attitude_file),
            )
            if value is not None
        }
