"""The request's ``frame`` (and the upload's ``attitude_file``) as a core frame specification.

No maths: the core checks the numbers (:mod:`unsteady_frames.core.frames`) and raises
:class:`~unsteady_frames.core.errors.FrameError` or :class:`~unsteady_frames.core.errors.DataError`
naming the field (``frame.up``, ``frame.quaternions.q[3]``) or, for a file, its
line and column; the runner turns them into problems.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core.columnar import read_table
from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.frames import (
    AttitudeSpec,
    BishopSpec,
    FlightPathSpec,
    FrameSpec,
    FrenetSpec,
    attitude_from_euler_321,
    attitude_from_quaternions,
)
from unsteady_frames.core.frames.attitude import ATTITUDE_LAYOUTS, attitude_from_table
from unsteady_frames.core.frames.flight_path import unit_up
from unsteady_frames.service.schemas.frames import (
    AttitudeFrameInput,
    BishopFrameInput,
    FlightPathFrameInput,
    FrameInput,
)

ATTITUDE_FILE = "attitude_file"
"""The upload form's part holding attitude samples."""


def _vector(values: list[float] | None) -> tuple[float, float, float] | None:
    if values is None:
        return None
    x, y, z = values
    return (x, y, z)


def frame_spec(
    frame: FrameInput | None,
    *,
    attitude_file: bytes | None = None,
    max_bytes: int = 2_000_000,
    max_rows: int = 200_000,
) -> FrameSpec:
    """Turn the request's ``frame`` (and an uploaded attitude file) into a core spec.

    Parameters
    ----------
    frame : FrameInput or None
        The validated field; None (left out) is ``frenet``.
    attitude_file : bytes, optional
        The upload's ``attitude_file`` part, read with the data files' rules.
    max_bytes, max_rows : int
        The data files' limits.

    Raises
    ------
    FrameError
        An unusable option (``frame.up`` zero) or attitude samples given twice
        or not at all.
    DataError
        Attitude samples that break the data rules (entry ``frame.quaternions.t[2]``,
        or a line and column of ``attitude_file``).
    """
    kind = frame if isinstance(frame, str) else (frame.kind if frame is not None else "frenet")
    if attitude_file is None and isinstance(frame, AttitudeFrameInput):
        attitude_file = frame.file
    if attitude_file is not None and kind != "attitude":
        raise FrameError(
            f'An {ATTITUDE_FILE} part needs "frame": "attitude" (or {{"kind": "attitude"}}) '
            f"in the request; the frame is {kind}.",
            field=ATTITUDE_FILE,
        )
    if isinstance(frame, FlightPathFrameInput):
        up = _vector(frame.up)
        if up is not None:
            unit_up(np.asarray(up))  # refuses a zero vector, naming frame.up
        return FlightPathSpec(up=up)
    if isinstance(frame, BishopFrameInput):
        return BishopSpec(initial_normal=_vector(frame.initial_normal))
    if kind == "flight_path":
        return FlightPathSpec()
    if kind == "bishop":
        return BishopSpec()
    if kind == "attitude":
        options = frame if isinstance(frame, AttitudeFrameInput) else None
        return _attitude(options, attitude_file, max_bytes=max_bytes, max_rows=max_rows)
    return FrenetSpec()


def _attitude(
    frame: AttitudeFrameInput | None,
    attitude_file: bytes | None,
    *,
    max_bytes: int,
    max_rows: int,
) -> AttitudeSpec:
    scalar_first = frame.scalar_first if frame is not None else False
    fit = frame.fit.method if frame is not None and frame.fit is not None else "auto"
    inline = frame is not None and (frame.quaternions is not None or frame.euler_321 is not None)
    if inline and attitude_file is not None:
        raise FrameError(
            f"Expected the attitude samples once: inline in frame or as {ATTITUDE_FILE}, not both.",
            field=ATTITUDE_FILE,
        )
    if frame is not None and frame.log is not None:
        return AttitudeSpec(
            attitude_from_quaternions(
                frame.log.t, frame.log.values, scalar_first=True, field=ATTITUDE_FILE
            ),
            fit=fit,
        )
    if attitude_file is not None:
        table = read_table(
            attitude_file, layouts=ATTITUDE_LAYOUTS, max_bytes=max_bytes, max_rows=max_rows
        )
        return AttitudeSpec(attitude_from_table(table, scalar_first=scalar_first), fit=fit)
    if frame is not None and frame.quaternions is not None:
        series = frame.quaternions
        return AttitudeSpec(
            attitude_from_quaternions(
                np.asarray(series.t),
                np.asarray(series.q),
                scalar_first=scalar_first,
                field="frame.quaternions",
            ),
            fit=fit,
        )
    if frame is not None and frame.euler_321 is not None:
        angles = frame.euler_321
        return AttitudeSpec(
            attitude_from_euler_321(
                np.asarray(angles.t), np.asarray(angles.angles), field="frame.euler_321"
            ),
            fit=fit,
        )
    raise FrameError(
        'The attitude frame needs its samples: "quaternions" or "euler_321" in frame, or '
        f"an {ATTITUDE_FILE} part (upload form).",
        field="frame",
    )
