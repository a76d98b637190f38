"""Tests of the flight-log readers (unsteady_frames.core.logs)."""
