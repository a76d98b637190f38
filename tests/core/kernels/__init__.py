"""Tests of ``unsteady_frames.core.kernels``: compiled kernels against the numpy reference."""
