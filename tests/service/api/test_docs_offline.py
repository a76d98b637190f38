"""/docs and /redoc reference nothing but this server (the browser test renders them)."""

from __future__ import annotations

import re

import pytest
from fastapi.testclient import TestClient

from unsteady_frames.service.api.docs_pages import ASSETS_URL

EXTERNAL = re.compile(r"""(?:src|href)\s*=\s*["']?(?:https?:)?//""", re.IGNORECASE)


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
def test_pages_load_only_local_assets(client: TestClient, page: str) -> None:
    response = client.get(page)
    assert response.status_code == 200
    html = response.text
    assert not EXTERNAL.search(html), html
    assert "fonts.googleapis" not in html
    assert "cdn." not in html
    csp = response.headers["content-security-policy"]
    assert "default-src 'self'" in csp
    assert "https:" not in csp
    for asset in re.findall(rf"{ASSETS_URL}/[\w.-]+", html):
        served = client.get(asset)
        assert served.status_code == 200, asset
        assert len(served.content) > 1000, asset


def test_swagger_ui_is_version_5_which_renders_openapi_3_1(client: TestClient) -> None:
    bundle = client.get(f"{ASSETS_URL}/swagger-ui-bundle.js").text
    assert re.search(r'"5\.\d+\.\d+"', bundle)
    assert client.get("/openapi.json").json()["openapi"].startswith("3.1")


def test_swagger_ui_asks_no_online_validator(client: TestClient) -> None:
    assert '"validatorUrl": null' in client.get("/docs").text
