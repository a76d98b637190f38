"""Answer sizes and times with and without compression, for JSON, CSV and Arrow.

Part 1, over HTTP: the console script on a free loopback port (access log
off), the report's example at 100 and at 100 000 samples, each media type
with ``Accept-Encoding: identity`` and ``gzip``.  Bytes are those on the wire
(the client does not decompress); times are the client's wall time to the
last byte, best of ``--repeat`` runs (one run at 100 000 samples).

Part 2, in process: the 100 000-sample JSON answer compressed by zlib at
levels 1, 6 and 9 (the middleware uses
``unsteady_frames.service.outputs.compression.GZIP_LEVEL``) and, if the
``zstandard`` package is installed (it is not a dependency), by zstd at
levels 1 and 3, as sizes and as ratios to the time of encoding the JSON.

    python bench/bench_compression.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
import zlib
from pathlib import Path
from typing import Any

import httpx
from loopback import HOST, free_port, stop, wait_ready

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from unsteady_frames.service.outputs.compression import GZIP_LEVEL  # noqa: E402
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE  # noqa: E402

SCRIPT = Path(sys.executable).parent / "unsteady-frames"
MEDIA = {
    "JSON": "application/json",
    "CSV": "text/csv",
    "Arrow": "application/vnd.apache.arrow.stream",
}


def body(samples: int) -> dict[str, Any]:
    """Return the report's example on ``samples`` equally spaced times over [0, 2 pi]."""
    return {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 6.283185307179586, "samples": samples}}


def fetch(
    client: httpx.Client, payload: dict[str, Any], accept: str, encoding: str
) -> tuple[int, float]:
    """(bytes on the wire, seconds to the last byte) of one POST /v1/analyses."""
    started = time.perf_counter()
    size = 0
    headers = {"accept": accept, "accept-encoding": encoding}
    with client.stream("POST", "/v1/analyses", json=payload, headers=headers) as response:
        response.raise_for_status()
        got = response.headers.get("content-encoding", "identity")
        assert got == encoding or (encoding == "gzip" and got == "identity"), got
        for chunk in response.iter_raw():
            size += len(chunk)
    return size, time.perf_counter() - started


def http_table(base: str, repeat: int) -> None:
    """Print bytes and time of each media type and encoding over HTTP, relative to JSON."""
    print("| samples | media type | encoding | bytes | ms | bytes / JSON | time / JSON |")
    print("|---:|---|---|---:|---:|---:|---:|")
    with httpx.Client(base_url=base, timeout=600.0) as client:
        for samples, runs in ((100, repeat), (100_000, 1)):
            payload = body(samples)
            fetch(client, payload, MEDIA["JSON"], "identity")  # warm the compile cache
            reference: tuple[int, float] | None = None
            for name, media in MEDIA.items():
                for encoding in ("identity", "gzip"):
                    results = [fetch(client, payload, media, encoding) for _ in range(runs)]
                    size = results[0][0]
                    seconds = min(r[1] for r in results)
                    if reference is None:
                        reference = (size, seconds)
                    print(
                        f"| {samples:,} | {name} | {encoding} | {size:,} | {seconds * 1e3:.0f} | "
                        f"{size / reference[0]:.2f} | {seconds / reference[1]:.2f} |".replace(
                            ",", " "
                        )
                    )


def in_process_table() -> None:
    """Print the JSON of 100 000 samples, encoded in process, and each codec's size and time."""
    from unsteady_frames.service.compute.analysis import run_analysis
    from unsteady_frames.service.ops.settings import Settings
    from unsteady_frames.service.outputs.to_json import analysis_json
    from unsteady_frames.service.schemas.requests import AnalysisRequest

    request = AnalysisRequest.model_validate(body(100_000))
    result = run_analysis(request, Settings())
    started = time.perf_counter()
    encoded = analysis_json(result, request.include, result.fits)
    encode_s = time.perf_counter() - started
    size = f"{len(encoded):,}".replace(",", " ")
    print(f"\nJSON of 100 000 samples: {size} bytes, encoded in {encode_s * 1e3:.0f} ms\n")
    print("| codec | bytes | ratio to JSON | ms | time / JSON encoding |")
    print("|---|---:|---:|---:|---:|")
    codecs: list[tuple[str, Any]] = [
        (
            f"gzip {level}" + (" (the middleware's)" if level == GZIP_LEVEL else ""),
            lambda d, lv=level: zlib.compress(d, lv),
        )
        for level in (1, 6, 9)
    ]
    try:
        import zstandard

        codecs += [
            (f"zstd {level}", lambda d, lv=level: zstandard.ZstdCompressor(level=lv).compress(d))
            for level in (1, 3)
        ]
    except ImportError:
        print("(zstandard not installed: zstd rows left out)")
    for name, compress in codecs:
        started = time.perf_counter()
        packed = compress(encoded)
        seconds = time.perf_counter() - started
        packed_size = f"{len(packed):,}".replace(",", " ")
        print(
            f"| {name} | {packed_size} | {len(packed) / len(encoded):.3f} | "
            f"{seconds * 1e3:.0f} | {seconds / encode_s:.1f} |"
        )


def main() -> None:
    """Start the server, print both tables, stop the server."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per row at 100 samples")
    args = parser.parse_args()
    machine = platform.processor() or platform.machine()
    print(f"{machine}, {os.cpu_count()} cores, Python {platform.python_version()}\n")
    port = free_port()
    base = f"http://{HOST}:{port}"
    env = {k: v for k, v in os.environ.items() if not k.startswith("UNSTEADY_FRAMES_")}
    env["UNSTEADY_FRAMES_ACCESS_LOG"] = "false"
    process = subprocess.Popen(
        [str(SCRIPT), "--host", HOST, "--port", str(port)], env=env, stdout=subprocess.DEVNULL
    )
    try:
        wait_ready(base, process, 60)
        http_table(base, args.repeat)
    finally:
        stop(process, 30)
    in_process_table()


if __name__ == "__main__":
    main()
