"""The catalogue of output series: each per-sample series declared once.

Every series the analysis returns is one :class:`SeriesSpec` in
:data:`CATALOGUE`: its name (the JSON path joined by dots, the one name of
the quantity in every layer), the frame of its components, its units in the
user's length L and time T, the validity mask it lives under and its meaning.
From it come the result object (:class:`unsteady_frames.core.result.AnalysisResult` allocates
one float64 array per series and one boolean mask per :data:`MASKS` entry),
the JSON, CSV and Arrow layouts (``unsteady_frames.service.outputs.to_json``), the OpenAPI response
models (``unsteady_frames.service.schemas.responses``) and the field table (``docs/fields.md``,
written by ``scripts/make_field_table.py``).

How to add a series (say, the MAV's jerk j = dr'''/dt, direct approach)
------------------------------------------------------------------------
1. Declare it here, in response order, e.g.
   ``SeriesSpec(("mav", "jerk", "direct"), GS, "L/T^3", "mav.defined",
   "j = d^3r/dt^3, GS components (length/time^3).")``; if it needs a new
   validity condition, add the mask to :data:`MASKS` (and :data:`MaskName`).
2. Compute it in the pipeline step that owns its formula
   (:mod:`unsteady_frames.core.pipeline`; here ``direct``, which would need R''''' and
   rbar'''' from ``evaluate``), and write it in the ``assemble`` step:
   ``out.write("mav.jerk.direct", jerk, ...)``.
3. Regenerate the docs: ``python scripts/export_openapi.py`` and
   ``python scripts/make_field_table.py``; the drift tests check both.

JSON, CSV, Arrow and the OpenAPI models follow from the declaration; no
other file spells the series.  A new subgroup (a path prefix no series used
before) needs its meaning in :data:`GROUPS`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final, Literal, get_args

from unsteady_frames.core.names import Body

Components = Literal["gs", "frenet", "rotation_g", "scalar"]
"""The frame of a series' components: GS x, y, z; along the mothership's T, N, B;
the rows of G (row T holds T's GS components, ...); or a scalar (an Euler angle,
whose name ends the path, is a scalar)."""

COMPONENT_LABELS: Final[dict[Components, tuple[str, ...]]] = {
    "gs": ("x", "y", "z"),
    "frenet": ("T", "N", "B"),
    "rotation_g": tuple(f"{row}.{col}" for row in ("T", "N", "B") for col in ("x", "y", "z")),
    "scalar": (),
}
"""Labels of each component (CSV and Arrow columns end with them)."""

SHAPES: Final[dict[Components, tuple[int, ...]]] = {
    "gs": (3,),
    "frenet": (3,),
    "rotation_g": (3, 3),
    "scalar": (),
}
"""Per-sample shape of a series: its array has shape ``(N, *shape)``."""

MaskName = Literal[
    "mothership.finite",
    "mothership.moving",
    "mothership.curved",
    "mav_relative.finite",
    "mav_relative.moving",
    "mav_relative.curved",
    "frame.defined",
    "mav.defined",
    "mav.moving_transport",
    "mav.moving_direct",
    "euler.regular",
]

MASKS: Final[dict[MaskName, str]] = {
    "mothership.finite": "R and its derivatives are finite.",
    "mothership.moving": "... and |R'| is not zero: T is defined.",
    "mothership.curved": "... and R', R'' are not parallel: N, B and the frame Q are defined.",
    "mav_relative.finite": "rbar and its derivatives are finite.",
    "mav_relative.moving": "... and |rbar'| is not zero: rbar's T is defined.",
    "mav_relative.curved": "... and rbar', rbar'' are not parallel: rbar's N, B are defined.",
    "frame.defined": "The mothership's moving frame (Frenet: mothership.curved) is defined.",
    "mav.defined": "The mothership's frame is defined and rbar is finite: r, v, a are.",
    "mav.moving_transport": "... and the transport-theorem speed |v| is not zero.",
    "mav.moving_direct": "... and the direct speed |v| is not zero.",
    "euler.regular": "The frame is defined and sin(theta) is not zero: phi, psi are.",
}
"""Every validity mask (one boolean (N,) array each) and what it asserts."""


@dataclass(frozen=True)
class SeriesSpec:
    """One per-sample series of the result.

    Attributes
    ----------
    path : tuple of str
        Where it sits in the JSON answer; ``path[0]`` is its group.
    components : Components
        The frame of its components (:data:`COMPONENT_LABELS`).
    unit : str
        In the user's length L and time T: ``L``, ``L/T``, ``1/L``, ``rad/T``, ``1``.
    mask : MaskName
        Where it is defined; elsewhere its data is 0 and its JSON null.
    meaning : str
        One line: the formula, its frame and where it is null.
    """

    path: tuple[str, ...]
    components: Components
    unit: str
    mask: MaskName
    meaning: str

    @property
    def name(self) -> str:
        """Return the series' one name: its path joined by dots."""
        return ".".join(self.path)

    @property
    def group(self) -> str:
        """Return the group the series belongs to (``include`` selects by it)."""
        return self.path[0]

    @property
    def shape(self) -> tuple[int, ...]:
        """Return the per-sample shape: (), (3,) or (3, 3)."""
        return SHAPES[self.components]

    @property
    def labels(self) -> tuple[str, ...]:
        """Return the component labels (empty for a scalar)."""
        return COMPONENT_LABELS[self.components]


