"""The service's one logger, ``unsteady_frames`` (its JSON lines: :mod:`service.ops.log_format`)."""

from __future__ import annotations

import logging

logger = logging.getLogger("unsteady_frames")
"""Every module of ``src/unsteady_frames/service/`` logs here."""
