"""Request bodies sent with ``Content-Encoding: gzip`` or ``zstd``, decoded under a size limit.

:func:`decode_body` turns the encoded bytes into the body, piece by piece, and
stops as soon as the decoded size passes the limit: a decompression bomb (a
few kB that decode to gigabytes) costs at most the limit and one piece of
memory, never its decoded size.  ``identity`` (or no header) is the body
as sent; any other coding is :class:`UnsupportedEncodingError`.
"""

from __future__ import annotations

import sys
import zlib
from collections.abc import Iterator

if sys.version_info >= (3, 14):
    from compression import zstd
else:  # the standard library's module, backported
    from backports import zstd

PIECE_BYTES = 65_536
"""Most decoded bytes produced at a time."""

ENCODINGS = ("gzip", "zstd")
"""The content codings a request body may use (besides ``identity``)."""


class UnsupportedEncodingError(Exception):
    """The body's ``Content-Encoding`` is none the service decodes (a 415)."""


class UndecodableBodyError(Exception):
    """The body is not a valid stream of its ``Content-Encoding`` (a 400)."""


class DecodedTooLargeError(Exception):
    """The body, decoded, is over the limit (a 413)."""


def content_coding(header: str | None) -> str | None:
    """Return the coding ``header`` declares, None for ``identity`` or no header.

    Raises
    ------
    UnsupportedEncodingError
        For a coding other than gzip (``x-gzip``) or zstd, or several codings.
    """
    coding = (header or "").strip().lower()
    if coding in ("", "identity"):
        return None
    if coding == "x-gzip":
        return "gzip"
    if coding in ENCODINGS:
        return coding
    raise UnsupportedEncodingError(
        f"Content-Encoding '{header}' is not decoded here; send the body as it is, "
        f"or with one of {', '.join(ENCODINGS)}."
    )


def decode_body(encoded: bytes, coding: str, limit: int) -> bytes:
    """Return ``encoded`` decoded with ``coding`` (``gzip`` or ``zstd``), at most ``limit`` bytes.

    Raises
    ------
    DecodedTooLargeError
        As soon as more than ``limit`` bytes have been decoded.
    UndecodableBodyError
        When ``encoded`` is not one complete stream of ``coding``.
    """
    pieces = _gunzip(encoded) if coding == "gzip" else _unzstd(encoded)
    body = bytearray()
    try:
        for piece in pieces:
            body += piece
            if len(body) > limit:
                raise DecodedTooLargeError(f"The body decodes to over {limit} bytes")
    except (zlib.error, zstd.ZstdError) as exc:
        raise UndecodableBodyError(f"The body is not valid {coding}: {exc}.") from None
    return bytes(body)


def _gunzip(encoded: bytes) -> Iterator[bytes]:
    """Yield the decoded pieces of one gzip member, each at most :data:`PIECE_BYTES`."""
    decoder = zlib.decompressobj(wbits=zlib.MAX_WBITS | 16)
    pending = encoded
    while pending and not decoder.eof:
        yield decoder.decompress(pending, PIECE_BYTES)
        pending = decoder.unconsumed_tail
    if not decoder.eof:
        raise UndecodableBodyError("The body is not valid gzip: the stream ends early.")
    if decoder.unused_data:
        raise UndecodableBodyError("The body is not valid gzip: data after its end.")


def _unzstd(encoded: bytes) -> Iterator[bytes]:
    """Yield the decoded pieces of one zstd frame, each at most :data:`PIECE_BYTES`."""
    decoder = zstd.ZstdDecompressor()
    yield decoder.decompress(encoded, PIECE_BYTES)
    while not decoder.eof and not decoder.needs_input:
        yield decoder.decompress(b"", PIECE_BYTES)
    if not decoder.eof:
        raise UndecodableBodyError("The body is not valid zstd: the stream ends early.")
    if decoder.unused_data:
        raise UndecodableBodyError("The body is not valid zstd: data after its end.")
