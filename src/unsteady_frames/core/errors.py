"""Exceptions raised by the numeric core.

Every error a user can cause is one of these; the HTTP layer maps each class
to a status code and a problem-details body.  Nothing here knows about HTTP.
"""

from __future__ import annotations

from unsteady_frames.core.names import Flag


class UnsteadyFramesError(Exception):
    """Base class of every error the core raises on purpose."""


class ExpressionError(UnsteadyFramesError, ValueError):
    """A trajectory expression was rejected.

    Attributes
    ----------
    message : str
        What is wrong, for a person ("unknown function 'sinn'").
    component : int or None
        Index 0, 1 or 2 of the offending component, when known.
    offset : int or None
        0-based character offset into the component's text.
    column : int or None
        1-based column (``offset + 1``), as printed in messages.
    """

    def __init__(
        self, message: str, *, component: int | None = None, offset: int | None = None
    ) -> None:
        self.message = message
        self.component = component
        self.offset = offset
        self.column = None if offset is None else offset + 1
        where = f" at column {self.column}" if self.column is not None else ""
        super().__init__(f"{message}{where}")

    def with_component(self, component: int) -> ExpressionError:
        """Return the same error, tagged with the component index it belongs to."""
        return type(self)(self.message, component=component, offset=self.offset)


class ExpressionTooComplexError(ExpressionError):
    """An expression's derivatives would grow past the size limit: refused before they are built."""


class DataError(UnsteadyFramesError, ValueError):
    """Columnar data could not be read or fitted.

    ``line`` and ``column`` are 1-based positions in the uploaded text when
    the problem is in one cell or row; ``None`` when it concerns the whole set.
    ``entry`` names the array entry of samples given as arrays (``"t[9]"``,
    ``"position[4][1]"``); ``component`` is the 0-based component (0 to 2) a
    fitting problem concerns.
    """

    def __init__(
        self,
        message: str,
        *,
        line: int | None = None,
        column: int | None = None,
        entry: str | None = None,
        component: int | None = None,
    ) -> None:
        self.message = message
        self.line = line
        self.column = column
        self.entry = entry
        self.component = component
        where = []
        if line is not None:
            where.append(f"line {line}")
        if column is not None:
            where.append(f"column {column}")
        super().__init__(f"{message} ({', '.join(where)})" if where else message)


class GridError(UnsteadyFramesError, ValueError):
    """The time grid is unusable (empty, not finite, not strictly increasing)."""


class NoUsableSampleError(UnsteadyFramesError):
    """Every sample of the grid is degenerate, so no frame can be built.

    ``reasons`` lists the (body, reason) flags that covered the grid, sorted.
    """

    def __init__(self, message: str, reasons: list[Flag]) -> None:
        self.reasons = reasons
        super().__init__(message)


class FrameError(UnsteadyFramesError, ValueError):
    """A frame specification was rejected (an up vector of zero, a bad attitude series).

    ``field`` is the request field the problem concerns (``frame.up``,
    ``frame.quaternions.q[3]``), when known.
    """

    def __init__(self, message: str, *, field: str | None = None) -> None:
        self.message = message
        self.field = field
        super().__init__(message)
