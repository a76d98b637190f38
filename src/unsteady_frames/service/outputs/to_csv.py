"""The ``text/csv`` encoding: one row per sample, one column per scalar.

Columns are ``time`` and then every series of :data:`unsteady_frames.core.catalogue.CATALOGUE`
in the wanted groups, one per component, named by the JSON path and the
component: ``mav.velocity.direct.x`` (GS components x, y, z),
``mav_relative.position.T`` (components along the mothership's T, N, B),
``frame_motion.rotation.T.x`` (G's row T, column x).  An undefined value is an
empty cell.  The consistency report is not a series and is JSON-only.
"""

from __future__ import annotations

from collections.abc import Collection, Iterator

import numpy as np
import orjson

from unsteady_frames.core.catalogue import SeriesSpec
from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.core.trajectory import FloatArray
from unsteady_frames.service.outputs.to_json import SERIES, selected, series_data

CSV_CONTENT_TYPE = "text/csv; charset=utf-8; header=present"


def column_names(series: SeriesSpec) -> list[str]:
    """Return the CSV columns of one series: its name, dotted with each component label."""
    if not series.labels:
        return [series.name]
    return [f"{series.name}.{label}" for label in series.labels]


def table_blocks(
    result: AnalysisResult, include: Collection[str] | None = None
) -> tuple[list[str], list[FloatArray]]:
    """Return the column names and the column blocks, each (samples, k) float64.

    NaN where undefined.  Shared by the CSV and the Arrow encodings, so that both
    have the same columns.
    """
    wanted = selected(include)
    count = result.time.shape[0]
    names = ["time"]
    blocks: list[FloatArray] = [np.asarray(result.time, dtype=np.float64).reshape(count, 1)]
    for series in SERIES:
        if not wanted(series.path[0]):
            continue
        data, rows = series_data(series, result)
        block = data.reshape(count, -1)
        if rows is not None:
            block = block.copy()
            block[rows] = np.nan  # undefined: an empty CSV cell, an Arrow null
        names.extend(column_names(series))
        blocks.append(block)
    return names, blocks


def analysis_table(
    result: AnalysisResult, include: Collection[str] | None = None
) -> tuple[list[str], FloatArray]:
    """Column names and the (samples, columns) float64 table; NaN where undefined."""
    names, blocks = table_blocks(result, include)
    return names, np.hstack(blocks)


def analysis_csv(result: AnalysisResult, include: Collection[str] | None = None) -> bytes:
    """Return the wanted series as CSV (RFC 4180, CRLF line ends, a header row)."""
    return b"".join(iter_analysis_csv(result, include, block_rows=None))


def iter_analysis_csv(
    result: AnalysisResult,
    include: Collection[str] | None = None,
    block_rows: int | None = 8192,
) -> Iterator[bytes]:
    """Yield the bytes of :func:`analysis_csv` in pieces: the header, then blocks of rows.

    ``block_rows`` rows are encoded at a time (None: all at once), so a long
    grid is written out without holding the whole table as text.
    """
    names, blocks = table_blocks(result, include)
    count = result.time.shape[0]
    yield ",".join(names).encode() + b"\r\n"
    step = block_rows or max(count, 1)
    for start in range(0, count, step):
        table = np.hstack([block[start : start + step] for block in blocks])
        # orjson writes the matrix as "[[a,b,null],[c,d,e]]" in shortest round-trip
        # form, with NaN as null: strip the brackets, rows become lines.
        encoded = orjson.dumps(table, option=orjson.OPT_SERIALIZE_NUMPY)
        rows_text = encoded[2:-2].replace(b"],[", b"\r\n")
        if np.isnan(table).any():
            rows_text = rows_text.replace(b"null", b"")
        yield rows_text + b"\r\n"
