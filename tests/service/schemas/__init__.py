"""Tests of ``unsteady_frames.service.schemas``: the request and response models."""
