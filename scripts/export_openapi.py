"""Write the app's OpenAPI document to ``openapi/openapi.json``.

Run after changing any route or schema, and commit the result::

    python scripts/export_openapi.py          # rewrite the file
    python scripts/export_openapi.py --check  # exit 1 if it is out of date

The document shows the limits in force, so run it without
``UNSTEADY_FRAMES_MAX_*`` variables in the environment (it refuses otherwise).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = ROOT / "openapi" / "openapi.json"
COMMAND = "python scripts/export_openapi.py"


def main() -> int:
    """Write (or, with ``--check``, compare) ``openapi/openapi.json``; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare instead of writing")
    args = parser.parse_args()
    overridden = sorted(k for k in os.environ if k.startswith("UNSTEADY_FRAMES_MAX_"))
    if overridden:
        print(f"unset {', '.join(overridden)} first: the document must show the defaults")
        return 2
    sys.path.insert(0, str(ROOT))
    from unsteady_frames.service.api.app import create_app
    from unsteady_frames.service.api.openapi import openapi_text

    text = openapi_text(create_app())
    if args.check:
        if OUTPUT.exists() and OUTPUT.read_text(encoding="utf-8") == text:
            return 0
        print(f"{OUTPUT.relative_to(ROOT)} is out of date; run: {COMMAND}")
        return 1
    OUTPUT.parent.mkdir(exist_ok=True)
    OUTPUT.write_text(text, encoding="utf-8")
    print(f"wrote {OUTPUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
