"""The user guide's table of endpoints names every operation of the OpenAPI document."""

from __future__ import annotations

import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "guide" / "requests.md"
OPENAPI = ROOT / "openapi" / "openapi.json"
OPERATION = re.compile(r"`(?P<method>GET|POST|PUT|PATCH|DELETE) (?P<path>/[^`]*)`")


def test_every_operation_is_in_the_endpoints_table() -> None:
    table = PAGE.read_text(encoding="utf-8").split("## Endpoints", 1)[1].split("\n## ", 1)[0]
    listed = {(m["method"].lower(), m["path"]) for m in OPERATION.finditer(table)}
    paths = json.loads(OPENAPI.read_text(encoding="utf-8"))["paths"]
    operations = {(method, path) for path, item in paths.items() for method in item}
    missing = sorted(operations - listed)
    assert not missing, f"docs/guide/requests.md's Endpoints table lacks {missing}"
