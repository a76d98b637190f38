"""The worker's side of the light lane: the frame format and the loop that answers jobs.

A frame is a 16-byte header (two big-endian lengths: a pickle's and raw
bytes'), the pickle, then the raw bytes.  A job's pickle is ``(function,
args)``; an answer's is ``(True, WorkerAnswer)`` or ``(False, exception)``.
An answer whose value is bytes (an encoded body, gzip-compressed or not)
sends them raw, after a pickle without them: the worker writes them to the
socket from where they are (no pickling into a new buffer).  The server's side is
:class:`unsteady_frames.service.execution.socket_pool.SocketWorkerPool`.
"""

from __future__ import annotations

import dataclasses
import pickle
import signal
import socket
import struct
import traceback
from typing import Any

from unsteady_frames.service.execution.pool import WorkerAnswer, call, init_worker
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.outputs.compression import EncodedBody

FRAME_HEADER = struct.Struct("!QQ")
"""A frame's header: the sizes of its pickle and of its raw bytes."""
SOCKET_BUFFER_BYTES = 1 << 20
"""Asked-for socket buffers: an answer of a few hundred kB goes in one or two writes
(the kernel caps it at ``net.core.wmem_max``)."""


def _receive_frame(sock: socket.socket) -> bytes | None:
    """One job's pickle from a blocking socket; None at end of file."""
    head = sock.recv(FRAME_HEADER.size, socket.MSG_WAITALL)
    if len(head) < FRAME_HEADER.size:
        return None
    size, raw = FRAME_HEADER.unpack(head)
    payload = sock.recv(size + raw, socket.MSG_WAITALL) if size + raw else b""
    return payload[:size] if len(payload) == size + raw else None


def _raw_part(answer: object) -> tuple[object, bytes]:
    """Split the bytes off an answer: ``(answer without them, the bytes)``; ``b""`` if none."""
    if isinstance(answer, WorkerAnswer):
        value = answer.value
        if isinstance(value, bytes) and value:
            return dataclasses.replace(answer, value=None), value
        if isinstance(value, EncodedBody) and value.content:
            empty = dataclasses.replace(value, content=b"")
            return dataclasses.replace(answer, value=empty), value.content
    return answer, b""


def with_raw(answer: object, raw: bytes) -> object:
    """Put the bytes :func:`_raw_part` took back into the answer."""
    if not isinstance(answer, WorkerAnswer):
        return answer
    if isinstance(answer.value, EncodedBody):
        return dataclasses.replace(answer, value=dataclasses.replace(answer.value, content=raw))
    return dataclasses.replace(answer, value=raw)


def _answer_frame(ok: bool, answer: object) -> list[bytes]:
    """Return the pieces of an answer's frame (header, pickle, raw bytes), to send as they are."""
    meta, raw = _raw_part(answer) if ok else (answer, b"")
    try:
        pickled = pickle.dumps((ok, meta), protocol=pickle.HIGHEST_PROTOCOL)
    except Exception as exc:  # an unpicklable value or error: say what it was
        error = RuntimeError(f"the worker's answer could not be pickled: {exc!r} ({answer!r})")
        pickled, raw = pickle.dumps((False, error), protocol=pickle.HIGHEST_PROTOCOL), b""
    return [FRAME_HEADER.pack(len(pickled), len(raw)), pickled, raw]


def _send_all(sock: socket.socket, pieces: list[bytes]) -> None:
    """Send ``pieces`` in order (one ``sendmsg``; the rest if it sent only part)."""
    sent = sock.sendmsg(pieces)
    total = sum(len(piece) for piece in pieces)
    if sent < total:
        sock.sendall(b"".join(pieces)[sent:])


_OWN_SETTINGS: list[Settings] = []
"""The settings a worker was started with (set by :func:`serve`)."""


def _own_settings() -> Settings:
    return _OWN_SETTINGS[0]


class _PoolSettings:
    """Stands for the pool's settings in a job's arguments: the worker has a copy already.

    The settings are pickled once, when the worker starts, not with every job
    (about 5 us each way on the report example).
    """

    def __reduce__(self) -> tuple[Any, tuple[()]]:
        return _own_settings, ()


POOL_SETTINGS = _PoolSettings()


def serve(sock: socket.socket, settings: Settings, nice: int) -> None:
    """Live as a worker: initialise like a pebble worker, then answer jobs until end of file."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the terminal's Ctrl-C is the server's
    _OWN_SETTINGS[:] = [settings]
    init_worker(settings, nice)
    with sock:
        while (frame := _receive_frame(sock)) is not None:
            function, args = pickle.loads(frame)
            try:
                pieces = _answer_frame(True, call(function, args))
            except Exception as exc:  # its traceback rides along: the server logs it
                exc.add_note(f"In the light-lane worker:\n{traceback.format_exc()}")
                pieces = _answer_frame(False, exc)
            _send_all(sock, pieces)
