"""Shared fixtures of the tests (the service's app, the core's two backends), and hypothesis.

``HYPOTHESIS_PROFILE=ci`` (as ``.ci/run`` sets it) loads hypothesis's
built-in ``ci`` profile: derandomized, so a CI run draws the same examples
every time and fails only on a change; plain runs draw new ones.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator

import pytest
from fastapi.testclient import TestClient
from hypothesis import settings

from unsteady_frames.core import kernels
from unsteady_frames.service.api.app import create_app

if os.environ.get("HYPOTHESIS_PROFILE"):
    settings.load_profile(os.environ["HYPOTHESIS_PROFILE"])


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


@pytest.fixture(scope="module", params=["numba", "numpy"])
def kernels_backend(request: pytest.FixtureRequest) -> Iterator[str]:
    """Run a module's tests on each backend: the compiled kernels, then their numpy reference.

    The numpy reference is the fallback the service runs without numba; the
    closed forms and sympy derivations check it on its own, not only against the
    kernels (tests/core/kernels/test_kernels.py).  Skips the numba run where numba is missing or
    ``UNSTEADY_FRAMES_KERNELS=numpy`` asks for the reference alone.
    """
    backend: str = request.param
    if backend == "numba" and kernels.backend() != "numba":
        pytest.skip("the numba kernels are not in use")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv(kernels.BACKEND_VARIABLE, backend)
        yield backend
