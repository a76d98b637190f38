"""Plain JSON values of the core's report dataclasses: the one way the report is written.

:func:`to_plain` walks a dataclass tree in field order: a float becomes
itself, or ``None`` when it is not finite (JSON has no NaN or inf); bools,
ints and strings stay; lists, tuples and dicts are walked.  A field whose
metadata has ``"number_as": KEY`` (a sequence of dataclasses) is written
as a list of objects that each start with ``KEY: 1, 2, ...``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def to_plain(value: Any) -> Any:
    """Return ``value`` (a dataclass tree) as JSON values: dicts, lists, numbers, str, None."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out: dict[str, Any] = {}
        for f in dataclasses.fields(value):
            item = getattr(value, f.name)
            if item is None and f.metadata.get("omit_none"):
                continue
            key = f.metadata.get("number_as")
            if key is None:
                out[f.name] = to_plain(item)
            else:
                out[f.name] = [{key: k, **to_plain(x)} for k, x in enumerate(item, start=1)]
        return out
    if isinstance(value, bool | int | str) or value is None:
        return value
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.bool_ | np.integer):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_plain(v) for v in value]
    raise TypeError(f"No plain JSON value for {type(value).__name__}")