def _curve(
    body: Body, components: Components, frame_meanings: tuple[str, str, str]
) -> list[SeriesSpec]:
    """Declare the series of one curve X(t) (math.md section 2): R or rbar."""
    where = "GS components x, y, z" if components == "gs" else "Frenet (T, N, B) components"
    symbol = "R" if body == "mothership" else "rbar"
    seen = "" if body == "mothership" else ": velocity seen in the rotating frame"
    finite: MaskName = "mothership.finite" if body == "mothership" else "mav_relative.finite"
    moving: MaskName = "mothership.moving" if body == "mothership" else "mav_relative.moving"
    curved: MaskName = "mothership.curved" if body == "mothership" else "mav_relative.curved"
    if body == "mothership":
        kinematics = (
            f"{symbol}, {where} (length).",
            f"{symbol}', GS components (length/time).",
            f"{symbol}'', GS components (length/time^2).",
        )
    else:
        kinematics = (
            f"{symbol}, {where} (length).",
            f"{symbol}', Frenet components (length/time){seen}.",
            f"{symbol}'', Frenet components (length/time^2), seen in the rotating frame.",
        )
    tangent, normal, binormal = frame_meanings
    return [
        SeriesSpec((body, "position"), components, "L", finite, kinematics[0]),
        SeriesSpec((body, "velocity"), components, "L/T", finite, kinematics[1]),
        SeriesSpec((body, "acceleration"), components, "L/T^2", finite, kinematics[2]),
        SeriesSpec((body, "speed"), "scalar", "L/T", finite, "|X'| (length/time)."),
        SeriesSpec(
            (body, "tangential_acceleration"),
            "scalar",
            "L/T^2",
            moving,
            "a_T = (X' . X'')/|X'| (length/time^2); null where the speed is zero.",
        ),
        SeriesSpec(
            (body, "normal_acceleration"),
            "scalar",
            "L/T^2",
            moving,
            "a_N = |X' x X''|/|X'| = kappa s^2 (length/time^2); null at zero speed.",
        ),
        SeriesSpec(
            (body, "curvature"),
            "scalar",
            "1/L",
            moving,
            "kappa = |X' x X''|/|X'|^3 (1/length); null where the frame is undefined.",
        ),
        SeriesSpec(
            (body, "torsion"),
            "scalar",
            "1/L",
            curved,
            "tau = (X' x X'') . X'''/|X' x X''|^2 (1/length); null where the frame is undefined.",
        ),
        SeriesSpec((body, "frame", "tangent"), components, "1", moving, tangent),
        SeriesSpec((body, "frame", "normal"), components, "1", curved, normal),
        SeriesSpec((body, "frame", "binormal"), components, "1", curved, binormal),
    ]


