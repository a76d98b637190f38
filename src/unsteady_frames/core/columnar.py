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

Samples given as arrays (JSON) are checked by :func:`validate_samples` with
the same rules; their errors have ``line=None`` and name the entry, as in
``t[9]`` or ``position[4][1]`` (0-based indices, as in the JSON arrays).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from unsteady_frames.core.errors import DataError
from unsteady_frames.core.trajectory import FloatArray

__all__ = ["Samples", "read_columnar", "validate_samples"]

COLUMNS: tuple[str, str, str, str] = ("t", "x1", "x2", "x3")
"""Default names of the four columns, as used in the messages."""

MIN_ROWS = 2
"""Fewest samples a trajectory can be made from."""

_BINARY_CONTROL_FRACTION = 0.10
"""Fraction of control bytes above which the input is taken for binary data."""

_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_ANY_DIGITS_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
"""A number in any script's digits (fullwidth, Arabic-Indic): refused, but never a header."""
_NON_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_WHITESPACE = re.compile(r"[ \t\f\v]+")
_BOM = b"\xef\xbb\xbf"
_SEPARATOR_NAMES = {";": "';'", ",": "','", None: "whitespace"}


@dataclass(frozen=True, eq=False)
class Samples:
    """Validated trajectory samples.

    The invariants are checked on construction (see :func:`validate_samples`
    for the rules), and the arrays are stored as read-only float64 copies.
    Instances compare by identity (array fields have no single truth value).

    Attributes
    ----------
    t : ndarray, shape (N,)
        Times, strictly increasing, finite; N >= 2.  In the data's time unit.
    position : ndarray, shape (N, 3)
        Position components at those times, finite, in the data's length unit.
    header : tuple of str, or None
        The cells of the file's header row, when it had one.
    """

    t: FloatArray
    position: FloatArray
    header: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        """Check the samples (finite, times increasing) and store them as float64 arrays."""
        t, position = _as_arrays(self.t, self.position)
        _check_finite(t, position)
        _check_increasing(
            t, lambda i: f"t[{i}] = {_show(t[i])}", lambda i: None, entry_of=lambda i: f"t[{i}]"
        )
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "position", position)

    @property
    def n(self) -> int:
        """Number of samples N."""
        return int(self.t.shape[0])


def validate_samples(
    t: Any, position: Any, *, max_rows: int = 200_000, header: tuple[str, ...] | None = None
) -> Samples:
    """Check samples given as arrays (JSON lists) and wrap them.

    Parameters
    ----------
    t : array_like, shape (N,)
        Times, in the data's time unit.
    position : array_like, shape (N, 3)
        Position components at those times, in the data's length unit.
    max_rows : int
        Largest accepted N.
    header : tuple of str, optional
        Column names to carry along.

    Returns
    -------
    Samples

    Raises
    ------
    DataError
        With ``line=None`` and a message naming the entry (0-based, as in the
        JSON arrays): wrong shapes, fewer than 2 or more than ``max_rows``
        samples, non-finite values (``"position[4][1] is nan; expected a finite
        number"``), times not strictly increasing ("t[9] = 1.5 is not after
        t[8] = 1.5").
    """
    t_arr, pos_arr = _as_arrays(t, position)
    if t_arr.shape[0] > max_rows:
        raise DataError(f"expected at most {max_rows} samples, got {t_arr.shape[0]}")
    return Samples(t_arr, pos_arr, header)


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
    text = _decode(data, max_bytes)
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
            cells = _split(content, _detect_separator(content))
            if not any(_looks_numeric(cell) for cell in cells):
                header = tuple(cells)
                continue
        if not line_numbers:
            separator = _detect_separator(content)
            layout = _choose_layout(len(_split(content, separator)), layouts, separator, number)
        if len(line_numbers) >= max_rows:
            raise DataError(f"expected at most {max_rows} data rows, got more", line=number)
        first = line_numbers[0] if line_numbers else number
        values = _parse_row(content, separator, number, first, layout or layouts[0])
        times.append(values[0])
        rows.append(values[1:])
        line_numbers.append(number)
    if len(line_numbers) < MIN_ROWS or layout is None:
        raise DataError(_too_few_rows_message(len(line_numbers), text, header, layouts))
    t = np.array(times, dtype=np.float64)
    _check_increasing(
        t,
        lambda i: f"time {_show(t[i])} at line {line_numbers[i]}",
        lambda i: line_numbers[i],
        previous=lambda i: f"{_show(t[i])} at line {line_numbers[i]}",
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
        f"expected {counts} columns {names} separated by {_SEPARATOR_NAMES[separator]}, "
        f"got {count}",
        line=line,
        column=min(count, widest) + 1,
    )


