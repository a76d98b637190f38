"""Example request bodies: the report's and a helix, for the docs and the tests."""

from __future__ import annotations

from typing import Any

from unsteady_frames.core.examples import (
    REPORT_MAV,
    REPORT_MOTHERSHIP,
    REPORT_SAMPLES,
    REPORT_TIME_START,
    REPORT_TIME_STOP,
)

REPORT_EXAMPLE: dict[str, Any] = {
    "mothership": {"position": list(REPORT_MOTHERSHIP)},
    "mav": {"position": list(REPORT_MAV)},
    "parameters": {},
    "time": {"start": REPORT_TIME_START, "stop": REPORT_TIME_STOP, "samples": REPORT_SAMPLES},
}
"""The report's example as a request body (``GET /v1/examples/report``)."""

HELIX_EXAMPLE: dict[str, Any] = {
    "mothership": {"position": ["a*cos(t)", "a*sin(t)", "b*t"]},
    "mav": {"position": ["0", "1", "0"]},
    "parameters": {"a": 3.0, "b": 4.0},
    "time": {"start": 0.0, "stop": 6.283185307179586, "samples": 9},
    "include": ["mothership", "consistency"],
}
"""A helix (curvature a/(a^2+b^2), torsion b/(a^2+b^2), speed sqrt(a^2+b^2))."""

ANALYSIS_EXAMPLES: dict[str, dict[str, Any]] = {
    "report": {
        "summary": "The report's example",
        "description": "R = (t cos t, t sin 2t, t), rbar = (cos t, sin 2t, cos 2t), 100 samples.",
        "value": REPORT_EXAMPLE,
    },
    "helix": {
        "summary": "A helix with parameters",
        "description": "Closed form: curvature 3/25, torsion 4/25, speed 5; two groups only.",
        "value": HELIX_EXAMPLE,
    },
}
