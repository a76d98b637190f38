"""GET /metrics is rendered off the event loop, once a second however many scrape it."""

from __future__ import annotations

import asyncio
import json
import statistics
import subprocess
import sys
import time
from collections.abc import Iterable, Iterator

import httpx
import pytest
from prometheus_client import CollectorRegistry
from prometheus_client.core import GaugeMetricFamily

from live_server import LiveServer
from unsteady_frames.service.ops.metrics import CachedExposition

SCRAPERS = 100
HEALTHZ_BOUND_S = 0.25
"""Most the median /healthz beside the scrapers may take past the unloaded median."""
HEALTHZ_MAX_S = 1.0
"""Most any /healthz beside the scrapers may take (issue 23 measured 1.3 to 4 s)."""


class SlowCollector:
    """A collector that takes 50 ms and counts how often it was asked."""

    def __init__(self) -> None:
        self.collections = 0

    def collect(self) -> Iterable[GaugeMetricFamily]:
        self.collections += 1
        time.sleep(0.05)
        yield GaugeMetricFamily("renders", "Times rendered.", value=self.collections)


@pytest.fixture
def slow() -> tuple[SlowCollector, CachedExposition]:
    collector = SlowCollector()
    registry = CollectorRegistry()
    registry.register(collector)
    return collector, CachedExposition(registry, max_age_s=1.0)


def test_concurrent_scrapes_share_one_render_and_the_loop_runs_meanwhile(
    slow: tuple[SlowCollector, CachedExposition],
) -> None:
    collector, exposition = slow

    async def scrape_while_ticking() -> tuple[list[bytes], int]:
        ticks = 0

        async def tick() -> None:
            nonlocal ticks
            while True:
                await asyncio.sleep(0.005)
                ticks += 1

        ticker = asyncio.create_task(tick())
        pages = await asyncio.gather(*(exposition.page() for _ in range(SCRAPERS)))
        ticker.cancel()
        return pages, ticks

    pages, ticks = asyncio.run(scrape_while_ticking())
    assert collector.collections == 1
    assert len(set(pages)) == 1
    assert b"renders 1.0" in pages[0]
    assert ticks >= 3  # the 50 ms render ran in a thread, the loop went on


def test_the_page_is_rendered_again_once_a_second_old(
    slow: tuple[SlowCollector, CachedExposition],
) -> None:
    collector, exposition = slow
    first = asyncio.run(exposition.page())
    assert asyncio.run(exposition.page()) == first
    time.sleep(1.05)
    assert b"renders 2.0" in asyncio.run(exposition.page())
    assert collector.collections == 2


@pytest.fixture(scope="module")
def server() -> Iterator[LiveServer]:
    with LiveServer() as live:
        yield live


def healthz_seconds(client: httpx.Client) -> float:
    started = time.perf_counter()
    assert client.get("/healthz").status_code == 200
    return time.perf_counter() - started


SCRAPER_SCRIPT = """
import asyncio, json, sys, time
import httpx

async def main(base, scrapers, seconds):
    statuses = []
    deadline = time.monotonic() + seconds
    async with httpx.AsyncClient(base_url=base, timeout=30,
                                 limits=httpx.Limits(max_connections=scrapers)) as client:
        async def scrape():
            while time.monotonic() < deadline:
                statuses.append((await client.get("/metrics")).status_code)
        await asyncio.gather(*(scrape() for _ in range(scrapers)))
    print(json.dumps(statuses))

asyncio.run(main(sys.argv[1], int(sys.argv[2]), float(sys.argv[3])))
"""
"""Scrape ``/metrics`` with N concurrent clients for S seconds; print the statuses (JSON)."""


@pytest.mark.live
def test_a_hundred_scrapers_do_not_delay_healthz(server: LiveServer) -> None:
    with httpx.Client(base_url=server.base, timeout=30) as client:
        unloaded = [healthz_seconds(client) for _ in range(20)]
        scrapers = subprocess.Popen(  # another process: its clients do not share our GIL
            [sys.executable, "-c", SCRAPER_SCRIPT, server.base, str(SCRAPERS), "5"],
            stdout=subprocess.PIPE,
        )
        time.sleep(1.5)
        loaded = []
        for _ in range(20):
            loaded.append(healthz_seconds(client))
            time.sleep(0.1)
        output, _ = scrapers.communicate(timeout=60)
        statuses = json.loads(output)
        assert set(statuses) == {200}
        assert len(statuses) > SCRAPERS
        summary = (
            f"/healthz beside {SCRAPERS} scrapers ({len(statuses)} scrapes): median "
            f"{statistics.median(loaded):.3f} s, max {max(loaded):.3f} s; unloaded median "
            f"{statistics.median(unloaded):.3f} s"
        )
        assert statistics.median(loaded) < statistics.median(unloaded) + HEALTHZ_BOUND_S, summary
        assert max(loaded) < HEALTHZ_MAX_S, summary