# ----------------------------------------------------------------------------
# bytes to text


def _decode(data: bytes | str, max_bytes: int) -> str:
    """Size check, binary check and UTF-8 decoding, in that order."""
    if isinstance(data, str):
        # Each character is at least one UTF-8 byte, so this bound needs no encoding.
        if len(data) > max_bytes:
            raise DataError(f"the data is {len(data)} characters; the limit is {max_bytes} bytes")
        data = data.encode("utf-8", "surrogatepass")
    if len(data) > max_bytes:
        raise DataError(f"the data is {len(data)} bytes; the limit is {max_bytes} bytes")
    _check_not_binary(data)
    return _decode_utf8(data)


def _check_not_binary(raw: bytes) -> None:
    """Reject NUL bytes and inputs that are mostly control characters."""
    codes = np.frombuffer(raw, dtype=np.uint8)
    nul = np.flatnonzero(codes == 0)
    if nul.size:
        offset = int(nul[0])
        raise DataError(
            f"expected text, got binary data (a NUL byte at byte offset {offset})",
            line=raw.count(b"\n", 0, offset) + 1,
        )
    control = (codes < 0x20) & ~np.isin(codes, (0x09, 0x0A, 0x0B, 0x0C, 0x0D)) | (codes == 0x7F)
    if codes.size and np.count_nonzero(control) > _BINARY_CONTROL_FRACTION * codes.size:
        share = np.count_nonzero(control) / codes.size
        raise DataError(
            f"expected text, got binary data ({share:.0%} of the bytes are control characters)"
        )


def _decode_utf8(raw: bytes) -> str:
    """Decode UTF-8 (BOM allowed); report the first bad byte by line and offset."""
    skip = len(_BOM) if raw.startswith(_BOM) else 0
    try:
        return raw[skip:].decode("utf-8")
    except UnicodeDecodeError as exc:
        offset = skip + exc.start
        line = raw.count(b"\n", 0, offset) + 1
        raise DataError(
            f"expected UTF-8 text, got byte 0x{raw[offset]:02x} at byte offset {offset} "
            "that is not UTF-8 (save the file as UTF-8)",
            line=line,
        ) from None


# ----------------------------------------------------------------------------
# rows and cells


def _detect_separator(content: str) -> str | None:
    """``';'``, ``','`` or ``None`` (whitespace) for a row, by the module's rule."""
    if ";" in content:
        return ";"
    if "," in content:
        return ","
    return None


def _split(content: str, separator: str | None) -> list[str]:
    """Cells of a stripped, comment-free row."""
    if separator is None:
        return _WHITESPACE.split(content)
    return [cell.strip() for cell in content.split(separator)]


def _looks_numeric(cell: str) -> bool:
    """Return True for a cell that is a number, finite or not (used by the header rule)."""
    return bool(_ANY_DIGITS_NUMBER.fullmatch(cell) or _NON_FINITE.fullmatch(cell))


def _parse_row(
    content: str,
    separator: str | None,
    line: int,
    first_line: int,
    columns: tuple[str, ...] = COLUMNS,
) -> list[float]:
    """Parse the numbers of a data row, or raise a DataError at the first bad cell.

    ``first_line`` is the line of the file's first data row, which fixed the
    separator (and the layout, ``columns``); the column-count message names it.
    """
    cells = _split(content, separator)
    if len(cells) != len(columns):
        column = len(cells) + 1 if len(cells) < len(columns) else len(columns) + 1
        like = "" if first_line == line else f" as in the first data row (line {first_line})"
        raise DataError(
            f"expected {len(columns)} columns ({', '.join(columns)}) separated by "
            f"{_SEPARATOR_NAMES[separator]}{like}, got {len(cells)}",
            line=line,
            column=column,
        )
    return [_parse_cell(cell, line, column) for column, cell in enumerate(cells, start=1)]


