"""HTTP throughput and latency of the report example against ``/healthz``.

Starts the real server (``create_app()`` plus a ``GET /hello`` route that exists
only here, served by uvicorn with the console script's options) in a
subprocess on a free loopback port, then drives it: for 1, 8 and 32 concurrent
clients, a fixed number of requests to each endpoint, after a short warm-up.
Prints requests/s, p50 and p99 latency, the server's CPU time per request
(its whole process tree: uvicorn and the workers; and uvicorn's process
alone), and the ratio of the report example's requests/s to ``/healthz``'s
(issue 12's target: at least 0.5 at 1 and 8 clients).

    python bench/bench_http.py                  # 300 requests per level, httpx
    python bench/bench_http.py --requests 1000 --clients 1 8 32 64
    python bench/bench_http.py --client ab      # ApacheBench (apt: apache2-utils)

Clients: ``httpx`` (default) is one ``httpx.AsyncClient`` per simulated
client in this process, accepting gzip as httpx does; it costs more CPU per
request than ``/healthz`` costs the server, so on a small machine it is the
bottleneck of the healthz rate.  ``ab`` is ApacheBench, a C client of a few
microseconds per request (keep-alive, no gzip unless ``--gzip``): its rates are
the server's.  The server-CPU ratio (healthz's CPU per request over the
report's) is what the rate ratio tends to when the server, on one core, is
the only limit.

Server settings come from the environment as for ``unsteady-frames``
(``UNSTEADY_FRAMES_ACCESS_LOG=false`` to bench without access logging).
"""

from __future__ import annotations

import argparse
import asyncio
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import psutil
from loopback import HOST, free_port, process_tree, stop, wait_ready

ROOT = Path(__file__).resolve().parents[1]
STARTUP_TIMEOUT = 60.0


def serve(port: int) -> None:
    """Run the server process: the service's app plus ``/hello``, as the console script runs it."""
    sys.path.insert(0, str(ROOT))
    import uvicorn

    from unsteady_frames.service.api.app import create_app
    from unsteady_frames.service.cli.main import server_options
    from unsteady_frames.service.ops.settings import get_settings

    app = create_app()

    @app.get("/hello", tags=["bench"], include_in_schema=False)
    async def hello() -> dict[str, str]:
        return {"message": "hello"}

    uvicorn.run(app, **server_options(get_settings(), HOST, port, workers=1))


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
    server_cpu_s: float = 0.0
    main_cpu_s: float = 0.0
    """The part of ``server_cpu_s`` spent in uvicorn's process (the rest: the workers)."""
    percentiles: dict[float, float] = field(default_factory=dict)
    """Latency percentiles (s) when the client reports them instead of ``latencies``."""

    @property
    def rate(self) -> float:
        """Return the requests per second."""
        return self.requests / self.seconds

    @property
    def cpu_per_request_ms(self) -> float:
        """Return the server's CPU time per request (ms), its whole process tree."""
        return 1e3 * self.server_cpu_s / self.requests

    @property
    def main_cpu_per_request_ms(self) -> float:
        """Return uvicorn's process's CPU time per request (ms)."""
        return 1e3 * self.main_cpu_s / self.requests

    def percentile(self, q: float) -> float:
        """Return the latency (seconds) at quantile ``q`` in [0, 1], nearest rank."""
        if not self.latencies:
            return self.percentiles.get(q, float("nan"))
        ordered = sorted(self.latencies)
        return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]

    @property
    def mean_ms(self) -> float:
        """Return the mean latency (ms); from the rate when the client gave no latencies."""
        if not self.latencies:
            return 1e3 * self.seconds * self.clients / self.requests
        return statistics.fmean(self.latencies) * 1e3


def tree_cpu_seconds(pid: int) -> tuple[float, float]:
    """User plus system CPU of the server's live processes: all of them, and uvicorn's alone.

    The difference is the forkserver's and the workers'.
    """
    total = main = 0.0
    for process in process_tree(pid):
        try:
            times = process.cpu_times()
        except psutil.NoSuchProcess:
            continue
        total += times.user + times.system
        if process.pid == pid:
            main = times.user + times.system
    return total, main


def cpu_since(pid: int, before: tuple[float, float]) -> tuple[float, float]:
    """Return the server's CPU seconds (all processes, uvicorn's) since ``before``."""
    total, main = tree_cpu_seconds(pid)
    return total - before[0], main - before[1]


async def measure_httpx(
    base: str, endpoint: Endpoint, clients: int, requests: int, server_pid: int
) -> Measurement:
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
        before = tree_cpu_seconds(server_pid)
        started = time.perf_counter()
        await asyncio.gather(*(worker(client) for client in pool))
        seconds = time.perf_counter() - started
        cpu, main = cpu_since(server_pid, before)
    finally:
        await asyncio.gather(*(client.aclose() for client in pool))
    return Measurement(endpoint.label, clients, len(latencies), seconds, latencies, cpu, main)


