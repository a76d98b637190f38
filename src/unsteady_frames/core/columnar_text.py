r"""Tokenise columnar text: bytes to text, rows to cells, cells to numbers.

The rules are those of :mod:`unsteady_frames.core.columnar` (size, binary
data, UTF-8, separators, number cells); each failure is a
:class:`~unsteady_frames.core.errors.DataError` with the 1-based line and, for
a cell, its 1-based column.  No arrays here: a row comes back as a list of
floats (time first).
"""

from __future__ import annotations

import re

import numpy as np

from unsteady_frames.core.errors import DataError

__all__ = [
    "SEPARATOR_NAMES",
    "decode_text",
    "detect_separator",
    "looks_numeric",
    "parse_row",
    "split_cells",
]

_BINARY_CONTROL_FRACTION = 0.10
"""Fraction of control bytes above which the input is taken for binary data."""

_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_ANY_DIGITS_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
"""A number in any script's digits (fullwidth, Arabic-Indic): refused, but never a header."""
_NON_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_WHITESPACE = re.compile(r"[ \t\f\v]+")
_BOM = b"\xef\xbb\xbf"
SEPARATOR_NAMES = {";": "';'", ",": "','", None: "whitespace"}
"""How a message names each separator (``None`` is whitespace)."""


# ----------------------------------------------------------------------------
# bytes to text


def decode_text(data: bytes | str, max_bytes: int) -> str:
    """Check the size, reject binary data and decode UTF-8, in that order."""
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


def detect_separator(content: str) -> str | None:
    """Return ``';'``, ``','`` or ``None`` (whitespace) for a row, by the format's rule."""
    if ";" in content:
        return ";"
    if "," in content:
        return ","
    return None


def split_cells(content: str, separator: str | None) -> list[str]:
    """Split a stripped, comment-free row into its cells."""
    if separator is None:
        return _WHITESPACE.split(content)
    return [cell.strip() for cell in content.split(separator)]


def looks_numeric(cell: str) -> bool:
    """Return True for a cell that is a number, finite or not (used by the header rule)."""
    return bool(_ANY_DIGITS_NUMBER.fullmatch(cell) or _NON_FINITE.fullmatch(cell))


def parse_row(
    content: str,
    separator: str | None,
    line: int,
    first_line: int,
    columns: tuple[str, ...],
) -> list[float]:
    """Parse the numbers of a data row, or raise a DataError at the first bad cell.

    ``first_line`` is the line of the file's first data row, which fixed the
    separator (and the layout, ``columns``); the column-count message names it.
    """
    cells = split_cells(content, separator)
    if len(cells) != len(columns):
        column = len(cells) + 1 if len(cells) < len(columns) else len(columns) + 1
        like = "" if first_line == line else f" as in the first data row (line {first_line})"
        raise DataError(
            f"expected {len(columns)} columns ({', '.join(columns)}) separated by "
            f"{SEPARATOR_NAMES[separator]}{like}, got {len(cells)}",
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
