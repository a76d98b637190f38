"""examples/notebook.ipynb is committed without outputs (CI executes it: scripts/ci_notebook.sh)."""

from __future__ import annotations

import ast
import json
from pathlib import Path

NOTEBOOK = Path(__file__).resolve().parents[2] / "examples" / "notebook.ipynb"


def test_the_notebook_is_committed_without_outputs_and_its_code_parses() -> None:
    notebook = json.loads(NOTEBOOK.read_text())
    assert notebook["nbformat"] == 4
    code = [cell for cell in notebook["cells"] if cell["cell_type"] == "code"]
    assert len(code) >= 5
    for cell in code:
        assert cell["outputs"] == []
        assert cell["execution_count"] is None
        ast.parse("".join(cell["source"]))
    text = "".join("".join(cell["source"]) for cell in code)
    for call in ("api.analyze(", "api.analyze_upload(", "mav_data.txt", "fitted.warnings"):
        assert call in text
