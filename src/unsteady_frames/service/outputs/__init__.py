"""Encoding answers: JSON, CSV, Arrow, compression, content negotiation, figures.

May import :mod:`~unsteady_frames.service.schemas`, :mod:`~unsteady_frames.service.errors`,
:mod:`~unsteady_frames.service.ops` and the core.
"""
