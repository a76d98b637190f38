"""The request's frame field: its shorthand, its objects, and what they become in the core."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import TypeAdapter, ValidationError

from unsteady_frames.core.errors import DataError, FrameError
from unsteady_frames.core.frames import AttitudeSpec, BishopSpec, FlightPathSpec, FrenetSpec
from unsteady_frames.service.inputs.frames import frame_spec
from unsteady_frames.service.schemas.frames import FrameInput

FRAME = TypeAdapter(FrameInput)


@pytest.mark.parametrize(
    ("value", "spec"),
    [
        ("frenet", FrenetSpec()),
        ({"kind": "frenet"}, FrenetSpec()),
        ("flight_path", FlightPathSpec()),
        ({"kind": "flight_path", "up": [0, 0, -2]}, FlightPathSpec(up=(0.0, 0.0, -2.0))),
        ("bishop", BishopSpec()),
        (
            {"kind": "bishop", "initial_normal": [1, 0, 0]},
            BishopSpec(initial_normal=(1.0, 0.0, 0.0)),
        ),
    ],
)
def test_shorthand_and_objects_become_core_specs(value, spec):
    assert frame_spec(FRAME.validate_python(value)) == spec


def test_left_out_is_frenet():
    assert frame_spec(None) == FrenetSpec()


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("nope", "Input should be 'frenet', 'flight_path', 'bishop' or 'attitude'"),
        ({"kind": "nope"}, "Expected a frame kind"),
        (3, "Expected a frame kind"),
        ({"kind": "bishop", "up": [0, 0, 1]}, "Extra inputs are not permitted"),
        ({"kind": "flight_path", "up": [0, 1]}, "at least 3 items"),
        ({"kind": "flight_path", "up": [0, "1", 0]}, "valid number"),
        ({"kind": "attitude", "scalar_first": "yes"}, "valid boolean"),
    ],
)
def test_malformed_frames_are_refused_by_the_schema(value, message):
    with pytest.raises(ValidationError, match=message):
        FRAME.validate_python(value)


def test_zero_up_vector_is_refused_naming_the_field():
    with pytest.raises(FrameError, match="nonzero") as caught:
        frame_spec(FRAME.validate_python({"kind": "flight_path", "up": [0, 0, 0]}))
    assert caught.value.field == "frame.up"


def test_inline_quaternions_and_angles_become_an_attitude():
    q = [[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, np.sin(0.25), np.cos(0.25)]]
    spec = frame_spec(
        FRAME.validate_python({"kind": "attitude", "quaternions": {"t": [0, 1], "q": q}})
    )
    assert isinstance(spec, AttitudeSpec)
    angles = {"kind": "attitude", "euler_321": {"t": [0, 1], "angles": [[0, 0, 0], [0.5, 0, 0]]}}
    same = frame_spec(FRAME.validate_python(angles))
    assert isinstance(same, AttitudeSpec)
    t = np.array([0.3, 0.7])
    assert np.abs(spec.attitude.orientation(t) - same.attitude.orientation(t)).max() < 1e-15


def test_attitude_errors_name_the_entry_or_the_file_line():
    q = [[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.5]]
    with pytest.raises(DataError) as caught:
        frame_spec(
            FRAME.validate_python({"kind": "attitude", "quaternions": {"t": [0, 1], "q": q}})
        )
    assert caught.value.entry == "frame.quaternions.q[1]"
    data = b"t qx qy qz qw\n0 0 0 0 1\n1 0 0 0 1\n1 0 0 0 1\n"
    with pytest.raises(DataError, match="strictly increasing") as caught:
        frame_spec(FRAME.validate_python("attitude"), attitude_file=data)
    assert (caught.value.line, caught.value.column) == (4, 1)


@pytest.mark.parametrize(
    ("value", "data", "message"),
    [
        ("attitude", None, "needs its samples"),
        ("bishop", b"0 0 0 0 1\n1 0 0 0 1\n", 'needs "frame": "attitude"'),
        (
            {"kind": "attitude", "euler_321": {"t": [0, 1], "angles": [[0, 0, 0]] * 2}},
            b"0 0 0 0\n1 0 0 0\n",
            "once",
        ),
    ],
)
def test_attitude_samples_are_needed_exactly_once(value, data, message):
    with pytest.raises(FrameError, match=message):
        frame_spec(FRAME.validate_python(value), attitude_file=data)
