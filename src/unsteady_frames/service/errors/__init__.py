"""Errors of the service as RFC 9457 problem details, one job a module.

- :mod:`~unsteady_frames.service.errors.catalogue`: every problem type (slug, status, title,
  meaning).
- :mod:`~unsteady_frames.service.errors.problem`: :class:`ApiProblem` (raise it) and its field
  errors.
- :mod:`~unsteady_frames.service.errors.table`: the one table from core errors to problem types.
- :mod:`~unsteady_frames.service.errors.validation`: pydantic's errors as field paths.
- :mod:`~unsteady_frames.service.errors.response`: the ``application/problem+json`` response.
- :mod:`~unsteady_frames.service.errors.handlers`: the app's exception handlers.
- :mod:`~unsteady_frames.service.api.problem_examples`: an example body of each type, for the
  OpenAPI document.

The package itself imports nothing, so that any of them (and
:mod:`unsteady_frames.service.ops.limits`,
which they use) can be imported alone; :mod:`unsteady_frames.service.errors.problems` gathers the
names most
modules need.
"""
