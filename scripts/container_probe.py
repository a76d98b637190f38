"""Check a running Unsteady Frames server from outside, over a real socket.

    python scripts/container_probe.py http://127.0.0.1:8000
    STARTED_AT=$(date +%s.%N) ... python scripts/container_probe.py URL

Used by scripts/container_check.sh against the container.  Waits (bounded)
for /healthz and /readyz and measures start to ready: from ``STARTED_AT``
(the Unix time the container was started, given by the caller), else from
the probe's own start, and prints it beside issue 12's target of 5 s
(``READY_TARGET_S``).  It fails past ``READY_WITHIN_S`` seconds (default
10): a start that hangs or compiles.  That the kernels were loaded from the
disk cache warmed at build time, not compiled, is checked exactly by
scripts/container_check.sh in the server's log; a time limit at the target
itself would fail on this shared machine's load alone (4.69 s has been
measured as built).  Then it POSTs the report's example and checks the answer
(200, the consistency report passed, and the two velocities and
accelerations of the series themselves agree), then /docs and the assets it
references on the server.  Standard library only.  Exit 0, or 1 with the
failures listed.
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
import time
import urllib.error
import urllib.request
from html.parser import HTMLParser
from typing import Any

STARTUP_TIMEOUT_S = 120.0
READY_TARGET_S = 5.0
"""Issue 12's target for start to ready in the container (reported, docs/benchmarks.md)."""
READY_S = float(os.environ.get("READY_WITHIN_S", "10"))
"""Start to ready, at most: twice the target, as a shared machine's load alone can double
the start-up.  ``READY_WITHIN_S`` overrides it."""
POLL_S = 0.05
"""Interval of the probe's requests while it waits: start to ready is measured to it."""
AGREEMENT = 1e-9
"""Largest |transport - direct| / max |direct| accepted for v and a (math.md, 1e-9)."""


def fetch(url: str, body: bytes | None = None, timeout: float = 30.0) -> tuple[int, str, bytes]:
    """(status, content type, body) of a GET, or of a JSON POST when ``body`` is given."""
    headers = {"content-type": "application/json"} if body is not None else {}
    request = urllib.request.Request(url, data=body, headers=headers)
    try:
        with urllib.request.urlopen(request, timeout=timeout) as answer:
            return answer.status, answer.headers.get("content-type", ""), answer.read()
    except urllib.error.HTTPError as error:
        return error.code, error.headers.get("content-type", ""), error.read()


def wait_for(url: str, deadline: float) -> None:
    """Poll ``url`` until it answers 200, or raise at ``deadline`` (monotonic)."""
    last = "no answer"
    while time.monotonic() < deadline:
        try:
            status, _, _ = fetch(url, timeout=2.0)
            if status == 200:
                return
            last = f"status {status}"
        except OSError as error:
            last = str(error)
        time.sleep(POLL_S)
    raise AssertionError(f"{url}: not 200 within {STARTUP_TIMEOUT_S:.0f} s ({last})")


def largest_relative_gap(first: list[Any], second: list[Any]) -> float:
    """max_i |first_i - second_i| / max_i |second_i| over the samples where both are defined."""
    pairs = [(a, b) for a, b in zip(first, second, strict=True) if a is not None and b is not None]
    if not pairs:
        raise AssertionError("no sample where both series are defined")
    gap = max(math.dist(a, b) for a, b in pairs)
    scale = max(math.hypot(*b) for _, b in pairs)
    return gap / scale


def check_report(base: str) -> list[str]:
    """POST the report's example as a user would; return the failures as sentences."""
    status, _, example = fetch(f"{base}/v1/examples/report")
    if status != 200:
        return [f"GET /v1/examples/report: {status}"]
    status, content_type, raw = fetch(f"{base}/v1/analyses", body=example, timeout=60.0)
    if status != 200 or not content_type.startswith("application/json"):
        return [f"POST /v1/analyses: {status} {content_type}: {raw[:300]!r}"]
    answer = json.loads(raw)
    failures = []
    samples = json.loads(example).get("time", {}).get("samples", 100)
    if len(answer["time"]) != samples:
        failures.append(f"{len(answer['time'])} samples, asked for {samples}")
    consistency = answer["consistency"]
    if consistency.get("consistent") is not True:
        failures.append(f"consistency report not consistent: {consistency}")
    for quantity in ("velocity", "acceleration"):
        series = answer["mav"][quantity]
        gap = largest_relative_gap(series["transport"], series["direct"])
        reported = consistency[quantity]["max_rel"]
        print(f"  {quantity}: transport vs direct {gap:.2e} (reported max_rel {reported:.2e})")
        if not (gap <= AGREEMENT and reported <= AGREEMENT):
            failures.append(f"{quantity}: series differ by {gap:.3e}, report says {reported:.3e}")
    return failures


class _References(HTMLParser):
    """Collects the ``src`` and ``href`` attributes of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.urls: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.urls += [v for k, v in attrs if k in ("src", "href") and v]


def check_docs(base: str) -> list[str]:
    """Check that /docs answers a Swagger UI page whose assets all come from the server.

    Every asset is loaded from the server itself (offline), and each answers 200.
    """
    status, content_type, raw = fetch(f"{base}/docs")
    page = raw.decode("utf-8", "replace")
    if status != 200 or "text/html" not in content_type or "swagger" not in page.lower():
        return [f"GET /docs: {status} {content_type}"]
    parser = _References()
    parser.feed(page)
    urls = parser.urls + re.findall(r"""url:\s*['"]([^'"]+)['"]""", page)
    failures = []
    for url in urls:
        if re.match(r"^[a-z]+://", url) and not url.startswith(base + "/"):
            print(f"  /docs loads {url} from another host (not offline)")
            failures.append(f"/docs loads {url} from another host: not offline")
            continue
        status, _, _ = fetch(url if url.startswith("http") else base + "/" + url.lstrip("/"))
        print(f"  /docs asset {url}: {status}")
        if status != 200:
            failures.append(f"/docs asset {url}: {status}")
    return failures


def main(argv: list[str]) -> int:
    """Wait for the container at ``argv[1]``, check it; return 0 if every check passed."""
    base = argv[1].rstrip("/") if len(argv) > 1 else "http://127.0.0.1:8000"
    given = os.environ.get("STARTED_AT")
    started = float(given) if given else time.time()
    since = "the container started" if given else "the probe started"
    deadline = time.monotonic() + STARTUP_TIMEOUT_S
    wait_for(f"{base}/healthz", deadline)
    print(f"{base}/healthz: 200, {time.time() - started:.2f} s after {since}")
    wait_for(f"{base}/readyz", deadline)
    ready = time.time() - started
    verdict = "within" if ready <= READY_TARGET_S else "over"
    print(
        f"{base}/readyz: 200, start to ready {ready:.2f} s after {since} ({verdict} the "
        f"{READY_TARGET_S:g} s target; limit {READY_S:g} s)"
    )
    failures = check_report(base) + check_docs(base)
    if ready > READY_S:
        failures.append(f"start to ready {ready:.2f} s, more than READY_WITHIN_S = {READY_S:g} s")
    for failure in failures:
        print(f"FAILED: {failure}", file=sys.stderr)
    print("probe: " + ("failed" if failures else "report example and /docs ok"))
    return 1 if failures else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
