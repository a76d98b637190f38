"""Request bodies from keyword arguments: JSON for ``/v1/analyses``, multipart for uploads."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

BodySpec = Mapping[str, Any] | Sequence[str]
"""A body: the JSON object (``{"position": [...]}``, ``{"samples": ..., "fit": ...}``),
or just its three position expressions."""

TimeSpec = Mapping[str, Any] | Sequence[float] | np.ndarray
"""A time grid: ``{"start", "stop", "samples"}``, ``{"values": [...]}``, or the times."""

DataFile = str | os.PathLike[str] | bytes | IO[bytes]
"""An uploaded file: a path, its bytes, or a binary file object."""


def _plain(value: Any) -> Any:
    """Turn numpy arrays and scalars into JSON values (lists, floats)."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def dumps(document: Any) -> bytes:
    """JSON bytes; numpy arrays become lists, NaN is refused (the service refuses it too)."""
    return json.dumps(document, default=_plain, allow_nan=False, separators=(",", ":")).encode()


def body_object(body: BodySpec) -> dict[str, Any]:
    """Return a body's JSON object; three expressions become ``{"position": [...]}``."""
    if isinstance(body, Mapping):
        return dict(body)
    if isinstance(body, str | bytes):
        raise TypeError("a body is a mapping or three expressions, not one string")
    return {"position": list(body)}


def time_object(time: TimeSpec) -> dict[str, Any]:
    """Return a time grid's JSON object; a sequence of times becomes ``{"values": [...]}``."""
    if isinstance(time, Mapping):
        return dict(time)
    return {"values": np.asarray(time, dtype=np.float64).tolist()}


def analysis_body(
    mothership: BodySpec | None,
    mav: BodySpec | None,
    parameters: Mapping[str, float] | None = None,
    time: TimeSpec | None = None,
    include: Sequence[str] | None = None,
    frame: Any = None,
) -> dict[str, Any]:
    """Return the JSON body of ``POST /v1/analyses``; a field left as None is not sent.

    The arguments are the body's fields, in the order of the operations'
    keywords.  ``mothership`` and ``mav`` may be None only for an upload (the
    file gives them); ``frame`` is sent only when given.
    """
    document: dict[str, Any] = {}
    if mothership is not None:
        document["mothership"] = body_object(mothership)
    if mav is not None:
        document["mav"] = body_object(mav)
    if parameters is not None:
        document["parameters"] = dict(parameters)
    if time is not None:
        document["time"] = time_object(time)
    if include is not None:
        if isinstance(include, str):
            raise TypeError("include is a list of group names, not one string")
        document["include"] = list(include)
    if frame is not None:
        document["frame"] = frame
    return document


def file_part(name: str, data: DataFile) -> tuple[str, bytes, str]:
    """``(filename, content, media type)`` of one file, read now (a retry resends it)."""
    if isinstance(data, bytes):
        return (f"{name}.txt", data, "text/plain")
    if isinstance(data, str | os.PathLike):
        path = Path(data)
        return (path.name, path.read_bytes(), "text/plain")
    content = data.read()
    filename = Path(str(getattr(data, "name", f"{name}.txt"))).name
    return (filename, content, "text/plain")


def upload_parts(
    document: Mapping[str, Any],
    mav_file: DataFile | None,
    mothership_file: DataFile | None,
) -> tuple[dict[str, str], dict[str, tuple[str, bytes, str]]]:
    """Return the form fields (``request``: the JSON rest of the body) and files of an upload."""
    files = {}
    if mav_file is not None:
        files["mav_file"] = file_part("mav_file", mav_file)
    if mothership_file is not None:
        files["mothership_file"] = file_part("mothership_file", mothership_file)
    if not files:
        raise ValueError("an upload needs mav_file or mothership_file")
    data = {"request": dumps(document).decode()} if document else {}
    return data, files
