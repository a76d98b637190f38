"""Shared fixtures of the service tests."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator

import pytest
from fastapi.testclient import TestClient

from service.app import create_app


def _wait_ready(client: TestClient, timeout: float = 30.0) -> None:
    """Poll /readyz until the warm-up analysis is done (bounded)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if client.get("/readyz").status_code == 200:
            return
        time.sleep(0.05)
    raise AssertionError(f"/readyz not 200 within {timeout} s")


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    """Yield the app with default settings, lifespan run (one per test module)."""
    with TestClient(create_app(), raise_server_exceptions=False) as test_client:
        yield test_client


@pytest.fixture(scope="session")
def wait_ready() -> Callable[[TestClient], None]:
    """``wait_ready(client)``: poll /readyz until 200 (30 s at most)."""
    return _wait_ready
