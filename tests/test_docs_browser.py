"""/docs and /redoc in a real headless Chromium with no network beyond loopback.

Needs Debian's ``chromium`` and Playwright for Python (``scripts/ci_browser.sh``
installs both); skipped without them, except under CI (``CI=true``), where a
missing browser is a failure.  Every request the pages make to anything but
this server is blocked and recorded: the pages must work without them.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import httpx
import pytest
from live_server import live_server

CHROMIUM = Path(os.environ.get("UNSTEADY_FRAMES_CHROMIUM", "/usr/bin/chromium"))
CHROMIUM_ARGS = [
    "--no-sandbox",  # root in CI
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    "--disable-dev-shm-usage",
]
TIMEOUT_MS = 60_000

try:
    from playwright.sync_api import Browser, Page, Route, sync_playwright
except ImportError:  # pragma: no cover - depends on the machine
    sync_playwright = None


def _require_browser() -> None:
    missing = []
    if sync_playwright is None:
        missing.append("playwright (pip install -e '.[browser]')")
    if not CHROMIUM.exists():
        missing.append(f"{CHROMIUM} (apt-get install chromium)")
    if missing:
        message = "browser test needs " + " and ".join(missing)
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)


@pytest.fixture(scope="module")
def base_url() -> Iterator[str]:
    _require_browser()
    with live_server() as server:
        yield server.base_url


@pytest.fixture(scope="module")
def browser(base_url: str) -> Iterator[Browser]:
    assert sync_playwright is not None
    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(
            executable_path=str(CHROMIUM), headless=True, args=CHROMIUM_ARGS
        )
        try:
            yield launched
        finally:
            launched.close()


@pytest.fixture()
def offline_page(browser: Browser, base_url: str) -> Iterator[tuple[Page, list[str]]]:
    """A page that may reach only ``base_url``; the list collects every blocked URL."""
    blocked: list[str] = []
    context = browser.new_context(service_workers="block")
    own = urlsplit(base_url).netloc

    def only_loopback(route: Route) -> None:
        url = route.request.url
        if urlsplit(url).netloc == own or url.startswith(("data:", "blob:")):
            route.continue_()
        else:
            blocked.append(url)
            route.abort()

    context.route("**/*", only_loopback)
    page = context.new_page()
    page.set_default_timeout(TIMEOUT_MS)
    try:
        yield page, blocked
    finally:
        context.close()


def operations(base_url: str) -> set[tuple[str, str]]:
    document: dict[str, Any] = httpx.get(f"{base_url}/openapi.json", timeout=30).json()
    return {
        (method.upper(), path)
        for path, item in document["paths"].items()
        for method in item
        if method in {"get", "post", "put", "patch", "delete"}
    }


def test_swagger_ui_lists_every_operation_and_executes_the_report_example(
    offline_page: tuple[Page, list[str]], base_url: str
) -> None:
    page, blocked = offline_page
    page.goto(f"{base_url}/docs")
    page.wait_for_selector(".opblock-summary-path")
    shown = set()
    for block in page.query_selector_all(".opblock"):
        method = block.query_selector(".opblock-summary-method")
        path = block.query_selector(".opblock-summary-path")
        assert method is not None and path is not None
        shown.add((method.inner_text().strip(), str(path.get_attribute("data-path"))))
    assert shown == operations(base_url)

    analyses = page.locator(".opblock-post").filter(
        has=page.locator('.opblock-summary-path[data-path="/v1/analyses"]')
    )
    analyses.locator(".opblock-summary").first.click()
    analyses.locator("button.try-out__btn").click()
    body = analyses.locator("textarea.body-param__text")
    assert "t*cos(t)" in body.input_value()  # prefilled with the report's example
    analyses.locator("button.execute").click()
    status = analyses.locator(".live-responses-table .response .response-col_status").first
    status.wait_for()
    assert status.inner_text().strip() == "200"
    assert "consistent" in analyses.locator(".live-responses-table").inner_text()
    assert blocked == []


def test_redoc_renders_every_operation(offline_page: tuple[Page, list[str]], base_url: str) -> None:
    page, blocked = offline_page
    page.goto(f"{base_url}/redoc")
    page.wait_for_selector('[data-section-id^="operation/"]')
    sections = page.locator('[data-section-id^="operation/"]')
    assert sections.count() == len(operations(base_url))
    assert "Analyse a MAV trajectory" in page.inner_text("body")
    assert blocked == []
