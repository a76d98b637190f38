"""The user's text as Python's :mod:`ast` reads it, and the way back to its offsets.

:class:`Source` drops leading whitespace and writes each ``^`` as ``**``,
keeping for every code character the 0-based offset of the user's
character; :func:`parse_tree` parses in ``mode="eval"`` and turns every
failure into an :class:`~unsteady_frames.core.errors.ExpressionError` at
the user's offset.  The length, emptiness and tree-size limits are checked
here too, before anything is built.
"""

from __future__ import annotations

import ast
import warnings

from unsteady_frames.core.errors import ExpressionError
from unsteady_frames.core.expressions.grammar import ExpressionLimits


def check_text(text: str, limits: ExpressionLimits) -> None:
    """Reject a text that is too long, empty, or holds a NUL character."""
    if len(text) > limits.max_length:
        raise ExpressionError(
            f"expression is too long ({len(text)} characters, at most {limits.max_length})",
            offset=limits.max_length,
        )
    if not text.strip():
        raise ExpressionError("expression is empty", offset=0)
    if "\x00" in text:
        raise ExpressionError("expression contains a NUL character", offset=text.index("\x00"))


class Source:
    """The text given to ``ast.parse``, and the way back to the user's offsets.

    Leading whitespace is dropped (``mode="eval"`` refuses it) and each ``^``
    becomes ``**``; ``origin[i]`` is the user's offset of code character i.
    """

    def __init__(self, text: str) -> None:
        start = len(text) - len(text.lstrip())
        pieces: list[str] = []
        self.origin: list[int] = []
        for offset in range(start, len(text)):
            piece = "**" if text[offset] == "^" else text[offset]
            pieces.append(piece)
            self.origin.extend([offset] * len(piece))
        self.origin.append(len(text))
        self.text = text
        self.code = "".join(pieces)
        self._line_starts = [0] + [i + 1 for i, char in enumerate(self.code) if char == "\n"]

    def index(self, lineno: int, col_offset: int) -> int:
        """Return the index into ``code`` of an ast position (1-based line, UTF-8 byte column)."""
        start = self._line_starts[min(max(lineno, 1), len(self._line_starts)) - 1]
        line = self.code[start:]
        if not line.isascii():
            col_offset = len(line.encode("utf-8")[:col_offset].decode("utf-8", "ignore"))
        return start + col_offset

    def start(self, node: ast.expr | ast.keyword) -> int:
        """Return the index into ``code`` where ``node`` begins."""
        return self.index(node.lineno, node.col_offset)

    def end(self, node: ast.expr) -> int:
        """Return the index into ``code`` just after ``node``."""
        assert node.end_lineno is not None
        assert node.end_col_offset is not None
        return self.index(node.end_lineno, node.end_col_offset)

    def offset(self, index: int) -> int:
        """Map code index ``index`` back to the user's offset."""
        return self.origin[min(max(index, 0), len(self.code))]

    def segment(self, node: ast.expr) -> str:
        """Return the user's text of ``node``."""
        return self.text[self.offset(self.start(node)) : self.offset(self.end(node))]

    def next_token(self, index: int) -> int:
        """Return the first index at or after ``index`` that is not a space or ')'."""
        while index < len(self.code) and self.code[index] in " \t\r\n\f)":
            index += 1
        return index

    def previous_char(self, index: int) -> str:
        """Return the last character before ``index`` that is not whitespace ('' if none)."""
        return self.code[:index].rstrip()[-1:]

    def is_caret(self, index: int) -> bool:
        """Return whether code index ``index`` was written as ``^``."""
        return self.text[self.offset(index) : self.offset(index) + 1] == "^"


def parse_tree(source: Source) -> ast.Expression:
    """Parse ``source.code`` in eval mode; every failure is an ExpressionError.

    SyntaxWarnings (``1if t else 0``: "invalid decimal literal") are silenced:
    the text is the user's, not code to fix, and the tree is checked anyway.
    """
    try:
        with warnings.catch_warnings(action="ignore", category=SyntaxWarning):
            return ast.parse(source.code, mode="eval")
    except SyntaxError as error:
        raise _syntax_error(source, error) from None
    except (MemoryError, RecursionError):
        raise ExpressionError("expression is too complex to parse", offset=0) from None


def _syntax_error(source: Source, error: SyntaxError) -> ExpressionError:
    """Translate a SyntaxError into an ExpressionError at the column Python reports."""
    if not error.offset or not error.lineno:  # Python points past the end
        return ExpressionError(
            "syntax error: the expression is incomplete", offset=len(source.text)
        )
    index = source.index(error.lineno, 0) + error.offset - 1
    return ExpressionError(f"syntax error: {error.msg}", offset=source.offset(index))


def check_size(tree: ast.Expression, limits: ExpressionLimits) -> None:
    """Reject a tree with more numbers, names and operations than the limits allow."""
    count = sum(isinstance(node, ast.expr) for node in ast.walk(tree))
    if count > limits.max_nodes:
        raise ExpressionError(
            f"expression is too large ({count} numbers, names and operations; "
            f"at most {limits.max_nodes})",
            offset=0,
        )
