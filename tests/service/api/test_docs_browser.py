"""/docs, /redoc and CORS in a real headless Chromium with no network beyond loopback.

Needs Debian's ``chromium`` and Playwright for Python (``scripts/ci_browser.sh``
installs both); skipped without them, except under CI (``CI=true``), where a
missing browser is a failure.  Every request the pages make to anything but
this server is blocked and recorded: the pages must work without them.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import httpx
import pytest

from live_server import serve

pytestmark = pytest.mark.browser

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
    with serve() as (base, _):
        yield base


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


@pytest.fixture
def offline_page(browser: Browser, base_url: str) -> Iterator[tuple[Page, list[str]]]:
    """Open a page that may reach only ``base_url``; the list collects every blocked URL."""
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
        assert method is not None
        assert path is not None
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


APP_PAGE = "<!doctype html><title>another origin</title><p>app</p>"
CALL_API = """async (api) => {
    const example = await (await fetch(api + "/v1/examples/report")).json();
    const response = await fetch(api + "/v1/analyses", {
        method: "POST",
        headers: {"Content-Type": "application/json"},
        body: JSON.stringify(example),
    });
    const data = await response.json();
    return {status: response.status, consistent: data.consistency.consistent,
            requestId: response.headers.get("X-Request-ID")};
}"""


class _AppPage(BaseHTTPRequestHandler):
    def do_GET(self) -> None:  # the name http.server calls
        body = APP_PAGE.encode()
        self.send_response(200)
        self.send_header("Content-Type", "text/html")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, format: str, *args: Any) -> None:  # quiet
        pass


@pytest.fixture(scope="module")
def app_origin() -> Iterator[str]:
    """Another origin on loopback (a second port) serving a blank app page.

    Served for real: Chromium's local-network rules let only a loopback page
    call a loopback API, so a page Playwright fulfils itself would be refused
    for another reason than CORS.
    """
    server = ThreadingHTTPServer(("127.0.0.1", 0), _AppPage)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


def _page_on(browser: Browser, origin: str) -> Page:
    page = browser.new_context(service_workers="block").new_page()
    page.set_default_timeout(TIMEOUT_MS)
    page.goto(f"{origin}/app.html")
    return page


def test_a_page_on_an_allowed_origin_calls_the_api_and_others_cannot(
    browser: Browser, base_url: str, app_origin: str
) -> None:
    with serve({"UNSTEADY_FRAMES_CORS_ORIGINS": app_origin}) as (allowing, _):
        page = _page_on(browser, app_origin)
        try:
            answer = page.evaluate(CALL_API, allowing)  # preflighted: JSON body
        finally:
            page.context.close()
    assert answer["status"] == 200
    assert answer["consistent"] is True
    assert answer["requestId"]  # exposed to the page

    page = _page_on(browser, app_origin)
    console: list[str] = []
    page.on("console", lambda message: console.append(message.text))
    try:
        with pytest.raises(Exception, match="Failed to fetch"):
            page.evaluate(CALL_API, base_url)  # the default server sends no CORS headers
    finally:
        page.context.close()
    assert any("Access-Control-Allow-Origin" in line for line in console), console
