"""Running the service: settings, limits, logging, metrics and process start-up.

May import :mod:`~unsteady_frames.service.errors` and the core.
"""