def _parse_cell(cell: str, line: int, column: int) -> float:
    """One finite number, or a DataError saying what came instead."""
    if _NUMBER.fullmatch(cell):
        value = float(cell)
        if not np.isfinite(value):
            raise DataError(
                f"expected a finite number, got {_quote(cell)} (too large for a float)",
                line=line,
                column=column,
            )
        return value
    if _NON_FINITE.fullmatch(cell):
        raise DataError(f"expected a finite number, got {_quote(cell)}", line=line, column=column)
    if not cell:
        raise DataError("expected a number, got an empty cell", line=line, column=column)
    if _ANY_DIGITS_NUMBER.fullmatch(cell):
        digit = next(char for char in cell if char.isdecimal() and char not in "0123456789")
        raise DataError(
            f"expected a number in ASCII digits 0-9, got {_quote(cell)} "
            f"(the digit {digit!r} is U+{ord(digit):04X})",
            line=line,
            column=column,
        )
    hint = ""
    if re.fullmatch(r"[+-]?\d*,\d+", cell):
        hint = f" (decimal commas are not accepted: write {_quote(cell.replace(',', '.'))})"
    raise DataError(f"expected a number, got {_quote(cell)}{hint}", line=line, column=column)


def _quote(cell: str, limit: int = 24) -> str:
    """Format a cell for a message: quoted, escaped, shortened."""
    shown = cell if len(cell) <= limit else cell[: limit - 3] + "..."
    return repr(shown)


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


# ----------------------------------------------------------------------------
# array checks shared by files and JSON


def _as_arrays(t: Any, position: Any) -> tuple[FloatArray, FloatArray]:
    """Read-only float64 copies with shapes (N,) and (N, 3), N >= 2."""
    try:
        t_arr = np.array(t, dtype=np.float64)
        pos_arr = np.array(position, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DataError(f"expected arrays of numbers for t and position ({exc})") from None
    if t_arr.ndim != 1:
        raise DataError(f"expected t of shape (N,), got shape {t_arr.shape}")
    if pos_arr.ndim != 2 or pos_arr.shape[1] != 3:
        raise DataError(f"expected position of shape (N, 3), got shape {pos_arr.shape}")
    if pos_arr.shape[0] != t_arr.shape[0]:
        raise DataError(
            f"expected as many positions as times, got {pos_arr.shape[0]} and {t_arr.shape[0]}"
        )
    if t_arr.shape[0] < MIN_ROWS:
        raise DataError(f"expected at least {MIN_ROWS} samples, got {t_arr.shape[0]}")
    t_arr.flags.writeable = False
    pos_arr.flags.writeable = False
    return t_arr, pos_arr


def _check_finite(t: FloatArray, position: FloatArray) -> None:
    """Name the first non-finite entry, times first."""
    bad_t = np.flatnonzero(~np.isfinite(t))
    if bad_t.size:
        i = int(bad_t[0])
        raise DataError(f"t[{i}] is {_show(t[i])}; expected a finite number", entry=f"t[{i}]")
    bad = np.argwhere(~np.isfinite(position))
    if bad.size:
        i, j = (int(k) for k in bad[0])
        raise DataError(
            f"position[{i}][{j}] is {_show(position[i, j])}; expected a finite number",
            entry=f"position[{i}][{j}]",
        )


def _check_increasing(
    t: FloatArray,
    describe: Callable[[int], str],
    line_of: Callable[[int], int | None],
    previous: Callable[[int], str] | None = None,
    entry_of: Callable[[int], str | None] = lambda i: None,
) -> None:
    """Raise at the first sample whose time is not after the one before it.

    ``describe(i)`` names sample i in the message, ``previous(i)`` names the
    one it is compared with (default: ``describe``), ``line_of(i)`` gives the
    DataError's line (or None).
    """
    bad = np.flatnonzero(np.diff(t) <= 0)
    if not bad.size:
        return
    i = int(bad[0]) + 1
    before = (previous or describe)(i - 1)
    kind = "a duplicate time" if t[i] == t[i - 1] else "times decrease"
    line = line_of(i)
    raise DataError(
        f"{describe(i)} is not after {before} ({kind}); times must be strictly increasing",
        line=line,
        column=None if line is None else 1,
        entry=entry_of(i),
    )


def _show(value: float) -> str:
    """Shortest round-trip form of a float: 1.5, 0.1, nan, inf."""
    return repr(float(value))
