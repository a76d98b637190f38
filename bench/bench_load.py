"""Load on loopback: many small clients, then small clients beside maximum-size ones.

Starts ``unsteady-frames`` (the console script, access log off) on a free
127.0.0.1 port for each uvicorn worker count, and runs two bounded phases
against it:

1. ``--clients`` (32) clients POST the report example for ``--duration`` s;
2. ``--small-clients`` (30) clients do the same beside ``--large-clients``
   (2) clients POSTing the report example on ``--samples`` (100 000, the
   default limit) samples, whose 200 MB answers are read and discarded.

Prints per phase and kind: requests, errors (by status), requests/s and
p50/p95/p99 latency; the resident memory of the server's whole process tree
(uvicorn, forkserver, workers) over time, summed RSS and PSS (shared pages
counted once); and the small requests' p99 beside the large ones over their
p99 alone.  Each client has its own keep-alive connection.

    python bench/bench_load.py                       # 60 s phases, 1 and 2 workers
    python bench/bench_load.py --duration 20 --workers 1
"""

from __future__ import annotations

import argparse
import asyncio
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import orjson
import psutil
from loopback import HOST, free_port, process_tree, stop, wait_ready

ROOT = Path(__file__).resolve().parents[1]
STARTUP_TIMEOUT = 90.0
SCRIPT = shutil.which("unsteady-frames") or str(Path(sys.executable).parent / "unsteady-frames")


def tree_memory(pid: int) -> tuple[int, int]:
    """Return (summed RSS, summed PSS) of the process tree, in bytes."""
    rss = pss = 0
    for process in process_tree(pid):
        try:
            info = process.memory_full_info()
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
        rss += info.rss
        pss += getattr(info, "pss", info.rss)
    return rss, pss


