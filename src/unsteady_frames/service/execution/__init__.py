"""Running a request's work: admission, cost, budget, worker processes, cancellation, spooling.

Owns the cost estimate (:mod:`~.cost`), admission (:mod:`~.admission`), the governed run
under a budget (:mod:`~.governed`), the two worker pools (:mod:`~.pool`, pebble;
:mod:`~.socket_pool` and :mod:`~.socket_worker`, the light lane), the jobs they run
(:mod:`~.jobs`: compute, then encode) and the workers' warm-up (:mod:`~.warmup`).

May import :mod:`~unsteady_frames.service.outputs`, :mod:`~unsteady_frames.service.compute`,
:mod:`~unsteady_frames.service.inputs`, :mod:`~unsteady_frames.service.schemas`,
:mod:`~unsteady_frames.service.ops`, :mod:`~unsteady_frames.service.errors` and the core;
never the app, the routes or the command line.
"""
