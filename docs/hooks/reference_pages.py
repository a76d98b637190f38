"""Generate the core API reference pages from the package tree (a mkdocs hook).

One page per package of ``unsteady_frames.core``: the package's docstring, the
names it exports (each linked to where it is defined), then every public
module of the package, rendered by mkdocstrings from its docstrings.  The pages
are read from the source files at each build, so a module added, moved or
removed changes the reference with no page to edit; ``mkdocs build --strict``
fails on a docstring mkdocstrings cannot render or a link it cannot resolve.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mkdocs.config.defaults import MkDocsConfig
from mkdocs.structure.files import File, Files

ROOT_PACKAGE = "unsteady_frames.core"
SECTION = "Core API reference"
"""The nav section the pages go in (mkdocs.yml names it, with an empty list)."""
SOURCE = Path(__file__).resolve().parents[2] / "src"


@dataclass(frozen=True)
class Package:
    """One package of the core: its dotted name, its public modules, its exports."""

    name: str
    modules: tuple[str, ...]
    exports: tuple[tuple[str, str], ...]
    """(exported name, the module that defines it)."""
    own: tuple[str, ...]
    """Public names the package's ``__init__`` defines itself (rendered on its page)."""

    @property
    def page(self) -> str:
        """Return the page's path inside docs/ (``reference/core.frames.md``)."""
        return f"reference/{self.name.removeprefix('unsteady_frames.')}.md"


def _defined(node: ast.stmt) -> list[str]:
    """Return the names a top-level statement defines (imports aside)."""
    if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
        return [node.name]
    if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
        return [node.target.id]
    if isinstance(node, ast.Assign):
        return [target.id for target in node.targets if isinstance(target, ast.Name)]
    return []


def _read_init(package: str, init: Path) -> tuple[tuple[tuple[str, str], ...], tuple[str, ...]]:
    """Return ``__all__`` with each name's module, and the public names ``init`` defines."""
    tree = ast.parse(init.read_text(encoding="utf-8"))
    origin: dict[str, str] = {}
    own: list[str] = []
    names: list[str] = []
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.module:
            for alias in node.names:
                origin[alias.asname or alias.name] = node.module
        defined = _defined(node)
        if defined == ["__all__"] and isinstance(node, ast.Assign):
            names = list(ast.literal_eval(node.value))
        own += [name for name in defined if not name.startswith("_")]
    exports = tuple((name, origin.get(name, package)) for name in names)
    return exports, tuple(own)


def packages(source: Path = SOURCE) -> list[Package]:
    """Return every package under ``unsteady_frames.core``, parents before children."""
    top = source / Path(*ROOT_PACKAGE.split("."))
    found = []
    for init in sorted(top.rglob("__init__.py")):
        folder = init.parent
        parts = folder.relative_to(source).parts
        if any(part.startswith("_") for part in parts):
            continue  # a private package is not part of the reference
        name = ".".join(parts)
        modules = tuple(
            f"{name}.{path.stem}"
            for path in sorted(folder.glob("*.py"))
            if not path.stem.startswith("_")
        )
        found.append(Package(name, modules, *_read_init(name, init)))
    return found


def _optional_link(identifier: str, title: str) -> str:
    """Return a link to ``identifier`` where the reference renders it, else plain code."""
    return f'<autoref identifier="{identifier}" optional><code>{title}</code></autoref>'


def page_text(package: Package) -> str:
    """Return the Markdown of one package's page."""
    lines = [
        f"# `{package.name}`",
        "",
        f"::: {package.name}",
        "    options:",
        f"      members: {list(package.own) if package.own else 'false'}",
        "      show_root_heading: false",
        "",
    ]
    if package.exports:
        lines += ["## Exported names", ""]
        lines += [
            f"- {_optional_link(f'{module}.{name}', name)}, from [`{module}`][{module}]"
            for name, module in package.exports
        ]
        lines.append("")
    for module in package.modules:
        lines += [f"::: {module}", ""]
    return "\n".join(lines)


def on_config(config: MkDocsConfig) -> MkDocsConfig:
    """Fill the reference section of the nav with one page per package."""
    pages = [{package.name: package.page} for package in packages()]
    nav: list[Any] = config.nav or []
    for item in nav:
        if isinstance(item, dict) and SECTION in item:
            item[SECTION] = pages
            break
    else:
        nav.append({SECTION: pages})
    config.nav = nav
    return config


def on_files(files: Files, *, config: MkDocsConfig) -> Files:
    """Add the generated pages to the site's files."""
    for package in packages():
        files.append(File.generated(config, package.page, content=page_text(package)))
    return files
