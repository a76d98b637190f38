"""GET /metrics is rendered off the event loop, once a second however many scrape it."""

from __future__ import annotations

import asyncio
import statistics
import threading
import time
from collections.abc import Iterable, Iterator

import httpx
import pytest
from prometheus_client import CollectorRegistry
from prometheus_client.core import GaugeMetricFamily

from live_server import LiveServer
from unsteady_frames.service.ops.metrics import CachedExposition

SCRAPERS = 100
HEALTHZ_BOUND_S = 0.5
"""Most a /healthz beside the scrapers may take past the slowest unloaded one."""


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


@pytest.mark.live
def test_a_hundred_scrapers_do_not_delay_healthz(server: LiveServer) -> None:
    with httpx.Client(base_url=server.base, timeout=30) as client:
        unloaded = [healthz_seconds(client) for _ in range(20)]
        stop = threading.Event()
        statuses: list[int] = []

        def scrape() -> None:
            with httpx.Client(base_url=server.base, timeout=30) as scraper:
                while not stop.is_set():
                    statuses.append(scraper.get("/metrics").status_code)

        scrapers = [threading.Thread(target=scrape) for _ in range(SCRAPERS)]
        for scraper in scrapers:
            scraper.start()
        time.sleep(0.5)
        loaded = [healthz_seconds(client) for _ in range(20)]
        stop.set()
        for scraper in scrapers:
            scraper.join(timeout=30)
        assert statuses
        assert set(statuses) == {200}
        assert len(statuses) > SCRAPERS
        assert max(loaded) < max(unloaded) + HEALTHZ_BOUND_S, (
            f"/healthz beside {SCRAPERS} scrapers: median "
            f"{statistics.median(loaded):.3f} s, max {max(loaded):.3f} s; unloaded max "
            f"{max(unloaded):.3f} s"
        )
        assert healthz_seconds(client) < 5
