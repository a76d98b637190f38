"""The HTTP surface: the app, its routes, middleware, the OpenAPI document and docs pages.

Owns everything that knows about HTTP requests and responses.  May import
every other package of :mod:`unsteady_frames.service`; nothing below imports it.
"""
