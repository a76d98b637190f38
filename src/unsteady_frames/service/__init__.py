"""The HTTP service over :mod:`unsteady_frames.core` (no maths), one package a concern.

- :mod:`~unsteady_frames.service.cli`: the command line (the server, ``analyze``, ``figure``,
  ``batch``).
- :mod:`~unsteady_frames.service.api`: the app, routes, middleware, OpenAPI document, docs pages.
- :mod:`~unsteady_frames.service.execution`: admission, cost, budget, workers, spooling.
- :mod:`~unsteady_frames.service.inputs`: JSON bodies, uploads, data files.
- :mod:`~unsteady_frames.service.outputs`: JSON, CSV, Arrow, compression, negotiation, figures.
- :mod:`~unsteady_frames.service.schemas`: request and response models.
- :mod:`~unsteady_frames.service.errors`: problem types and the table from core errors to them.
- :mod:`~unsteady_frames.service.ops`: settings, limits, logging, metrics, start-up.

Each package's docstring says what it owns and what it may import.
"""
