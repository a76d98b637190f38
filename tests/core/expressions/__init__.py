"""Tests of ``unsteady_frames.core.expressions``: the parser and the compiled loops."""
