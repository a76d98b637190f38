"""The core's import graph, read statically (lazy imports inside functions included).

No module of ``unsteady_frames.core`` takes part in an import cycle, and the direct
approach (``kinematics/direct_*``) never reaches the transport approach
(``kinematics/transport_*``), not even through another module: the two share
their inputs, not code.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

CORE = Path(__file__).resolve().parents[2] / "src" / "unsteady_frames" / "core"
PACKAGE = "unsteady_frames.core"


def _modules() -> dict[str, Path]:
    """Every module of the core by dotted name (a package by its own name)."""
    found = {}
    for path in CORE.rglob("*.py"):
        parts = (PACKAGE, *path.relative_to(CORE).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        found[".".join(parts)] = path
    return found


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """Return the core modules ``name`` imports anywhere in its text.

    ``from a import b`` imports the module a.b where there is one, else a.
    """
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, *([node.module] if node.module else [])])
            for alias in node.names:
                child = f"{base}.{alias.name}"
                found.add(child if child in MODULES else base)
    return {target for target in found if target in MODULES and target != name}


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _reachable(start: str) -> set[str]:
    seen: set[str] = set()
    todo = [start]
    while todo:
        for target in GRAPH[todo.pop()]:
            if target not in seen:
                seen.add(target)
                todo.append(target)
    return seen


def test_the_graph_is_read() -> None:
    assert f"{PACKAGE}.kinematics.steps" in MODULES
    assert f"{PACKAGE}.kinematics.frenet_reference" in GRAPH[f"{PACKAGE}.kinematics.steps"]


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_core_module_imports_itself_back(name: str) -> None:
    assert name not in _reachable(name), f"{name} is on an import cycle"


DIRECT = sorted(n for n in MODULES if n.startswith(f"{PACKAGE}.kinematics.direct_"))


@pytest.mark.parametrize("name", DIRECT)
def test_the_direct_approach_never_reaches_the_transport_one(name: str) -> None:
    reached = {n for n in _reachable(name) if n.startswith(f"{PACKAGE}.kinematics.transport_")}
    assert reached == set(), f"{name} imports {sorted(reached)}"