def _two_way(
    subpath: str,
    components: Components,
    unit: str,
    masks: tuple[MaskName, MaskName],
    approach: tuple[str, str],
) -> list[SeriesSpec]:
    """Declare one MAV quantity computed both ways (transport theorem, direct)."""
    return [
        SeriesSpec(("mav", subpath, "transport"), components, unit, masks[0], approach[0]),
        SeriesSpec(("mav", subpath, "direct"), components, unit, masks[1], approach[1]),
    ]


_VECTOR_WAYS = (
    "From the transport theorem with the Darboux omega and alpha (GS).",
    "From differentiating r(t) = R + Q rbar directly (GS).",
)
_SCALAR_WAYS = (
    "From the transport-theorem v and a.",
    "From the directly differentiated v and a.",
)
_DEFINED: tuple[MaskName, MaskName] = ("mav.defined", "mav.defined")
_MOVING: tuple[MaskName, MaskName] = ("mav.moving_transport", "mav.moving_direct")
_SINGULAR = "null where sin(theta) = 0."

CATALOGUE: Final[tuple[SeriesSpec, ...]] = (
    *_curve(
        "mothership",
        "gs",
        (
            "T = R'/|R'|, GS components; null where undefined.",
            "N = B x T, GS components; null where undefined.",
            "B = (R' x R'')/|R' x R''|, GS components; null where undefined.",
        ),
    ),
    *_curve(
        "mav_relative",
        "frenet",
        (
            "Unit tangent of rbar, Frenet (T, N, B) components.",
            "Unit normal of rbar, Frenet (T, N, B) components.",
            "Unit binormal of rbar, Frenet (T, N, B) components.",
        ),
    ),
    SeriesSpec(
        ("mav", "position"), "gs", "L", "mav.defined", "r = R + Q rbar, GS components (length)."
    ),
    SeriesSpec(
        ("mav", "relative_position"),
        "gs",
        "L",
        "mav.defined",
        "rho = Q rbar, the MAV relative to the mothership, GS components (length).",
    ),
    *_two_way("velocity", "gs", "L/T", _DEFINED, _VECTOR_WAYS),
    *_two_way("acceleration", "gs", "L/T^2", _DEFINED, _VECTOR_WAYS),
    *_two_way("speed", "scalar", "L/T", _DEFINED, _SCALAR_WAYS),
    *_two_way("tangential_acceleration", "scalar", "L/T^2", _MOVING, _SCALAR_WAYS),
    *_two_way("normal_acceleration", "scalar", "L/T^2", _MOVING, _SCALAR_WAYS),
    SeriesSpec(
        ("frame_motion", "rotation"),
        "rotation_g",
        "1",
        "frame.defined",
        "G = Q^T per sample, 3x3, rows T, N, B: row i is the frame's i-th unit "
        "vector in GS components x, y, z. G maps GS components to Frenet ones. "
        "(With the request's frame: rows e1, e2, e3 of that frame.)",
    ),
    SeriesSpec(
        ("frame_motion", "angular_velocity", "darboux"),
        "gs",
        "rad/T",
        "frame.defined",
        "omega = s tau T + s kappa B, GS components. (With the request's frame: "
        "that frame's omega, closed form, integrated or from its spline.)",
    ),
    SeriesSpec(
        ("frame_motion", "angular_velocity", "euler"),
        "gs",
        "rad/T",
        "euler.regular",
        "Q omega_F with omega_F from the 3-1-3 Euler angle rates, GS components; "
        "null where the Euler angles are singular (B parallel to k).",
    ),
    SeriesSpec(
        ("frame_motion", "angular_velocity_frenet"),
        "frenet",
        "rad/T",
        "frame.defined",
        "omega_F = (s tau, 0, s kappa), Frenet (T, N, B) components (rad/time). "
        "(With the request's frame: omega in e1, e2, e3 components.)",
    ),
    SeriesSpec(
        ("frame_motion", "angular_acceleration"),
        "gs",
        "rad/T^2",
        "frame.defined",
        "alpha = (s tau)' T + (s kappa)' B, GS components (rad/time^2). "
        "(With the request's frame: that frame's alpha.)",
    ),
    SeriesSpec(
        ("frame_motion", "euler_angles", "phi"),
        "scalar",
        "rad",
        "euler.regular",
        f"atan2(G31, -G32), rad; {_SINGULAR}",
    ),
    SeriesSpec(
        ("frame_motion", "euler_angles", "theta"),
        "scalar",
        "rad",
        "frame.defined",
        "atan2(hypot(G31, G32), G33) = arccos(G33), rad, in [0, pi].",
    ),
    SeriesSpec(
        ("frame_motion", "euler_angles", "psi"),
        "scalar",
        "rad",
        "euler.regular",
        f"atan2(G13, G23), rad; {_SINGULAR}",
    ),
    SeriesSpec(
        ("frame_motion", "euler_rates", "phi"),
        "scalar",
        "rad/T",
        "euler.regular",
        f"phi', rad/time; {_SINGULAR}",
    ),
    SeriesSpec(
        ("frame_motion", "euler_rates", "theta"),
        "scalar",
        "rad/T",
        "euler.regular",
        f"theta', rad/time; {_SINGULAR}",
    ),
    SeriesSpec(
        ("frame_motion", "euler_rates", "psi"),
        "scalar",
        "rad/T",
        "euler.regular",
        f"psi', rad/time; {_SINGULAR}",
    ),
    SeriesSpec(
        ("frame_motion", "euler_body_rates"),
        "frenet",
        "rad/T",
        "euler.regular",
        "omega_F from the Euler rates: (phi' sin(theta) sin(psi) + theta' cos(psi), "
        "phi' sin(theta) cos(psi) - theta' sin(psi), phi' cos(theta) + psi'), Frenet "
        "(T, N, B) components (rad/time); equals angular_velocity_frenet. Null where "
        "the Euler angles are singular.",
    ),
)
"""Every per-sample series, in response order."""

