"""The "core as a library" page's script runs and prints what the page says it prints."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "library.md"
SNIPPET = re.compile(
    r"<!-- library-snippet:start -->\n```python\n(?P<code>.*?)```\n\s*prints\s*\n"
    r"```text\n(?P<output>.*?)```\n<!-- library-snippet:end -->",
    re.DOTALL,
)


def test_the_library_page_script_prints_what_the_page_shows(tmp_path: Path) -> None:
    found = SNIPPET.search(PAGE.read_text(encoding="utf-8"))
    assert found, f"{PAGE.relative_to(ROOT)} lost its snippet markers or its output block"
    script = tmp_path / "library_example.py"
    script.write_text(found["code"], encoding="utf-8")
    # As a user runs it: a script of its own, from the repository's root (it reads examples/).
    run = subprocess.run(
        [sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout == found["output"]
