"""The JSON encoding of an :class:`~core.result.AnalysisResult`, straight from numpy.

No pydantic model is built for a response: the series go to orjson as numpy
arrays (``OPT_SERIALIZE_NUMPY``), and only a series with masked samples is
turned into a list, with ``None`` (JSON ``null``) at the masked samples.  A
masked vector or matrix is ``null`` as a whole.  The layout is the catalogue
:data:`SERIES`, shared with the CSV encoder; :mod:`service.responses`
documents it for the OpenAPI document.

Non-finite numbers never reach the encoder: a non-finite value in a defined
sample answers 422 ``non-finite-result`` (the expressions overflow), and a
non-finite consistency statistic (``max_rel`` against a zero reference) is
written as ``null``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Iterator, Mapping
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import orjson
from starlette.responses import JSONResponse

from core.fitting.trajectory import FittedTrajectory
from core.result import (
    AnalysisResult,
    BodyDerivatives,
    Comparison,
    ConsistencyReport,
    DerivativeChecks,
    Identities,
)
from core.trajectory import FloatArray
from service.problems import NON_FINITE_RESULT, ApiProblem, FieldError

GS = ("x", "y", "z")
"""Component labels of a vector in ground-station components."""
FRENET = ("T", "N", "B")
"""Component labels of a vector in components along the mothership's T, N, B."""
ROTATION = tuple(f"{row}.{col}" for row in FRENET for col in GS)
"""Labels of G's entries, row by row: row T holds T's GS components."""
SCALAR: tuple[str, ...] = ()


@dataclass(frozen=True)
class Series:
    """One per-sample series of the response: where it goes and how to get it."""

    path: tuple[str, ...]
    get: Callable[[AnalysisResult], Any]
    components: tuple[str, ...]

    @property
    def name(self) -> str:
        return ".".join(self.path)


class JSONBytesResponse(JSONResponse):
    """A response whose body is already JSON bytes (orjson).

    A :class:`JSONResponse` so that FastAPI documents the route's model as
    its schema (a plain ``Response`` adds ``"type": "string"`` beside it).
    """

    media_type = "application/json"

    def render(self, content: Any) -> bytes:
        if isinstance(content, bytes):
            return content
        return orjson.dumps(content)


def _curve(group: str, attribute: str, labels: tuple[str, ...]) -> list[Series]:
    def part(name: str) -> Callable[[AnalysisResult], Any]:
        return lambda result: getattr(getattr(result, attribute), name)

    vectors = [
        Series((group, n), part(n), labels) for n in ("position", "velocity", "acceleration")
    ]
    scalars = [
        Series((group, n), part(n), SCALAR)
        for n in ("speed", "tangential_acceleration", "normal_acceleration", "curvature", "torsion")
    ]
    frame = [
        Series((group, "frame", n), part(n), labels) for n in ("tangent", "normal", "binormal")
    ]
    return vectors + scalars + frame


