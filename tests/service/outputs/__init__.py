"""Tests of ``unsteady_frames.service.outputs``: JSON, CSV, Arrow, figures."""
