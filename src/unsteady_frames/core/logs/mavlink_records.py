"""Columns and instances from pymavlink's message objects (DataFlash and telemetry logs alike).

pymavlink hands out one Python object per record; this module gathers the chosen fields of the
chosen records into arrays once, so that everything after it works on whole columns.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray


def records_of(next_record: Callable[[], Any]) -> list[Any]:
    """Return every record ``next_record`` gives until it returns ``None``."""
    return list(iter(next_record, None))


def columns_of(records: Sequence[Any], fields: Sequence[str]) -> NDArray[np.float64]:
    """Return the named fields of ``records`` as an array of shape (n, len(fields))."""
    table = np.array(
        [[getattr(record, name) for name in fields] for record in records], dtype=np.float64
    )
    return table.reshape(len(records), len(fields))
