"""Tests of ``unsteady_frames.core.fitting``: fits of sampled trajectories."""
