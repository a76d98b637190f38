"""The HTTP service: the FastAPI app, request schemas and routes over :mod:`core` (no maths)."""
