"""The report's example (math.md section 1), used by the service, tests and benches."""

from __future__ import annotations

import math

REPORT_MOTHERSHIP: tuple[str, str, str] = ("t*cos(t)", "t*sin(2*t)", "t")
"""R(t), GS components x, y, z."""

REPORT_MAV: tuple[str, str, str] = ("cos(t)", "sin(2*t)", "cos(2*t)")
"""rbar(t), components along the mothership's T, N, B."""

REPORT_TIME_START: float = 0.0
REPORT_TIME_STOP: float = 2.0 * math.pi
REPORT_SAMPLES: int = 100
