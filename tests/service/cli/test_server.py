"""The real thing: the console script as a subprocess, a real socket, the core's numbers."""

from __future__ import annotations

import httpx
import numpy as np
import pytest

from live_server import serve
from report_core import core_report, report_times
from unsteady_frames.core.examples import REPORT_SAMPLES

pytestmark = pytest.mark.live


def test_console_script_serves_the_report_example_over_a_socket() -> None:
    with serve() as (base, process):
        with httpx.Client(base_url=base, timeout=30.0) as client:
            example = client.get("/v1/examples/report").json()
            response = client.post("/v1/analyses", json=example)
            csv = client.post("/v1/analyses", json=example, headers={"accept": "text/csv"})
    assert response.status_code == 200, response.text
    assert response.headers["x-request-id"]
    assert "server" not in response.headers
    data = response.json()
    assert csv.status_code == 200
    assert len(csv.text.splitlines()) == 1 + REPORT_SAMPLES

    times, core = report_times(), core_report()
    np.testing.assert_array_equal(data["time"], times)
    np.testing.assert_array_equal(data["mav"]["position"], core.mav.position)
    np.testing.assert_array_equal(data["mav"]["velocity"]["direct"], core.mav.velocity.direct)
    np.testing.assert_array_equal(
        data["mav"]["acceleration"]["transport"], core.mav.acceleration.transport
    )
    np.testing.assert_array_equal(data["mothership"]["curvature"], core.mothership.curvature)
    np.testing.assert_array_equal(data["frame_motion"]["rotation"], core.frame_motion.rotation)
    assert data["consistency"]["consistent"] is True
    assert data["consistency"]["velocity"]["max_rel"] == core.consistency.velocity.max_rel
    assert process.returncode is not None
