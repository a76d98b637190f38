"""Tests of ``unsteady_frames.service.execution``: admission, workers, budgets."""
