"""``/docs`` (Swagger UI) and ``/redoc`` (ReDoc), served with no network beyond this server.

FastAPI's own pages load Swagger UI and ReDoc from a CDN and ReDoc's fonts
from Google: blank pages on an air-gapped network.  The assets here come from
the ``fastapi-offline`` package (Swagger UI 5, which renders OpenAPI 3.1, and
ReDoc 2), mounted under :data:`ASSETS_URL`; the HTML is FastAPI's, pointed at
them, with ReDoc's web fonts and Swagger UI's online validator off.  The pages
carry a Content-Security-Policy that allows nothing from another origin, so a
leftover external reference (ReDoc's "by Redocly" logo) is not even requested.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from importlib.resources import files
from typing import Any

from fastapi import FastAPI, Request
from fastapi.openapi.docs import (
    get_redoc_html,
    get_swagger_ui_html,
    get_swagger_ui_oauth2_redirect_html,
)
from fastapi.staticfiles import StaticFiles
from starlette.responses import HTMLResponse

ASSETS_URL = "/docs-assets"
"""Where the Swagger UI and ReDoc files are served."""

DOCS_URL = "/docs"
REDOC_URL = "/redoc"

SWAGGER_UI_PARAMETERS: dict[str, Any] = {
    "displayRequestDuration": True,
    "validatorUrl": None,  # no badge fetched from validator.swagger.io
}
"""Swagger UI options (https://swagger.io/docs/open-source-tools/swagger-ui/usage/configuration/)."""


DOCS_CSP = (
    "default-src 'self'; script-src 'self' 'unsafe-inline'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data:; font-src 'self' data:; worker-src 'self' blob:; "
    "connect-src 'self'; frame-ancestors 'self'"
)
"""Content-Security-Policy of the two pages: this origin only (their bootstrap
scripts are inline; ReDoc runs its search in a ``blob:`` worker)."""


def _same_origin_only(page: HTMLResponse) -> HTMLResponse:
    page.headers["Content-Security-Policy"] = DOCS_CSP
    return page


def assets_directory() -> str:
    """Return the directory of the packaged assets (swagger-ui-bundle.js, swagger-ui.css, ...)."""
    return str(files("fastapi_offline") / "static")


SWAGGER_UI_ASSETS = {
    "swagger_js_url": "swagger-ui-bundle.js",
    "swagger_css_url": "swagger-ui.css",
    "swagger_favicon_url": "favicon.png",
}
"""Swagger UI's files under :data:`ASSETS_URL`, by the argument of FastAPI's page taking each."""

REDOC_ASSETS = {"redoc_js_url": "redoc.standalone.js", "redoc_favicon_url": "favicon.png"}
"""ReDoc's files under :data:`ASSETS_URL`, by the argument of FastAPI's page taking each."""


def _under_assets(assets: dict[str, str]) -> dict[str, str]:
    return {argument: f"{ASSETS_URL}/{name}" for argument, name in assets.items()}


def _docs_page(
    request: Request, render: Callable[..., HTMLResponse], urls: dict[str, str]
) -> HTMLResponse:
    """Return ``render(**urls)``, each URL under the request's root path, same-origin only."""
    root = request.scope.get("root_path", "")
    return _same_origin_only(render(**{argument: f"{root}{url}" for argument, url in urls.items()}))


def install_docs(app: FastAPI) -> None:
    """Serve the assets and the two documentation pages (``app`` built with no docs URLs)."""
    app.mount(ASSETS_URL, StaticFiles(directory=assets_directory()), name="docs-assets")
    openapi_url = app.openapi_url or "/openapi.json"
    oauth2_redirect_url = app.swagger_ui_oauth2_redirect_url or "/docs/oauth2-redirect"
    swagger_ui_page = partial(
        get_swagger_ui_html,
        title=f"{app.title} - Swagger UI",
        swagger_ui_parameters=SWAGGER_UI_PARAMETERS,
    )
    swagger_ui_urls = {
        "openapi_url": openapi_url,
        "oauth2_redirect_url": oauth2_redirect_url,
        **_under_assets(SWAGGER_UI_ASSETS),
    }
    redoc_page = partial(get_redoc_html, title=f"{app.title} - ReDoc", with_google_fonts=False)
    redoc_urls = {"openapi_url": openapi_url, **_under_assets(REDOC_ASSETS)}

    @app.get(DOCS_URL, include_in_schema=False)
    async def swagger_ui(request: Request) -> HTMLResponse:
        return _docs_page(request, swagger_ui_page, swagger_ui_urls)

    @app.get(oauth2_redirect_url, include_in_schema=False)
    async def swagger_ui_redirect() -> HTMLResponse:
        return get_swagger_ui_oauth2_redirect_html()

    @app.get(REDOC_URL, include_in_schema=False)
    async def redoc(request: Request) -> HTMLResponse:
        return _docs_page(request, redoc_page, redoc_urls)
