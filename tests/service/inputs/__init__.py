"""Tests of ``unsteady_frames.service.inputs``: JSON bodies, uploads, data files."""