SERIES: tuple[Series, ...] = (
    *_curve("mothership", "mothership", GS),
    *_curve("mav_relative", "mav_relative", FRENET),
    Series(("mav", "position"), lambda r: r.mav.position_gs, GS),
    Series(("mav", "relative_position"), lambda r: r.mav.relative_position_gs, GS),
    Series(("mav", "velocity", "transport"), lambda r: r.mav.velocity_transport_gs, GS),
    Series(("mav", "velocity", "direct"), lambda r: r.mav.velocity_direct_gs, GS),
    Series(("mav", "acceleration", "transport"), lambda r: r.mav.acceleration_transport_gs, GS),
    Series(("mav", "acceleration", "direct"), lambda r: r.mav.acceleration_direct_gs, GS),
    Series(("mav", "speed", "transport"), lambda r: r.mav.intrinsic_transport.speed, SCALAR),
    Series(("mav", "speed", "direct"), lambda r: r.mav.intrinsic_direct.speed, SCALAR),
    Series(
        ("mav", "tangential_acceleration", "transport"),
        lambda r: r.mav.intrinsic_transport.tangential_acceleration,
        SCALAR,
    ),
    Series(
        ("mav", "tangential_acceleration", "direct"),
        lambda r: r.mav.intrinsic_direct.tangential_acceleration,
        SCALAR,
    ),
    Series(
        ("mav", "normal_acceleration", "transport"),
        lambda r: r.mav.intrinsic_transport.normal_acceleration,
        SCALAR,
    ),
    Series(
        ("mav", "normal_acceleration", "direct"),
        lambda r: r.mav.intrinsic_direct.normal_acceleration,
        SCALAR,
    ),
    Series(("frame_motion", "rotation"), lambda r: r.frame_motion.rotation_g, ROTATION),
    Series(
        ("frame_motion", "angular_velocity", "darboux"),
        lambda r: r.frame_motion.angular_velocity_darboux_gs,
        GS,
    ),
    Series(
        ("frame_motion", "angular_velocity", "euler"),
        lambda r: r.frame_motion.angular_velocity_euler_gs,
        GS,
    ),
    Series(
        ("frame_motion", "angular_velocity_frenet"),
        lambda r: r.frame_motion.angular_velocity_frenet,
        FRENET,
    ),
    Series(
        ("frame_motion", "angular_acceleration"),
        lambda r: r.frame_motion.angular_acceleration_gs,
        GS,
    ),
    Series(("frame_motion", "euler_angles", "phi"), lambda r: r.frame_motion.euler_phi, SCALAR),
    Series(("frame_motion", "euler_angles", "theta"), lambda r: r.frame_motion.euler_theta, SCALAR),
    Series(("frame_motion", "euler_angles", "psi"), lambda r: r.frame_motion.euler_psi, SCALAR),
    Series(("frame_motion", "euler_rates", "phi"), lambda r: r.frame_motion.euler_phi_rate, SCALAR),
    Series(
        ("frame_motion", "euler_rates", "theta"),
        lambda r: r.frame_motion.euler_theta_rate,
        SCALAR,
    ),
    Series(("frame_motion", "euler_rates", "psi"), lambda r: r.frame_motion.euler_psi_rate, SCALAR),
    Series(
        ("frame_motion", "euler_body_rates"),
        lambda r: r.frame_motion.angular_velocity_euler_frenet,
        FRENET,
    ),
)
"""Every per-sample series, in response order; ``path[0]`` is its group."""


ON_REQUEST = frozenset({"uncertainty"})
"""Groups only ``include`` asks for: left out, the answer has every group but these."""


def selected(include: Collection[str] | None) -> Callable[[str], bool]:
    """Whether a group is wanted (``time`` always is; ``uncertainty`` only when named)."""
    if include is None:
        return lambda group: group not in ON_REQUEST
    wanted = set(include) | {"time"}
    return lambda group: group in wanted


def uncertainty_groups(include: Collection[str] | None) -> set[str]:
    """The series groups the ``uncertainty`` group mirrors: those returned, or all of them."""
    groups = {series.path[0] for series in SERIES}
    named = groups & set(include or ())
    return named or groups


def series_data(series: Series, result: AnalysisResult) -> tuple[FloatArray, Any]:
    """The series' float64 data and its per-sample mask (``None`` when nothing is masked).

    Raises
    ------
    ApiProblem
        422 ``non-finite-result`` when a defined sample is not finite.
    """
    value = series.get(result)
    data = np.ascontiguousarray(np.ma.getdata(value), dtype=np.float64)
    mask = np.ma.getmask(value)
    rows = None
    if mask is not np.ma.nomask and mask.any():
        rows = mask.reshape(mask.shape[0], -1).any(axis=1)
    defined = data if rows is None else data[~rows]
    if not np.isfinite(defined).all():
        _non_finite(series, data, rows, result.time)
    return data, rows


def _non_finite(series: Series, data: FloatArray, rows: Any, time: FloatArray) -> None:
    bad = ~np.isfinite(data.reshape(data.shape[0], -1)).all(axis=1)
    if rows is not None:
        bad &= ~rows
    first = int(np.flatnonzero(bad)[0])
    message = (
        f"Not finite at t={time[first]:.17g} (sample {first}, {int(bad.sum())} samples in all): "
        "the trajectories overflow or divide by zero there."
    )
    raise ApiProblem(
        NON_FINITE_RESULT, f"{series.name}: {message}", [FieldError(series.name, message)]
    )


