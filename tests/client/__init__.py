"""Tests of ``unsteady_frames_client``, the Python client."""