class MemorySampler:
    """The tree's memory every ``interval`` s, in a thread: ``samples`` of (s, rss, pss)."""

    def __init__(self, pid: int, interval: float = 0.5) -> None:
        self.pid = pid
        self.interval = interval
        self.samples: list[tuple[float, int, int]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._start = time.monotonic()

    def _run(self) -> None:
        while not self._stop.is_set():
            rss, pss = tree_memory(self.pid)
            self.samples.append((time.monotonic() - self._start, rss, pss))
            self._stop.wait(self.interval)

    def __enter__(self) -> MemorySampler:
        """Start sampling."""
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        """Stop sampling and wait for the thread."""
        self._stop.set()
        self._thread.join()

    def timeline(self, step: float) -> str:
        """Peak RSS per ``step`` seconds, MB."""
        buckets: dict[int, int] = {}
        for at, rss, _ in self.samples:
            key = int(at // step)
            buckets[key] = max(buckets.get(key, 0), rss)
        return " ".join(f"{buckets[k] / 1e6:.0f}" for k in sorted(buckets))

    @property
    def peak(self) -> tuple[int, int]:
        """Return the largest (summed RSS, summed PSS) sampled, in bytes."""
        return (
            max((rss for _, rss, _ in self.samples), default=0),
            max((pss for *_, pss in self.samples), default=0),
        )


@dataclass
class Tally:
    """Latencies (seconds) of the answered requests, and the errors by kind."""

    latencies: list[float] = field(default_factory=list)
    errors: Counter[str] = field(default_factory=Counter)

    def percentile(self, q: float) -> float:
        """Return the latency (seconds) at quantile ``q`` in [0, 1], nearest rank; NaN if none."""
        ordered = sorted(self.latencies)
        if not ordered:
            return float("nan")
        return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


async def client_loop(base: str, body: bytes, until: float, tally: Tally, stream: bool) -> None:
    """Send ``body`` again and again on one connection until ``until``, tallying answers."""
    headers = {"content-type": "application/json"}
    async with httpx.AsyncClient(
        base_url=base, limits=httpx.Limits(max_connections=1), timeout=120.0
    ) as client:
        while time.monotonic() < until:
            started = time.perf_counter()
            try:
                if stream:
                    async with client.stream(
                        "POST", "/v1/analyses", content=body, headers=headers
                    ) as response:
                        async for _ in response.aiter_raw():
                            pass
                else:
                    response = await client.post("/v1/analyses", content=body, headers=headers)
            except httpx.HTTPError as exc:
                tally.errors[type(exc).__name__] += 1
                await asyncio.sleep(0.1)
                continue
            elapsed = time.perf_counter() - started
            if response.status_code == 200:
                tally.latencies.append(elapsed)
            else:
                tally.errors[str(response.status_code)] += 1
                retry = response.headers.get("retry-after")
                await asyncio.sleep(min(float(retry), 2.0) if retry else 0.1)


async def phase(base: str, duration: float, groups: dict[str, tuple[int, bytes, bool]]) -> dict:
    """Run every group's clients for ``duration`` s; the tallies by group name."""
    until = time.monotonic() + duration
    tallies = {name: Tally() for name in groups}
    await asyncio.gather(
        *(
            client_loop(base, body, until, tallies[name], stream)
            for name, (count, body, stream) in groups.items()
            for _ in range(count)
        )
    )
    return tallies


def start_server(workers: int, scratch: str) -> tuple[subprocess.Popen[bytes], str]:
    """Start the console script with ``workers`` workers; return the process and its base URL."""
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("UNSTEADY_FRAMES_")}
    env.update({"UNSTEADY_FRAMES_ACCESS_LOG": "false", "UNSTEADY_FRAMES_LOG_LEVEL": "warning"})
    env.update({k: v for k, v in os.environ.items() if k.startswith("UNSTEADY_FRAMES_")})
    log = open(Path(scratch) / f"server-{workers}.log", "wb")
    process = subprocess.Popen(
        [SCRIPT, "--host", HOST, "--port", str(port), "--workers", str(workers)],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
        cwd=scratch,
    )
    base = f"http://{HOST}:{port}"
    wait_ready(base, process, STARTUP_TIMEOUT, probes=8)  # every uvicorn worker warm
    return process, base


def report(title: str, tallies: dict[str, Tally], duration: float, memory: MemorySampler) -> None:
    """Print one phase's requests, errors, rates and latency percentiles, and its memory."""
    print(f"\n## {title}")
    print(
        f"{'kind':<8}{'requests':>9}{'errors':>8}{'req/s':>8}"
        f"{'p50 ms':>9}{'p95 ms':>9}{'p99 ms':>9}"
    )
    for name, tally in tallies.items():
        errors = sum(tally.errors.values())
        print(
            f"{name:<8}{len(tally.latencies):>9}{errors:>8}{len(tally.latencies) / duration:>8.1f}"
            f"{1e3 * tally.percentile(0.5):>9.1f}{1e3 * tally.percentile(0.95):>9.1f}"
            f"{1e3 * tally.percentile(0.99):>9.1f}"
            + (f"   errors: {dict(tally.errors)}" if errors else "")
        )
    rss, pss = memory.peak
    print(f"peak memory of the process tree: RSS {rss / 1e6:.0f} MB, PSS {pss / 1e6:.0f} MB")
    print(f"RSS over time (peak per 5 s, MB): {memory.timeline(5.0)}")


def main() -> None:
    """Run the load phases for each worker count and print their reports."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0, help="seconds per phase")
    parser.add_argument("--clients", type=int, default=32, help="clients of phase 1")
    parser.add_argument("--small-clients", type=int, default=30)
    parser.add_argument("--large-clients", type=int, default=2)
    parser.add_argument("--samples", type=int, default=100_000, help="samples of a large request")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    if not 0 < args.duration <= 600 or args.clients + args.small_clients > 256:
        raise SystemExit("bounded: at most 600 s per phase and 256 clients")

    sys.path.insert(0, str(ROOT))
    from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

    small = orjson.dumps(REPORT_EXAMPLE)
    large = orjson.dumps(
        {
            **REPORT_EXAMPLE,
            "time": {"start": 0, "stop": 6.283185307179586, "samples": args.samples},
        }
    )
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
        f"Python {platform.python_version()}, {args.duration:g} s per phase, "
        f"load average before: {' '.join(f'{x:.1f}' for x in os.getloadavg())}"
    )
    with tempfile.TemporaryDirectory() as scratch:
        for workers in args.workers:
            process, base = start_server(workers, scratch)
            try:
                print(
                    f"\n# {workers} uvicorn worker(s), "
                    f"server tree {len(list(process_tree(process.pid)))} processes"
                )
                with MemorySampler(process.pid) as memory:
                    alone = asyncio.run(
                        phase(base, args.duration, {"small": (args.clients, small, False)})
                    )
                report(f"{args.clients} small clients", alone, args.duration, memory)
                with MemorySampler(process.pid) as memory:
                    mixed = asyncio.run(
                        phase(
                            base,
                            args.duration,
                            {
                                "small": (args.small_clients, small, False),
                                "large": (args.large_clients, large, True),
                            },
                        )
                    )
                report(
                    f"{args.small_clients} small beside {args.large_clients} clients of "
                    f"{args.samples} samples",
                    mixed,
                    args.duration,
                    memory,
                )
                ratio = mixed["small"].percentile(0.99) / alone["small"].percentile(0.99)
                print(f"small p99 beside large / small p99 alone: {ratio:.2f}")
            finally:
                code = stop(process, 60)
                print(f"SIGTERM: exit status {code}")


if __name__ == "__main__":
    main()
