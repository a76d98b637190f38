"""HTTP throughput and latency of the report example against a hello-world endpoint.

Starts the real server (``create_app()`` plus a ``GET /hello`` route that exists
only here, served by uvicorn with the console script's options) in a
subprocess on a free loopback port, then drives it with httpx from this
process: for 1, 8 and 32 concurrent clients, a fixed number of requests to
each endpoint, after a short warm-up.  Prints requests/s, p50 and p99 latency,
and the analysis/hello-world ratio of requests/s.

    python bench/bench_http.py                  # 300 requests per level
    python bench/bench_http.py --requests 1000 --clients 1 8 32 64

Server settings come from the environment as for ``unsteady-frames``
(``UNSTEADY_FRAMES_ACCESS_LOG=false`` to bench without access logging).  The
client shares the machine: on a small one its own CPU use lowers both rates.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import platform
import socket
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
HOST = "127.0.0.1"
STARTUP_TIMEOUT = 60.0


def serve(port: int) -> None:
    """Run the server process: the service's app plus ``/hello``, as the console script runs it."""
    sys.path.insert(0, str(ROOT))
    import uvicorn

    from service.app import create_app
    from service.cli import server_options
    from service.settings import get_settings

    app = create_app()

    @app.get("/hello", tags=["bench"], include_in_schema=False)
    async def hello() -> dict[str, str]:
        return {"message": "hello"}

    uvicorn.run(app, **server_options(get_settings(), HOST, port, workers=1))


def free_port() -> int:
    """Return a free TCP port on the loopback interface."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind((HOST, 0))
        return int(probe.getsockname()[1])


def wait_ready(base: str, process: subprocess.Popen[bytes]) -> None:
    """Wait until the server at ``base`` is ready; exit if it dies or takes too long."""
    deadline = time.monotonic() + STARTUP_TIMEOUT
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise SystemExit(f"server exited with {process.returncode}")
        try:
            if httpx.get(f"{base}/readyz", timeout=1.0).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    raise SystemExit(f"server not ready within {STARTUP_TIMEOUT} s")


@dataclass(frozen=True)
class Endpoint:
    """One endpoint to load: a label, the method and path, the body (None for a GET)."""

    label: str
    method: str
    path: str
    body: bytes | None = None


@dataclass(frozen=True)
class Measurement:
    """The requests of one endpoint at one client count: duration and latencies in seconds."""

    endpoint: str
    clients: int
    requests: int
    seconds: float
    latencies: list[float]

    @property
    def rate(self) -> float:
        """Return the requests per second."""
        return self.requests / self.seconds

    def percentile(self, q: float) -> float:
        """Return the latency (seconds) at quantile ``q`` in [0, 1], nearest rank."""
        ordered = sorted(self.latencies)
        return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


async def measure(base: str, endpoint: Endpoint, clients: int, requests: int) -> Measurement:
    """Time ``requests`` requests from ``clients`` concurrent keep-alive connections.

    Each simulated client has its own ``httpx.AsyncClient`` with one
    connection: one shared pool of many connections costs the client more CPU
    than the hello-world endpoint costs the server.
    """
    headers = {"content-type": "application/json"} if endpoint.body else {}
    latencies: list[float] = []
    remaining = requests
    pool = [
        httpx.AsyncClient(base_url=base, limits=httpx.Limits(max_connections=1), timeout=60.0)
        for _ in range(clients)
    ]

    async def one(client: httpx.AsyncClient) -> float:
        started = time.perf_counter()
        response = await client.request(
            endpoint.method, endpoint.path, content=endpoint.body, headers=headers
        )
        elapsed = time.perf_counter() - started
        if response.status_code != 200:
            raise SystemExit(f"{endpoint.path}: {response.status_code} {response.text[:200]}")
        return elapsed

    async def worker(client: httpx.AsyncClient) -> None:
        nonlocal remaining
        while remaining > 0:
            remaining -= 1
            latencies.append(await one(client))

    try:
        await asyncio.gather(*(one(client) for client in pool for _ in range(2)))  # warm-up
        started = time.perf_counter()
        await asyncio.gather(*(worker(client) for client in pool))
        seconds = time.perf_counter() - started
    finally:
        await asyncio.gather(*(client.aclose() for client in pool))
    return Measurement(endpoint.label, clients, len(latencies), seconds, latencies)


def main() -> None:
    """Start the server, measure each endpoint at each client count, print the ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=300, help="requests per level")
    parser.add_argument("--clients", type=int, nargs="+", default=[1, 8, 32])
    parser.add_argument("--serve", type=int, metavar="PORT", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.serve is not None:
        serve(args.serve)
        return

    sys.path.insert(0, str(ROOT))
    import orjson

    from service.schemas import REPORT_EXAMPLE

    port = free_port()
    base = f"http://{HOST}:{port}"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen(
        [sys.executable, __file__, "--serve", str(port)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    endpoints = [
        Endpoint("hello-world", "GET", "/hello"),
        Endpoint("report example", "POST", "/v1/analyses", orjson.dumps(REPORT_EXAMPLE)),
        # The same analysis answering only its report: the computation without the
        # 185 kB of series, which the client has to receive and parse.
        Endpoint(
            "report, report only",
            "POST",
            "/v1/analyses",
            orjson.dumps({**REPORT_EXAMPLE, "include": ["consistency"]}),
        ),
    ]
    try:
        wait_ready(base, process)
        results = {
            (endpoint.label, clients): asyncio.run(measure(base, endpoint, clients, args.requests))
            for clients in args.clients
            for endpoint in endpoints
        }
    finally:
        process.terminate()
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()

    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
        f"Python {platform.python_version()}, 1 uvicorn worker, "
        f"access log {os.environ.get('UNSTEADY_FRAMES_ACCESS_LOG', 'true')}"
    )
    print(f"{'endpoint':<22}{'clients':>8}{'requests':>10}{'req/s':>10}{'p50 ms':>9}{'p99 ms':>9}")
    for (label, clients), m in results.items():
        print(
            f"{label:<22}{clients:>8}{m.requests:>10}{m.rate:>10.0f}"
            f"{1e3 * m.percentile(0.5):>9.2f}{1e3 * m.percentile(0.99):>9.2f}"
        )
    print()
    for clients in args.clients:
        hello = results[("hello-world", clients)]
        for label in ("report example", "report, report only"):
            report = results[(label, clients)]
            mean = statistics.fmean(report.latencies) * 1e3
            print(
                f"clients={clients:<3} {label} / hello-world = {report.rate / hello.rate:.2f} "
                f"({report.rate:.0f} vs {hello.rate:.0f} req/s; mean {mean:.2f} ms)"
            )


if __name__ == "__main__":
    main()
