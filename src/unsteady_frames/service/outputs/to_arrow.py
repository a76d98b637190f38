"""The Arrow encoding (``application/vnd.apache.arrow.stream``): the CSV's table, columnar.

An Arrow IPC stream with one float64 column per CSV column, named as in the
CSV (``time``, ``mav.velocity.direct.x``, ...; :mod:`unsteady_frames.service.outputs.to_csv`), and
a null where the CSV has an empty cell.  Read it without parsing any text:
``pyarrow.ipc.open_stream(body).read_pandas()`` or ``polars.read_ipc_stream(body)``.
"""

from __future__ import annotations

from collections.abc import Collection

import numpy as np
import pyarrow as pa

from unsteady_frames.core.result import AnalysisResult
from unsteady_frames.service.outputs.to_csv import analysis_table

BATCH_ROWS = 65_536
"""Rows per record batch: a reader can start before the whole stream arrived."""


def analysis_arrow(result: AnalysisResult, include: Collection[str] | None = None) -> bytes:
    """Encode the wanted series as an Arrow IPC stream (float64 columns, nulls where undefined)."""
    names, table = analysis_table(result, include)
    columns = np.asfortranarray(table)  # each column contiguous
    del table  # at 100 000 samples each copy is 80 MB
    arrays = []
    for index in range(columns.shape[1]):
        column = columns[:, index]
        undefined = np.isnan(column)
        mask = undefined if undefined.any() else None
        arrays.append(pa.array(column, type=pa.float64(), mask=mask))
    arrow_table = pa.Table.from_arrays(arrays, names=names)
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, arrow_table.schema) as writer:
        writer.write_table(arrow_table, max_chunksize=BATCH_ROWS)
    stream: bytes = sink.getvalue().to_pybytes()  # pyarrow is untyped
    return stream
