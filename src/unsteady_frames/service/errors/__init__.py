"""Errors of the service as RFC 9457 problem details, one job a module.

- :mod:`~unsteady_frames.service.errors.catalogue`: every problem type (slug, status, title,
  meaning).
- :mod:`~unsteady_frames.service.errors.problem`: :class:`ApiProblem` (raise it) and its
  field errors.
- :mod:`~unsteady_frames.service.errors.table`: the one table from core errors to problem
  types.
- :mod:`~unsteady_frames.service.errors.response`: the ``application/problem+json``
  response.

Elsewhere: the app's exception handlers in :mod:`unsteady_frames.service.api.problem_handlers`,
an example body of each type in :mod:`unsteady_frames.service.api.problem_examples`, pydantic's
errors as field paths in :mod:`unsteady_frames.service.schemas.validation`.

The bottom layer: may import only the core (and, inside, only downwards to the catalogue).
The package itself imports nothing: import each name from the module that defines it.
"""
