"""The preamble every pure ASGI middleware of the service shares.

A middleware here sees HTTP requests only: lifespan and websocket scopes go
straight to the wrapped app, and a subclass answers the HTTP ones in
:meth:`HttpMiddleware.serve`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

from starlette.types import ASGIApp, Receive, Scope, Send


class HttpMiddleware(ABC):
    """Wrap ``app``, passing every scope but ``http`` straight through to it."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Hand a non-HTTP scope to the app unchanged; serve an HTTP one with :meth:`serve`."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        await self.serve(scope, receive, send)

    @abstractmethod
    async def serve(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Answer one HTTP request (``scope["type"] == "http"``)."""
