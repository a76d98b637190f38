"""Gather the chosen fields of a stream of records into one array, keeping no record.

pymavlink and rosbags hand out one Python object per record.  :func:`stream_table` takes each
record's numbers as the library yields it and drops the object, so memory grows by 8 bytes per
number kept, not by the size of a message object; everything after it works on whole columns.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from itertools import chain
from typing import Any

import numpy as np
from numpy.typing import NDArray


def stream_table(
    records: Iterable[Any], row: Callable[[Any], Iterable[float]], width: int
) -> NDArray[np.float64]:
    """Return ``row(record)`` of every record as an array of shape (n, width).

    Parameters
    ----------
    records : iterable
        The records, consumed once.
    row : callable
        A record's ``width`` numbers, in column order.
    width : int
        Numbers per record.
    """
    flat = np.fromiter(chain.from_iterable(map(row, records)), dtype=np.float64)
    return flat.reshape(-1, width)
