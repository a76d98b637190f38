"""The series models, generated from the catalogue (:mod:`unsteady_frames.core.catalogue`).

Each series is a field with the series' meaning as its description, each
group and subgroup a model named in :data:`_MODEL_NAMES`.  The routes never
build these: :mod:`unsteady_frames.service.outputs.to_json` writes the JSON straight from
numpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypeAlias

from pydantic import BaseModel, Field, create_model

from unsteady_frames.core.catalogue import CATALOGUE, GROUPS, SERIES_GROUPS, SeriesSpec
from unsteady_frames.service.schemas.json_types import Matrix, ResponseModel, Scalars, Vectors

_TWO_WAY_DOCS = {
    "TwoWayVectors": (
        "One vector computed both ways, GS components; the two must agree to rounding."
    ),
    "TwoWayScalars": "One scalar from each approach's v and a.",
}
"""Models shared by several subgroups of the same layout (their meaning is the field's)."""

_MODEL_NAMES: dict[tuple[str, ...], str] = {
    ("mothership",): "MothershipKinematics",
    ("mothership", "frame"): "MothershipFrame",
    ("mav_relative",): "RelativeKinematics",
    ("mav_relative", "frame"): "RelativeFrame",
    ("mav",): "MavKinematics",
    ("frame_motion",): "FrameMotion",
    ("frame_motion", "angular_velocity"): "AngularVelocity",
    ("frame_motion", "euler_angles"): "EulerAngles",
    ("frame_motion", "euler_rates"): "EulerRates",
}
"""The OpenAPI schema name of each group and subgroup of :data:`core.catalogue.GROUPS`."""

_SERIES_TYPES: dict[str, Any] = {
    "gs": Vectors,
    "frenet": Vectors,
    "rotation_g": list[Matrix | None],
    "scalar": Scalars,
}
"""The JSON type of a series by the frame of its components (null: undefined there)."""


def _children(prefix: tuple[str, ...]) -> list[tuple[str, SeriesSpec | tuple[str, ...]]]:
    """Return the direct children of ``prefix``: a series or a subgroup path.

    Scalar series come first, then the others in catalogue (response) order:
    the order the documentation has always listed a curve's fields in.
    """
    children: dict[str, SeriesSpec | tuple[str, ...]] = {}
    for spec in CATALOGUE:
        if spec.path[: len(prefix)] != prefix:
            continue
        key = spec.path[len(prefix)]
        children.setdefault(
            key, spec if len(spec.path) == len(prefix) + 1 else spec.path[: len(prefix) + 1]
        )
    items = list(children.items())
    return sorted(items, key=lambda item: not _is_scalar(item[1]))  # a stable sort


def _is_scalar(child: SeriesSpec | tuple[str, ...]) -> bool:
    return isinstance(child, SeriesSpec) and child.components == "scalar"


def _model(prefix: tuple[str, ...]) -> type[BaseModel]:
    """Build the response model of one group or subgroup from the catalogue."""
    fields: dict[str, Any] = {}
    for key, child in _children(prefix):
        if isinstance(child, SeriesSpec):
            fields[key] = (_SERIES_TYPES[child.components], Field(description=child.meaning))
        elif child in _MODEL_NAMES:
            fields[key] = (_MODELS[child], ...)
        else:  # a two-way subgroup: a shared model, the subgroup's meaning on the field
            leaf = next(spec for spec in CATALOGUE if spec.path[:-1] == child)
            shared = "TwoWayScalars" if leaf.components == "scalar" else "TwoWayVectors"
            fields[key] = (_shared(shared, child), Field(description=GROUPS[child]))
    return create_model(
        _MODEL_NAMES[prefix],
        __base__=ResponseModel,
        __doc__=GROUPS[prefix],
        __module__=__name__,
        **fields,
    )


def _shared(name: str, example: tuple[str, ...]) -> type[BaseModel]:
    """Return the shared two-way model ``name``, built from the first subgroup that uses it."""
    if name not in _MODELS_BY_NAME:
        fields: dict[str, Any] = {
            spec.path[-1]: (_SERIES_TYPES[spec.components], Field(description=spec.meaning))
            for spec in CATALOGUE
            if spec.path[:-1] == example
        }
        _MODELS_BY_NAME[name] = create_model(
            name, __base__=ResponseModel, __doc__=_TWO_WAY_DOCS[name], __module__=__name__, **fields
        )
    return _MODELS_BY_NAME[name]


_MODELS: dict[tuple[str, ...], type[BaseModel]] = {}
_MODELS_BY_NAME: dict[str, type[BaseModel]] = {}
for _prefix in sorted(_MODEL_NAMES, key=len, reverse=True):  # subgroups before their groups
    _MODELS[_prefix] = _model(_prefix)

SERIES_MODELS: dict[str, type[BaseModel]] = {group: _MODELS[(group,)] for group in SERIES_GROUPS}
"""The response model of each series group, generated from :data:`core.catalogue.CATALOGUE`."""

if TYPE_CHECKING:  # to a type checker the generated models are plain response models
    MothershipKinematics: TypeAlias = ResponseModel
    RelativeKinematics: TypeAlias = ResponseModel
    MavKinematics: TypeAlias = ResponseModel
    FrameMotion: TypeAlias = ResponseModel
else:
    MothershipKinematics = SERIES_MODELS["mothership"]
    RelativeKinematics = SERIES_MODELS["mav_relative"]
    MavKinematics = SERIES_MODELS["mav"]
    FrameMotion = SERIES_MODELS["frame_motion"]
