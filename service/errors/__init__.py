"""Errors of the service as RFC 9457 problem details, one job a module.

- :mod:`~service.errors.catalogue`: every problem type (slug, status, title, meaning).
- :mod:`~service.errors.problem`: :class:`ApiProblem` (raise it) and its field errors.
- :mod:`~service.errors.table`: the one table from core errors to problem types.
- :mod:`~service.errors.validation`: pydantic's errors as field paths.
- :mod:`~service.errors.response`: the ``application/problem+json`` response.
- :mod:`~service.errors.handlers`: the app's exception handlers.
- :mod:`~service.errors.examples`: an example body of each type, for the OpenAPI document.

The package itself imports nothing, so that any of them (and :mod:`service.limits`,
which they use) can be imported alone; :mod:`service.problems` gathers the names most
modules need.
"""
