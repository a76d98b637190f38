"""Request bodies: gzip and zstd decoded under the body limit, other codings, empty, charsets."""

from __future__ import annotations

import gzip
import sys
import tracemalloc
import zlib

import orjson
import pytest
from fastapi.testclient import TestClient

from unsteady_frames.service.api.body_encoding import (
    DecodedTooLargeError,
    UndecodableBodyError,
    decode_body,
)
from unsteady_frames.service.errors.catalogue import (
    BODY_TOO_LARGE,
    EMPTY_BODY,
    UNDECODABLE_BODY,
    UNSUPPORTED_MEDIA_TYPE,
    ProblemKind,
)
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

if sys.version_info >= (3, 14):
    from compression import zstd
else:
    from backports import zstd

JSON = {"content-type": "application/json"}
BODY = orjson.dumps({**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 21}})
ENCODERS = {"gzip": gzip.compress, "zstd": zstd.compress}
BOMB_BYTES = 200_000_000
"""A decompression bomb's decoded size: 200 MB of spaces, a few hundred kB sent."""


def bomb(coding: str) -> bytes:
    """Return :data:`BOMB_BYTES` of spaces encoded with ``coding``, made 1 MB at a time."""
    encoder = zlib.compressobj(wbits=31) if coding == "gzip" else zstd.ZstdCompressor()
    spaces = b" " * 1_000_000
    pieces = [encoder.compress(spaces) for _ in range(BOMB_BYTES // len(spaces))]
    return b"".join(pieces) + encoder.flush()


def assert_problem(response: object, kind: ProblemKind, field: str) -> None:
    assert response.status_code == kind.status, response.text  # type: ignore[attr-defined]
    problem = response.json()  # type: ignore[attr-defined]
    assert problem["type"] == kind.type
    assert [error["field"] for error in problem["errors"]] == [field]


def assert_still_serving(client: TestClient) -> None:
    assert client.get("/healthz").status_code == 200
    assert client.post("/v1/analyses", content=BODY, headers=JSON).status_code == 200


@pytest.mark.parametrize("coding", ["gzip", "x-gzip", "zstd", "GZIP"])
def test_an_encoded_body_gives_the_plain_bodys_answer(client: TestClient, coding: str) -> None:
    plain = client.post("/v1/analyses", content=BODY, headers=JSON)
    encoded = ENCODERS["zstd" if coding == "zstd" else "gzip"](BODY)
    decoded = client.post(
        "/v1/analyses", content=encoded, headers={**JSON, "content-encoding": coding}
    )
    assert plain.status_code == decoded.status_code == 200
    assert decoded.content == plain.content


@pytest.mark.parametrize("coding", sorted(ENCODERS))
def test_a_decompression_bomb_is_413_before_it_is_decoded(client: TestClient, coding: str) -> None:
    encoded = bomb(coding)
    assert len(encoded) < 2_000_000  # under the limit as sent: only its decoded size is over
    response = client.post(
        "/v1/analyses", content=encoded, headers={**JSON, "content-encoding": coding}
    )
    assert_problem(response, BODY_TOO_LARGE, "body")
    assert "decodes to over 2000000 bytes" in response.json()["detail"]
    assert_still_serving(client)


@pytest.mark.parametrize("coding", sorted(ENCODERS))
def test_the_decoder_stops_at_the_limit_without_decoding_the_rest(coding: str) -> None:
    encoded = bomb(coding)
    tracemalloc.start()
    try:
        with pytest.raises(DecodedTooLargeError, match="decodes to over 1000000 bytes"):
            decode_body(encoded, coding, 1_000_000)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 4_000_000  # the limit and a piece or two, not 200 MB


@pytest.mark.parametrize(
    ("coding", "encoded"),
    [
        ("gzip", b"\x1f\x8b not gzip"),
        ("gzip", gzip.compress(BODY)[:-5]),
        ("gzip", gzip.compress(BODY) + b"more"),
        ("zstd", zstd.compress(BODY)[:-5]),
        ("zstd", b"not zstd"),
    ],
)
def test_a_corrupt_or_cut_stream_is_400_undecodable(
    client: TestClient, coding: str, encoded: bytes
) -> None:
    with pytest.raises(UndecodableBodyError):
        decode_body(encoded, coding, 2_000_000)
    response = client.post(
        "/v1/analyses", content=encoded, headers={**JSON, "content-encoding": coding}
    )
    assert_problem(response, UNDECODABLE_BODY, "body")
    assert_still_serving(client)


@pytest.mark.parametrize("coding", ["br", "deflate", "compress", "gzip, gzip"])
def test_another_content_encoding_is_415(client: TestClient, coding: str) -> None:
    response = client.post(
        "/v1/analyses", content=BODY, headers={**JSON, "content-encoding": coding}
    )
    assert_problem(response, UNSUPPORTED_MEDIA_TYPE, "header.content-encoding")
    assert_still_serving(client)


@pytest.mark.parametrize("coding", ["br", "gzip", "zstd"])
def test_a_request_without_a_body_ignores_its_content_encoding(
    client: TestClient, coding: str
) -> None:
    assert client.get("/healthz", headers={"content-encoding": coding}).status_code == 200


@pytest.mark.parametrize(
    ("path", "content_type"),
    [
        ("/v1/analyses", "application/json"),
        ("/v1/figures/kinematics", "application/json"),
        ("/v1/analyses/upload", "multipart/form-data; boundary=x"),
    ],
)
def test_an_empty_body_is_400(client: TestClient, path: str, content_type: str) -> None:
    response = client.post(path, content=b"", headers={"content-type": content_type})
    assert_problem(response, EMPTY_BODY, "body")
    empty_gzip = client.post(
        path,
        content=gzip.compress(b""),
        headers={"content-type": content_type, "content-encoding": "gzip"},
    )
    assert_problem(empty_gzip, EMPTY_BODY, "body")
    assert_still_serving(client)


@pytest.mark.parametrize(
    "charset",
    ["latin-1", "iso-8859-1", "utf-16", '"windows-1252"', "utf-8", "UTF-8", "utf8", '"utf-8"'],
)
def test_json_is_read_in_utf8_only(client: TestClient, charset: str) -> None:
    content_type = f"application/json; charset={charset}"
    response = client.post("/v1/analyses", content=BODY, headers={"content-type": content_type})
    if charset.strip('"').lower() in ("utf-8", "utf8"):
        assert response.status_code == 200
    else:
        assert_problem(response, UNSUPPORTED_MEDIA_TYPE, "header.content-type")
    assert_still_serving(client)
