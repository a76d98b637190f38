"""What users send, turned into validated requests: JSON bodies, uploads, data files.

May import :mod:`~unsteady_frames.service.schemas`, :mod:`~unsteady_frames.service.errors`,
:mod:`~unsteady_frames.service.ops` and the core; never the app or the routes.
"""
