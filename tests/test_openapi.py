"""The committed OpenAPI document is the app's (never edited by hand)."""

from __future__ import annotations

import os
from pathlib import Path

from service.app import create_app
from service.openapi_doc import openapi_text

COMMITTED = Path(__file__).resolve().parents[1] / "openapi" / "openapi.json"
COMMAND = "python scripts/export_openapi.py"


def test_committed_openapi_document_matches_the_app() -> None:
    overridden = sorted(k for k in os.environ if k.startswith("UNSTEADY_FRAMES_MAX_"))
    generated = openapi_text(create_app())
    committed = COMMITTED.read_text(encoding="utf-8") if COMMITTED.exists() else ""
    assert committed == generated, (
        f"openapi/openapi.json differs from the app's document; regenerate it with "
        f"`{COMMAND}` and commit it"
        + (f" (and unset {', '.join(overridden)}, which change the limits)" if overridden else "")
    )
