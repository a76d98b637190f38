"""Tests of ``unsteady_frames.service.api``: routes, OpenAPI, the docs pages."""