def _json_series(series: Series, result: AnalysisResult) -> Any:
    data, rows = series_data(series, result)
    if rows is None:
        return data
    out: list[Any] = data.tolist()
    for index in np.flatnonzero(rows).tolist():
        out[index] = None
    return out


STREAM_BLOCK_ROWS = 8_192
"""Rows of a series encoded at a time when streaming (orjson's buffer for a whole
(10^5, 3, 3) series peaks at 80 MB; a series with undefined samples also goes
through Python lists, about 40 bytes a number)."""


def _series_pieces(series: Series, result: AnalysisResult) -> Iterator[bytes]:
    """One series' JSON, a block of rows at a time (the same bytes as at once)."""
    data, rows = series_data(series, result)
    yield b"["
    for start in range(0, data.shape[0], STREAM_BLOCK_ROWS):
        stop = start + STREAM_BLOCK_ROWS
        block: Any = data[start:stop]
        if rows is not None:
            block = block.tolist()
            for index in np.flatnonzero(rows[start:stop]).tolist():
                block[index] = None
        yield (b"," if start else b"") + orjson.dumps(block, option=orjson.OPT_SERIALIZE_NUMPY)[
            1:-1
        ]
    yield b"]"


def _number(value: float | None) -> float | None:
    return value if value is not None and math.isfinite(value) else None


def _comparison(comparison: Comparison | None) -> dict[str, Any] | None:
    if comparison is None:
        return None
    return {
        "max_abs": _number(comparison.max_abs),
        "max_rel": _number(comparison.max_rel),
        "rms": _number(comparison.rms),
        "at_time": _number(comparison.at_time),
        "tolerance": _number(comparison.tolerance),
        "passed": comparison.passed,
        "samples": comparison.samples,
    }


def _body_derivatives(body: BodyDerivatives) -> dict[str, Any]:
    return {
        "method": body.method,
        "orders": [
            {"order": k, **(_comparison(c) or {})} for k, c in enumerate(body.orders, start=1)
        ],
    }


def _derivatives(checks: DerivativeChecks) -> dict[str, Any]:
    return {
        "mothership": _body_derivatives(checks.mothership),
        "mav_relative": _body_derivatives(checks.mav_relative),
        "mav_velocity": _comparison(checks.mav_velocity),
        "mav_acceleration": _comparison(checks.mav_acceleration),
    }


def _identities(identities: Identities) -> dict[str, Any]:
    def group(comparisons: Mapping[str, Comparison]) -> dict[str, Any]:
        return {name: _comparison(c) for name, c in comparisons.items()}

    return {
        "frenet_serret": group(identities.frenet_serret),
        "speed": group(identities.speed),
        "acceleration_components": group(identities.acceleration_components),
        "relative_position": _comparison(identities.relative_position),
        "euler_rotation": _comparison(identities.euler_rotation),
        "euler_body_rates": _comparison(identities.euler_body_rates),
    }


def consistency_json(report: ConsistencyReport) -> dict[str, Any]:
    """The consistency report as plain JSON values."""
    ortho = report.orthonormality
    return {
        "velocity": _comparison(report.velocity),
        "acceleration": _comparison(report.acceleration),
        "angular_velocity": _comparison(report.angular_velocity),
        "position": _comparison(report.position),
        "derivatives": _derivatives(report.derivatives),
        "identities": _identities(report.identities),
        "orthonormality": {
            "max_deviation": _number(ortho.max_deviation),
            "det_min": _number(ortho.det_min),
            "det_max": _number(ortho.det_max),
            "tolerance": _number(ortho.tolerance),
            "passed": ortho.passed,
        },
        "tolerance": _number(report.tolerance),
        "consistent": report.consistent,
        "degenerate": [
            {
                "start": _number(interval.start),
                "stop": _number(interval.stop),
                "reason": interval.reason,
                "body": interval.body,
                "samples": interval.samples,
            }
            for interval in report.degenerate
        ],
        "warnings": list(report.warnings),
    }


