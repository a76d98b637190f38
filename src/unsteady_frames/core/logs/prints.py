"""Count what a parsing library prints, instead of letting it reach the service's output.

pymavlink's DataFlash parser prints a line for each run of bytes it skips; the reader turns the
count into one warning.
"""

from __future__ import annotations

import io
from collections.abc import Iterator
from contextlib import contextmanager, redirect_stderr, redirect_stdout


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
