"""A client that leaves mid-computation, driven through the ASGI app in process.

:meth:`unsteady_frames.service.execution.governed.Executor.run` runs the work in the request's own
task and a watcher cancels it when the client goes: the worker is killed,
the request ends as 499 (nothing more is sent to the client, the access log
says 499), and the task is usable again for that answer.  A client that stays
gets its answer, with nothing left cancelled.
"""

from __future__ import annotations

import asyncio
import time
from typing import Any

import orjson

from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE


def _expensive(offset: int) -> str:
    """Short, 100 samples (the light lane), seconds to differentiate (issue 8's expression)."""
    return "+".join(f"sin({k}*t)*exp({k}*t)*tan(t+{k})" for k in range(1 + offset, 23 + offset))


SLOW = orjson.dumps(
    {
        "mothership": {"position": [_expensive(0), _expensive(1), _expensive(2)]},
        "mav": {"position": [_expensive(3), _expensive(4), _expensive(5)]},
    }
)


async def _post(app: Any, body: bytes, leave_after_s: float | None) -> list[dict[str, Any]]:
    """POST ``body`` to /v1/analyses; the client leaves after ``leave_after_s`` (None: stays)."""
    scope = {
        "type": "http",
        "asgi": {"version": "3.0"},
        "http_version": "1.1",
        "method": "POST",
        "scheme": "http",
        "path": "/v1/analyses",
        "raw_path": b"/v1/analyses",
        "query_string": b"",
        "root_path": "",
        "headers": [
            (b"host", b"test"),
            (b"content-type", b"application/json"),
            (b"content-length", str(len(body)).encode()),
        ],
        "client": ("127.0.0.1", 1),
        "server": ("127.0.0.1", 80),
        "state": {},
    }
    sent_body = False
    answered = asyncio.Event()
    messages: list[dict[str, Any]] = []

    async def receive() -> dict[str, Any]:
        nonlocal sent_body
        if not sent_body:
            sent_body = True
            return {"type": "http.request", "body": body, "more_body": False}
        if leave_after_s is None:
            await answered.wait()
        else:
            await asyncio.sleep(leave_after_s)
        return {"type": "http.disconnect"}

    async def send(message: dict[str, Any]) -> None:
        messages.append(message)
        if message["type"] == "http.response.body" and not message.get("more_body"):
            answered.set()

    await app(scope, receive, send)
    answered.set()
    return messages


def test_a_client_that_leaves_stops_its_work_and_the_next_request_is_served() -> None:
    app = create_app(Settings(request_timeout_s=30.0))

    async def steps() -> None:
        async with app.router.lifespan_context(app):
            pool = app.state.executor.light_pool
            first = await _post(app, orjson.dumps(REPORT_EXAMPLE), None)
            assert first[0]["status"] == 200
            before = {worker.process.pid for worker in pool._workers}
            started = time.monotonic()
            left = await _post(app, SLOW, 0.3)
            assert time.monotonic() - started < 2.0  # not the seconds of the computation
            assert left[0]["status"] == 499
            assert asyncio.current_task() is not None
            again = await _post(app, orjson.dumps(REPORT_EXAMPLE), None)
            assert again[0]["status"] == 200
            assert orjson.loads(again[1]["body"]) == orjson.loads(first[1]["body"])
            after = {worker.process.pid for worker in pool._workers}
            assert not before & after  # the worker computing for the gone client was killed

    asyncio.run(steps())
