r"""Reading columnar trajectory data (math.md section 9, the report's section VII).

The text format
---------------
One sample per row: the time, then the three position components
(``t, x1, x2, x3``; for the MAV these are the T, N, B components of rbar, for
the mothership the GS x, y, z).  The rules, in the order they are applied:

- **Size**: at most ``max_bytes`` bytes, checked before anything is decoded.
- **Binary data** is rejected: any NUL byte, or more than 10 % of the bytes
  being control characters other than tab, line feed, carriage return, form
  feed and vertical tab.
- **Encoding**: UTF-8, with or without a byte-order mark.  A byte that is not
  UTF-8 (a Latin-1 ``é``, say) is reported with its line and byte offset.
- **Lines** end with ``\n``, ``\r\n`` or ``\r``.  Lines are numbered from 1
  and every line counts, blank and comment lines too, so the numbers in the
  errors are the ones an editor shows.
- **Comments** start with ``#`` and run to the end of the line, whether the
  ``#`` opens the line or follows data.  Blank lines are ignored.
- **Separator**, decided once per file from the first data row: ``;`` if that
  row holds a semicolon, else ``,`` if it holds a comma, else whitespace (any
  run of spaces and tabs, so tab-separated files are read as whitespace-
  separated).  With ``;`` or ``,`` the spaces around a cell are ignored and an
  empty cell is an error.  Every other row must use the same separator; a row
  that does not shows up as a wrong column count.  Decimal commas are not
  accepted (``1,5`` is not a number).
- **Header**: the first non-blank, non-comment line is a header when none of
  its cells is a number (``t x1 x2 x3``, ``time;T;N;B``).  Only that line can
  be a header; a row mixing numbers and words is a data row with a bad cell,
  so a typo in the first row is reported, not silently taken for a header.
- **Cells**: decimal numbers as in ``-1``, ``2.5``, ``.5``, ``3e-4``, in ASCII
  digits ``0``-``9`` (other scripts' digits, fullwidth or Arabic-Indic, are
  rejected at their cell, not read as numbers and not taken for a header).
  ``nan``, ``inf`` and values that overflow to infinity are rejected.
- **Rows**: exactly 4 cells each; at least 2 rows and at most ``max_rows``.
- **Time ordering**: times must be *strictly increasing* in file order.
  Rows are never sorted and duplicates are never merged: a time that is not
  after the previous one is an error at the offending row, because a
  shuffled or duplicated file is more often a mistake (two files pasted
  together, a wrong column) than an intention.

Errors are :class:`~unsteady_frames.core.errors.DataError` with 1-based ``line`` and
``column``, where ``column`` is the cell (field) number: 1 for the time, 2 to
4 for the components.  For a wrong column count the column is the first
missing cell (too few) or the first extra one (too many).  Errors about the
whole input (empty, too big) have ``line=None``.

Samples given as arrays (JSON) are checked by
:func:`~unsteady_frames.core.samples.validate_samples` with the same rules;
their errors have ``line=None`` and name the entry, as in ``t[9]`` or
``position[4][1]`` (0-based indices, as in the JSON arrays).  The cells are
read by :mod:`unsteady_frames.core.columnar_text`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core.columnar_text import (
    SEPARATOR_NAMES,
    decode_text,
    detect_separator,
    looks_numeric,
    parse_row,
    split_cells,
)
from unsteady_frames.core.errors import DataError
from unsteady_frames.core.samples import MIN_ROWS, Samples, check_increasing, show_float
from unsteady_frames.core.trajectory import FloatArray

__all__ = ["COLUMNS", "Table", "read_columnar", "read_table"]

COLUMNS: tuple[str, str, str, str] = ("t", "x1", "x2", "x3")
"""Default names of the four columns, as used in the messages."""


def read_columnar(
    data: bytes | str, *, max_bytes: int = 2_000_000, max_rows: int = 200_000
) -> Samples:
    """Read a columnar text file of samples ``t, x1, x2, x3``.

    The format and every rule are in the module docstring.

    Parameters
    ----------
    data : bytes or str
        The file content.  Bytes must be UTF-8 (a byte-order mark is
        allowed); a str is taken as already decoded.
    max_bytes : int
        Largest accepted size in bytes (for a str: its UTF-8 size), checked
        before decoding.
    max_rows : int
        Largest accepted number of data rows.

    Returns
    -------
    Samples
        Times of shape (N,) and positions of shape (N, 3), in file order.

    Raises
    ------
    DataError
        With the 1-based line and cell (column) number where one applies.
    """
    table = read_table(data, layouts=(COLUMNS,), max_bytes=max_bytes, max_rows=max_rows)
    return Samples(table.t, table.values, table.header)


@dataclass(frozen=True, eq=False)
class Table:
    """Rows of a columnar file: the time column and the others.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Times, strictly increasing, finite; N >= 2.
    values : ndarray, shape (N, K - 1)
        The other K - 1 columns, finite.
    header : tuple of str, or None
        The cells of the file's header row, when it had one.
    layout : tuple of str
        The column names of the layout the rows matched (K names, time first).
    lines : tuple of int
        The 1-based line of each row in the file.
    """

    t: FloatArray
    values: FloatArray
    header: tuple[str, ...] | None
    layout: tuple[str, ...]
    lines: tuple[int, ...] = ()


def read_table(
    data: bytes | str,
    *,
    layouts: tuple[tuple[str, ...], ...],
    max_bytes: int = 2_000_000,
    max_rows: int = 200_000,
) -> Table:
    """Read a columnar text file whose rows are one of ``layouts`` (time first).

    The rules of the module docstring, with the column count of the first
    data row choosing the layout (as it chooses the separator): every other
    row must have as many cells.  :func:`read_columnar` is this with the one
    layout ``t, x1, x2, x3``; attitude files have ``t`` and 3 angles or 4
    quaternion components.

    Raises
    ------
    DataError
        With the 1-based line and cell (column) number where one applies.
    """
    text = decode_text(data, max_bytes)
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    header: tuple[str, ...] | None = None
    separator: str | None = None
    layout: tuple[str, ...] | None = None
    seen_content = False  # has a non-blank, non-comment line been read?
    times: list[float] = []
    rows: list[list[float]] = []
    line_numbers: list[int] = []
    for number, raw in enumerate(lines, start=1):
        content = raw.split("#", 1)[0].strip()
        if not content:
            continue
        if not seen_content:
            seen_content = True
            cells = split_cells(content, detect_separator(content))
            if not any(looks_numeric(cell) for cell in cells):
                header = tuple(cells)
                continue
        if not line_numbers:
            separator = detect_separator(content)
            count = len(split_cells(content, separator))
            layout = _choose_layout(count, layouts, separator, number)
        if len(line_numbers) >= max_rows:
            raise DataError(f"expected at most {max_rows} data rows, got more", line=number)
        first = line_numbers[0] if line_numbers else number
        values = parse_row(content, separator, number, first, layout or layouts[0])
        times.append(values[0])
        rows.append(values[1:])
        line_numbers.append(number)
    if len(line_numbers) < MIN_ROWS or layout is None:
        raise DataError(_too_few_rows_message(len(line_numbers), text, header, layouts))
    t = np.array(times, dtype=np.float64)
    check_increasing(
        t,
        lambda i: f"time {show_float(t[i])} at line {line_numbers[i]}",
        lambda i: line_numbers[i],
        previous=lambda i: f"{show_float(t[i])} at line {line_numbers[i]}",
    )
    return Table(t, np.array(rows, dtype=np.float64), header, layout, tuple(line_numbers))


def _choose_layout(
    count: int, layouts: tuple[tuple[str, ...], ...], separator: str | None, line: int
) -> tuple[str, ...]:
    """Choose the layout with ``count`` columns; raise a DataError at ``line`` when none has.

    With one layout the row's own check reports it (the message of
    :func:`read_columnar`).
    """
    chosen = next((layout for layout in layouts if len(layout) == count), None)
    if chosen is not None or len(layouts) == 1:
        return chosen or layouts[0]
    counts = " or ".join(str(len(layout)) for layout in layouts)
    names = " or ".join(f"({', '.join(layout)})" for layout in layouts)
    widest = max(len(layout) for layout in layouts)
    raise DataError(
        f"expected {counts} columns {names} separated by {SEPARATOR_NAMES[separator]}, got {count}",
        line=line,
        column=min(count, widest) + 1,
    )


def _too_few_rows_message(
    rows: int,
    text: str,
    header: tuple[str, ...] | None,
    layouts: tuple[tuple[str, ...], ...] = (COLUMNS,),
) -> str:
    """Why there is no usable data: an empty file, only comments, only a header, one row."""
    names = " or ".join(f"({', '.join(layout)})" for layout in layouts)
    expected = f"expected at least {MIN_ROWS} data rows {names}"
    if not text.strip():
        return f"{expected}, got an empty file"
    if rows == 0 and header is None:
        return f"{expected}, got only blank lines and comments"
    if rows == 0:
        return f"{expected}, got only a header"
    return f"{expected}, got {rows}"
