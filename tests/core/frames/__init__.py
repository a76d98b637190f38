"""Tests of ``unsteady_frames.core.frames``: each frame kind and its references."""
