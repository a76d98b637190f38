"""The HTTP service over :mod:`unsteady_frames.core` (no maths), one package a concern.

The packages, top to bottom; each imports only the ones below it (the import-linter
contracts in ``pyproject.toml``, checked by ``lint-imports`` in ``.ci/run``):

- :mod:`~unsteady_frames.service.cli`: the command line (the server, ``analyze``, ``figure``,
  ``batch``).
- :mod:`~unsteady_frames.service.api`: the app, routes, middleware, OpenAPI document, docs
  pages, the upload form, the problem handlers.
- :mod:`~unsteady_frames.service.execution`: admission, cost, budget, workers, the jobs they
  run, spooling.
- :mod:`~unsteady_frames.service.outputs`: JSON, CSV, Arrow, compression, negotiation,
  figures.
- :mod:`~unsteady_frames.service.compute`: one request through the core (analysis, errata).
- :mod:`~unsteady_frames.service.inputs`: JSON bodies, uploads, data files, limit checks.
- :mod:`~unsteady_frames.service.schemas`: request and response models.
- :mod:`~unsteady_frames.service.ops`: settings, limits, logging, metrics, refusals, start-up.
- :mod:`~unsteady_frames.service.errors`: problem types and the table from core errors to
  them.

The core never imports the service.  Each package's docstring says what it owns and what
it may import; no package re-exports another module's names.
"""