def _ab(base: str, endpoint: Endpoint, clients: int, requests: int, gzip: bool) -> str:
    command = ["ab", "-k", "-q", "-c", str(clients), "-n", str(requests)]
    if gzip:
        command += ["-H", "Accept-Encoding: gzip"]
    with tempfile.NamedTemporaryFile(suffix=".json") as body:
        if endpoint.body is not None:
            body.write(endpoint.body)
            body.flush()
            command += ["-p", body.name, "-T", "application/json"]
        done = subprocess.run(
            [*command, base + endpoint.path], capture_output=True, text=True, check=False
        )
    if done.returncode != 0:
        raise SystemExit(f"ab failed: {done.stderr.strip() or done.stdout[-500:]}")
    return done.stdout


def measure_ab(
    base: str, endpoint: Endpoint, clients: int, requests: int, server_pid: int, gzip: bool
) -> Measurement:
    """Time ``requests`` requests from ApacheBench with ``clients`` keep-alive connections."""
    _ab(base, endpoint, clients, max(2 * clients, 20), gzip)  # warm-up
    before = tree_cpu_seconds(server_pid)
    out = _ab(base, endpoint, clients, requests, gzip)
    cpu, main = cpu_since(server_pid, before)
    failed = re.search(r"Failed requests:\s+(\d+)", out)
    non_2xx = re.search(r"Non-2xx responses:\s+(\d+)", out)
    if (failed and int(failed.group(1))) or non_2xx:
        raise SystemExit(f"{endpoint.path}: ab saw failures\n{out}")
    seconds = float(re.search(r"Time taken for tests:\s+([\d.]+)", out).group(1))  # type: ignore[union-attr]
    percentiles = {
        int(q) / 100: float(ms) / 1e3
        for q, ms in re.findall(r"^\s+(50|99)%\s+(\d+)", out, flags=re.MULTILINE)
    }
    return Measurement(endpoint.label, clients, requests, seconds, [], cpu, main, percentiles)


def main() -> None:
    """Start the server, measure each endpoint at each client count, print the ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=300, help="requests per level")
    parser.add_argument("--clients", type=int, nargs="+", default=[1, 8, 32])
    parser.add_argument("--client", choices=("httpx", "ab"), default="httpx")
    parser.add_argument(
        "--gzip", action="store_true", help="ab: send Accept-Encoding: gzip (httpx always does)"
    )
    parser.add_argument("--serve", type=int, metavar="PORT", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.client == "ab" and shutil.which("ab") is None:
        raise SystemExit("--client ab needs ApacheBench (apt-get install apache2-utils)")
    if args.serve is not None:
        serve(args.serve)
        return

    sys.path.insert(0, str(ROOT))
    import orjson

    from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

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
        Endpoint("healthz", "GET", "/healthz"),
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
        wait_ready(base, process, STARTUP_TIMEOUT)

        def measure(endpoint: Endpoint, clients: int) -> Measurement:
            if args.client == "ab":
                return measure_ab(base, endpoint, clients, args.requests, process.pid, args.gzip)
            return asyncio.run(measure_httpx(base, endpoint, clients, args.requests, process.pid))

        results = {
            (endpoint.label, clients): measure(endpoint, clients)
            for clients in args.clients
            for endpoint in endpoints
        }
    finally:
        stop(process, 10)

    gzip = "gzip" if args.client == "httpx" or args.gzip else "no gzip"
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
        f"Python {platform.python_version()}, 1 uvicorn worker, "
        f"access log {os.environ.get('UNSTEADY_FRAMES_ACCESS_LOG', 'true')}, "
        f"client {args.client} ({gzip}), load average {os.getloadavg()[0]:.1f}"
    )
    print(
        f"{'endpoint':<22}{'clients':>8}{'requests':>10}{'req/s':>10}{'p50 ms':>9}{'p99 ms':>9}"
        f"{'server CPU ms/req':>19}{'of it uvicorn':>15}"
    )
    for (label, clients), m in results.items():
        print(
            f"{label:<22}{clients:>8}{m.requests:>10}{m.rate:>10.0f}"
            f"{1e3 * m.percentile(0.5):>9.2f}{1e3 * m.percentile(0.99):>9.2f}"
            f"{m.cpu_per_request_ms:>19.3f}{m.main_cpu_per_request_ms:>15.3f}"
        )
    print()
    for clients in args.clients:
        health = results[("healthz", clients)]
        for label in ("report example", "report, report only"):
            report = results[(label, clients)]
            print(
                f"clients={clients:<3} {label} / healthz = {report.rate / health.rate:.2f} "
                f"({report.rate:.0f} vs {health.rate:.0f} req/s; mean {report.mean_ms:.2f} ms); "
                f"server CPU ratio {health.cpu_per_request_ms / report.cpu_per_request_ms:.2f}"
            )


if __name__ == "__main__":
    main()
