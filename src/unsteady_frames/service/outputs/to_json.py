"""The JSON encoding of an :class:`~core.result.AnalysisResult`, straight from numpy.

No pydantic model is built for a response: the series go to orjson as numpy
arrays (``OPT_SERIALIZE_NUMPY``), and only a series with masked samples is
turned into a list, with ``None`` (JSON ``null``) at the undefined samples.
An undefined vector or matrix is ``null`` as a whole.  The layout is the
catalogue (:data:`unsteady_frames.core.catalogue.CATALOGUE`), shared with the CSV and Arrow
encoders; :mod:`unsteady_frames.service.schemas.responses` documents it for the OpenAPI document.

Non-finite numbers never reach the encoder: the core records a non-finite
value in a defined sample (:attr:`unsteady_frames.core.series_store.SeriesStore.non_finite`), which
answers 422 ``non-finite-result`` here (the expressions overflow), and a
non-finite consistency statistic (``max_rel`` against a zero reference) is
written as ``null`` (:func:`unsteady_frames.core.plain.to_plain`).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Iterator, Mapping
from typing import Any, NamedTuple

import numpy as np
import orjson
from starlette.responses import JSONResponse

from unsteady_frames.core.catalogue import CATALOGUE, SERIES_GROUPS, SeriesSpec
from unsteady_frames.core.consistency_report import ConsistencyReport
from unsteady_frames.core.fitting.trajectory import FittedTrajectory
from unsteady_frames.core.plain import to_plain
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.trajectory import FloatArray
from unsteady_frames.service.errors.catalogue import NON_FINITE_RESULT
from unsteady_frames.service.errors.problem import ApiProblem, FieldError

SERIES: tuple[SeriesSpec, ...] = CATALOGUE
"""Every per-sample series, in response order (:data:`unsteady_frames.core.catalogue.CATALOGUE`)."""


class JSONBytesResponse(JSONResponse):
    """A response whose body is already JSON bytes (orjson).

    A :class:`JSONResponse` so that FastAPI documents the route's model as
    its schema (a plain ``Response`` adds ``"type": "string"`` beside it).
    """

    media_type = "application/json"

    def render(self, content: Any) -> bytes:
        """Return ``content`` as JSON bytes (bytes are already JSON)."""
        if isinstance(content, bytes):
            return content
        return orjson.dumps(content)


ON_REQUEST = frozenset({"uncertainty"})
"""Groups only ``include`` asks for: left out, the answer has every group but these."""


def selected(include: Collection[str] | None) -> Callable[[str], bool]:
    """Whether a group is wanted (``time`` always is; ``uncertainty`` only when named)."""
    if include is None:
        return lambda group: group not in ON_REQUEST
    wanted = set(include) | {"time"}
    return lambda group: group in wanted


def uncertainty_groups(include: Collection[str] | None) -> set[str]:
    """Return the series groups the ``uncertainty`` group mirrors: those returned, or all."""
    groups = set(SERIES_GROUPS)
    named = groups & set(include or ())
    return named or groups


def series_data(series: SeriesSpec, result: AnalysisResult) -> tuple[FloatArray, Any]:
    """Return the series' float64 data and its undefined samples (``None`` when none is).

    Raises
    ------
    ApiProblem
        422 ``non-finite-result`` when the core found a defined sample not finite.
    """
    found = result.series.non_finite.get(series.name)
    if found is not None:
        time = result.time
        message = (
            f"Not finite at t={time[found.first]:.17g} (sample {found.first}, "
            f"{found.count} samples in all): the trajectories overflow or divide by zero there."
        )
        raise ApiProblem(
            NON_FINITE_RESULT, f"{series.name}: {message}", [FieldError(series.name, message)]
        )
    return result.series.data(series.name), result.series.valid_rows(series.name)


def _json_series(series: SeriesSpec, result: AnalysisResult) -> Any:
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


def _series_pieces(series: SeriesSpec, result: AnalysisResult) -> Iterator[bytes]:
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


def consistency_json(report: ConsistencyReport) -> dict[str, Any]:
    """Return the consistency report as plain JSON values (:func:`core.plain.to_plain`)."""
    plain: dict[str, Any] = to_plain(report)
    return plain


def fit_json(
    fits: Mapping[str, FittedTrajectory], logs: Mapping[str, Mapping[str, Any]] | None = None
) -> dict[str, Any]:
    """Return the fit report of each fitted body as plain JSON values (core.plain).

    ``logs`` (a run's ``logs``) adds ``log``, the flight log a body was read from, to its report.
    """
    document = {name: to_plain(fitted.report) for name, fitted in fits.items()}
    for name, log in (logs or {}).items():
        if name in document:
            document[name] = {**document[name], "log": dict(log)}
    return document


def _attitude_log(consistency: dict[str, Any], logs: Mapping[str, Any] | None) -> None:
    """Add the attitude's flight log (a run's ``logs["attitude"]``) to its consistency report."""
    frame = consistency.get("frame")
    attitude = frame.get("attitude") if isinstance(frame, dict) else None
    if logs and "attitude" in logs and isinstance(attitude, dict):
        attitude["log"] = dict(logs["attitude"])


class _Deferred(NamedTuple):
    """A series of ``result`` to encode when the streamed answer reaches it."""

    series: SeriesSpec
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
        _attitude_log(document["consistency"], getattr(result, "logs", None))
    if fits and wanted("fit"):
        document["fit"] = fit_json(fits, getattr(result, "logs", None))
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
    """Return the response as nested dicts of numpy arrays, lists and plain values.

    ``fits`` (the bodies given as samples) adds the ``fit`` group; it is
    left out when there are none.  ``uncertainty`` (the 1-sigma of every
    series, :func:`unsteady_frames.core.uncertainty.propagate`) adds the ``uncertainty``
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
    """Yield the bytes of :func:`analysis_json` in pieces, one series at a time.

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
    """Return the response body, ``application/json``."""
    document = analysis_document(result, include, fits, uncertainty)
    return orjson.dumps(document, option=orjson.OPT_SERIALIZE_NUMPY)
