"""Render the docstrings' Sphinx roles as links in the API reference (a griffe extension).

The core's docstrings cross-reference with Sphinx roles (``:func:`analyze```,
``:mod:`~unsteady_frames.core.frames.kinds```), which Markdown would show as
literal text. This extension rewrites each role, before mkdocstrings renders the
docstring, as an optional autorefs link: a link where the target is rendered in
the reference, plain code where it is not (a private helper, an undocumented
constant), never a broken link.
"""

from __future__ import annotations

import re
from html import escape
from typing import Any

import griffe

ROLE = re.compile(r":(?:mod|func|class|meth|attr|data|exc|obj|const):`(?P<target>[^`]+)`")


def _resolve(name: str, obj: griffe.Object) -> str:
    """Return the dotted path a role's target names, looked up from ``obj`` outwards."""
    if name.startswith("unsteady_frames."):
        return name
    if name.startswith("."):
        return obj.module.path + name
    head = name.split(".", 1)[0]
    scope: griffe.Object | None = obj
    while scope is not None:
        member = scope.members.get(head)
        if member is not None:
            base = member.target_path if isinstance(member, griffe.Alias) else member.path
            return base + name[len(head) :]
        scope = scope.parent
    return name


def _link(match: re.Match[str], obj: griffe.Object) -> str:
    """Return the optional autorefs link that replaces one role."""
    target = match["target"].strip()
    short = target.startswith("~")
    name = target.lstrip("~").removesuffix("()")
    title = name.rsplit(".", 1)[-1] if short else name
    identifier = _resolve(name, obj)
    code = f"<code>{escape(title)}</code>"
    return f'<autoref identifier="{escape(identifier)}" optional>{code}</autoref>'


class SphinxRoles(griffe.Extension):
    """Rewrite Sphinx cross-reference roles in every docstring as optional autorefs links."""

    def on_object(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        """Rewrite the roles of ``obj``'s docstring, once the object tree is complete."""
        if obj.docstring is not None and ":" in obj.docstring.value:
            obj.docstring.value = ROLE.sub(lambda m: _link(m, obj), obj.docstring.value)
