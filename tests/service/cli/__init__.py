"""Tests of ``unsteady_frames.service.cli``: the console script and its commands."""
