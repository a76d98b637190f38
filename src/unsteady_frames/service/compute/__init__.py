"""One validated request through the core: no HTTP, no worker processes, no maths of its own.

Owns :func:`~.analysis.run_analysis` (the request's bodies as trajectories, the core's
analysis, each core error named by its request field) and :func:`~.errata.run_errata` (the
same with the report's formulas beside it).  The jobs of
:mod:`unsteady_frames.service.execution` call them in worker processes.

May import :mod:`~unsteady_frames.service.inputs`, :mod:`~unsteady_frames.service.schemas`,
:mod:`~unsteady_frames.service.ops`, :mod:`~unsteady_frames.service.errors` and the core.
"""