def fit_json(fits: Mapping[str, FittedTrajectory]) -> dict[str, Any]:
    """The fit report of each fitted body: ``{"mav": FitReport.to_dict(), ...}``."""
    return {name: fitted.report.to_dict() for name, fitted in fits.items()}


class _Deferred(NamedTuple):
    """A series of ``result`` to encode when the streamed answer reaches it."""

    series: Series
    result: AnalysisResult


def _series_groups(
    document: dict[str, Any],
    result: AnalysisResult,
    wanted: Callable[[str], bool],
    defer: bool = False,
) -> None:
    for series in SERIES:
        if not wanted(series.path[0]):
            continue
        node = document
        for key in series.path[:-1]:
            node = node.setdefault(key, {})
        node[series.path[-1]] = _Deferred(series, result) if defer else _json_series(series, result)


def _document(
    result: AnalysisResult,
    include: Collection[str] | None,
    fits: Mapping[str, FittedTrajectory] | None,
    uncertainty: AnalysisResult | None,
    defer: bool,
) -> dict[str, Any]:
    wanted = selected(include)
    document: dict[str, Any] = {"time": np.ascontiguousarray(result.time, dtype=np.float64)}
    _series_groups(document, result, wanted, defer)
    if wanted("consistency"):
        document["consistency"] = consistency_json(result.consistency)
    if fits and wanted("fit"):
        document["fit"] = fit_json(fits)
    if uncertainty is not None and wanted("uncertainty"):
        mirrored = uncertainty_groups(include)
        bands: dict[str, Any] = {}
        _series_groups(bands, uncertainty, lambda group: group in mirrored, defer)
        document["uncertainty"] = bands
    return document


def analysis_document(
    result: AnalysisResult,
    include: Collection[str] | None = None,
    fits: Mapping[str, FittedTrajectory] | None = None,
    uncertainty: AnalysisResult | None = None,
) -> dict[str, Any]:
    """The response as nested dicts of numpy arrays, lists and plain values.

    ``fits`` (the bodies given as samples) adds the ``fit`` group; it is
    left out when there are none.  ``uncertainty`` (the 1-sigma of every
    series, :func:`core.uncertainty.propagate`) adds the ``uncertainty``
    group when ``include`` names it, with the paths of the series groups
    returned (:func:`uncertainty_groups`).
    """
    return _document(result, include, fits, uncertainty, defer=False)


def iter_analysis_json(
    result: AnalysisResult,
    include: Collection[str] | None = None,
    fits: Mapping[str, FittedTrajectory] | None = None,
    uncertainty: AnalysisResult | None = None,
) -> Iterator[bytes]:
    """The bytes of :func:`analysis_json` in pieces, one series at a time.

    Joined, the pieces equal ``analysis_json(result, include, fits, uncertainty)``;
    only a block of one series is encoded at a time, so a long grid is written
    to a file without holding its whole answer (about 2 kB a sample) in memory.
    """
    return _pieces(_document(result, include, fits, uncertainty, defer=True))


def _pieces(node: Any) -> Iterator[bytes]:
    # A module-level generator, not a closure: a recursive closure is a reference
    # cycle that would keep the result (100 MB at 10^5 samples) until the cyclic GC runs.
    if isinstance(node, _Deferred):
        yield from _series_pieces(node.series, node.result)
    elif isinstance(node, dict):
        yield b"{"
        for index, (key, value) in enumerate(node.items()):
            yield (b"," if index else b"") + orjson.dumps(key) + b":"
            yield from _pieces(value)
        yield b"}"
    else:
        yield orjson.dumps(node, option=orjson.OPT_SERIALIZE_NUMPY)


def analysis_json(
    result: AnalysisResult,
    include: Collection[str] | None = None,
    fits: Mapping[str, FittedTrajectory] | None = None,
    uncertainty: AnalysisResult | None = None,
) -> bytes:
    """The response body, ``application/json``."""
    document = analysis_document(result, include, fits, uncertainty)
    return orjson.dumps(document, option=orjson.OPT_SERIALIZE_NUMPY)
