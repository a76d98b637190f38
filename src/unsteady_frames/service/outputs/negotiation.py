"""Content negotiation for the analysis response (``Accept``; RFC 9110 section 12.5.1)."""

from __future__ import annotations

from collections.abc import Sequence

JSON_MEDIA_TYPE = "application/json"
CSV_MEDIA_TYPE = "text/csv"
ARROW_MEDIA_TYPE = "application/vnd.apache.arrow.stream"
OFFERED = (JSON_MEDIA_TYPE, CSV_MEDIA_TYPE, ARROW_MEDIA_TYPE)
"""What an analysis can be answered as, in the server's order of preference."""


def _ranges(accept: str) -> list[tuple[str, float]]:
    ranges = []
    for part in accept.split(","):
        media, *params = (piece.strip() for piece in part.split(";"))
        if not media:
            continue
        quality = 1.0
        for param in params:
            key, _, value = param.partition("=")
            if key.strip().lower() == "q":
                try:
                    quality = min(max(float(value), 0.0), 1.0)
                except ValueError:
                    quality = 0.0
        ranges.append((media.lower(), quality))
    return ranges


def _quality(offer: str, ranges: list[tuple[str, float]]) -> float:
    """Q of the most specific range matching ``offer`` (0 when none does)."""
    kind = offer.split("/")[0]
    best_specificity, best_quality = -1, 0.0
    for media, quality in ranges:
        if media == offer:
            specificity = 2
        elif media == f"{kind}/*":
            specificity = 1
        elif media == "*/*":
            specificity = 0
        else:
            continue
        if specificity > best_specificity:
            best_specificity, best_quality = specificity, quality
    return best_quality


def choose_media_type(accept: str | None, offered: Sequence[str] = OFFERED) -> str | None:
    """Choose the ``offered`` media type the ``Accept`` header prefers; ``None`` if it allows none.

    No header, or an empty one, means the first offer (JSON).  Ties go to the
    earlier offer.
    """
    if accept is None or not accept.strip():
        return offered[0]
    ranges = _ranges(accept)
    best, best_quality = None, 0.0
    for offer in offered:
        quality = _quality(offer, ranges)
        if quality > best_quality:
            best, best_quality = offer, quality
    return best