BY_NAME: Final[dict[str, SeriesSpec]] = {spec.name: spec for spec in CATALOGUE}
"""The catalogue by series name."""

SERIES_GROUPS: Final[tuple[str, ...]] = tuple(dict.fromkeys(spec.group for spec in CATALOGUE))
"""The groups of series, in response order: mothership, mav_relative, mav, frame_motion."""

GROUPS: Final[dict[tuple[str, ...], str]] = {
    ("mothership",): "R(t), the mothership seen from the ground station (X = R below): GS "
    "components.",
    ("mothership", "frame"): "The mothership's Frenet frame per sample, unit vectors in GS "
    "components.",
    ("mav_relative",): "rbar(t), the MAV as a curve in the mothership's frame (X = rbar "
    "below).\n\nComponents along the mothership's T, N, B; the derivatives are those of\nthe "
    "components, i.e. as seen by an observer rotating with the frame.",
    ("mav_relative", "frame"): "Frenet frame of rbar as a curve, in components along the "
    "mothership's T, N, B.",
    ("mav",): "The MAV seen from the ground station: every vector in GS components.",
    ("mav", "velocity"): "v (length/time). transport: R' + Q rbar' + omega x rho; direct: dr/dt.",
    ("mav", "acceleration"): "a (length/time^2). transport: R'' + Q rbar'' + alpha x rho + "
    "2 omega x (Q rbar') + omega x (omega x rho); direct: d^2r/dt^2.",
    ("mav", "speed"): "|v| (length/time).",
    ("mav", "tangential_acceleration"): "(v . a)/|v| (length/time^2); null where the MAV is "
    "at rest.",
    ("mav", "normal_acceleration"): "|v x a|/|v| (length/time^2); null where the MAV is at rest.",
    ("frame_motion",): "How the mothership's frame turns (Frenet, or the request's `frame`).",
    ("frame_motion", "angular_velocity"): "The frame's angular velocity two ways, GS "
    "components (rad/time).",
    ("frame_motion", "euler_angles"): "3-1-3 (z-x-z) angles of G = R3(psi) R1(theta) R3(phi), rad.",
    ("frame_motion", "euler_rates"): "Time derivatives of the 3-1-3 angles, exact (from G'), "
    "rad/time.",
}
"""The meaning of every group and subgroup of series (a path prefix)."""


def mask_names() -> tuple[MaskName, ...]:
    """Return every mask name, in :data:`MASKS` order."""
    names: tuple[MaskName, ...] = get_args(MaskName)
    return names
