"""The request and response models: what a body may hold and what an answer documents.

Owns the pydantic models of a request (:mod:`~.requests`, built from :mod:`~.bodies`,
:mod:`~.fit_options`, :mod:`~.time_grid`, :mod:`~.frames`; the upload's ``sources`` in
:mod:`~.log_sources`), their examples
(:mod:`~.examples`), the translation of their validation errors into field paths
(:mod:`~.validation`), and the response models the OpenAPI document shows
(:mod:`~.responses`, built from :mod:`~.series`, :mod:`~.consistency`, :mod:`~.fits`,
:mod:`~.json_types`; the errata's in :mod:`~.errata`).

May import :mod:`unsteady_frames.service.ops` (settings, limits),
:mod:`unsteady_frames.service.errors` and the core; nothing above (the ``layers`` contract in
``pyproject.toml``).  The package itself imports nothing: import each name from the
module that defines it.
"""
