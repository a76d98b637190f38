"""Tests of ``unsteady_frames.core``: the numbers, against closed forms and sympy."""
