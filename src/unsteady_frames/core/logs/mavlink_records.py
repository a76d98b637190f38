"""Columns from pymavlink's message objects (DataFlash and telemetry logs alike), and its prints.

pymavlink hands out one Python object per record; this module gathers the chosen fields of the
chosen records into arrays once, so that everything after it works on whole columns.  Its
DataFlash parser prints a line for each run of bytes it skips; :func:`counted_prints` counts
those lines instead of letting them reach the service's output.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager, redirect_stderr, redirect_stdout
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


class PrintCounter(io.TextIOBase):
    """A text stream that keeps nothing and counts the writes it is given."""

    def __init__(self) -> None:
        self.writes = 0

    def write(self, text: str) -> int:
        """Count one write of ``text`` and drop it."""
        self.writes += 1
        return len(text)


@contextmanager
def counted_prints() -> Iterator[PrintCounter]:
    """Count (and drop) what is printed to stdout and stderr inside the block.

    The redirection is process-wide, as ``contextlib.redirect_stdout`` is: the readers run in a
    worker process of their own.
    """
    counter = PrintCounter()
    with redirect_stdout(counter), redirect_stderr(counter):
        yield counter
