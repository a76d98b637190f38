"""Running a request's work: admission, cost, budget, worker processes, cancellation, spooling.

May import :mod:`~unsteady_frames.service.inputs`, :mod:`~unsteady_frames.service.outputs`,
:mod:`~unsteady_frames.service.schemas`, :mod:`~unsteady_frames.service.errors`,
:mod:`~unsteady_frames.service.ops` and the core; never the app or the routes.
"""
