"""Tests of ``unsteady_frames.service.ops``: settings, logging, metrics, start-up."""
