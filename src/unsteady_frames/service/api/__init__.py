"""The HTTP surface: the app, its routes, middleware, the OpenAPI document and docs pages.

Owns everything that knows about HTTP requests and responses: the app
(:mod:`~.app`), the routers (:mod:`~.routes`), the middleware, the FastAPI dependencies,
the upload form (:mod:`~.upload_form`), the problem handlers (:mod:`~.problem_handlers`)
and the problem examples of the OpenAPI document.

May import every package below it (execution, outputs, compute, inputs, schemas, ops,
errors) and the core; only :mod:`unsteady_frames.service.cli` imports it.
"""
