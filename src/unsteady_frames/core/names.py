"""The shared vocabulary: the bodies and the reasons a sample is flagged.

These Literals are the values every layer uses (core, service, JSON, docs):
``FlaggedInterval.body`` and ``.reason``, ``NoUsableSampleError.reasons``
and the response's ``consistency.degenerate``.  A reason is a value, never a
formatted string: a caller that needs ``"mothership: zero_speed"`` for a
person writes it where it talks to that person.
"""

from __future__ import annotations

from typing import Final, Literal

Body = Literal["mothership", "mav_relative", "mav"]
"""``mothership``: R(t), GS components; ``mav_relative``: rbar(t), the MAV in the
mothership's frame (frame components); ``mav``: r = R + Q rbar, the MAV seen from
the ground station (GS components)."""

MOTHERSHIP: Final = "mothership"
MAV_RELATIVE: Final = "mav_relative"
MAV: Final = "mav"
BODIES: Final[tuple[Body, ...]] = (MOTHERSHIP, MAV_RELATIVE, MAV)

Reason = Literal[
    "not_finite",
    "zero_speed",
    "zero_curvature",
    "euler_singularity",
    "extrapolated",
    "published_undefined",
    "vertical_track",
    "attitude_extrapolated",
]
"""Why a sample is flagged (math.md section 7).

``not_finite``: the trajectory is not finite there (its series are null);
``zero_speed``: |X'| vanishes, T is undefined; ``zero_curvature``: X' and X''
are parallel, N and B are undefined; ``euler_singularity``: sin(theta) = 0,
phi and psi are undefined; ``extrapolated``: the sample lies outside a fitted
body's data (its values are computed, not null); ``published_undefined``: a
published (erroneous) formula of the errata is undefined there;
``vertical_track``: the track is within 1 mrad of the up vector, the flight-path
frame is undefined; ``attitude_extrapolated``: the sample lies outside the
measured attitude's time range (its spline is extrapolated; values computed).
"""

NOT_FINITE: Final = "not_finite"
ZERO_SPEED: Final = "zero_speed"
ZERO_CURVATURE: Final = "zero_curvature"
EULER_SINGULARITY: Final = "euler_singularity"
EXTRAPOLATED: Final = "extrapolated"
PUBLISHED_UNDEFINED: Final = "published_undefined"
VERTICAL_TRACK: Final = "vertical_track"
ATTITUDE_EXTRAPOLATED: Final = "attitude_extrapolated"
REASONS: Final[tuple[Reason, ...]] = (
    NOT_FINITE,
    ZERO_SPEED,
    ZERO_CURVATURE,
    EULER_SINGULARITY,
    EXTRAPOLATED,
    VERTICAL_TRACK,
    ATTITUDE_EXTRAPOLATED,
)

Flag = tuple[Body, Reason]
"""One (body, reason) pair, as ``NoUsableSampleError.reasons`` lists them."""
