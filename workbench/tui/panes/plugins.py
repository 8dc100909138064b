"""Installed plugins by kind, with their declared options and documentation: the same
data ``workbench plugins --describe`` prints, so a third-party plugin documents itself."""

from __future__ import annotations

import re

from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll
from textual.widgets import Static, Tree

from ...errors import WorkbenchError
from ...registry import KINDS, singular


def describe(registry, kind: str, name: str) -> str:
    try:
        cls = registry.get(kind, name)
    except WorkbenchError as exc:
        return f"{name} ({singular(kind)}): broken\n\n{exc}"
    lines = [f"{name}  ({singular(kind)})", "", plain(getattr(cls, "description", "") or ""), ""]
    options = getattr(cls, "options", ())
    lines.append("Options:" if options else "Options: none")
    lines += [f"  {plain(opt.describe())}" for opt in options]
    doc = (cls.__doc__ or "").strip()
    if doc:
        lines += ["", reflow(doc)]
    return "\n".join(lines)


_LITERAL = re.compile(r"``(.+?)``")
_ROLE = re.compile(r":(?:class|func|mod|meth|attr|data):`~?([^`]+)`")


def plain(line: str) -> str:
    """reStructuredText inline markup as plain text: ``x`` and :class:`y` read x and y."""
    return _ROLE.sub(r"\1", _LITERAL.sub(r"\1", line))


def reflow(doc: str) -> str:
    """A docstring as paragraphs the pane wraps itself; list items keep their own lines."""
    out: list[str] = []
    for line in (plain(x.strip()) for x in doc.splitlines()):
        if not line:
            out.append("")
        elif out and out[-1] and not line.startswith(("* ", "- ")):
            out[-1] += " " + line
        else:
            out.append(line)
    return "\n".join(out)


class PluginsPane(Horizontal):
    def __init__(self, registry, **kw) -> None:
        super().__init__(**kw)
        self.registry = registry

    def compose(self) -> ComposeResult:
        tree: Tree = Tree("plugins", id="plugin-tree")
        tree.show_root = False
        for kind, text in KINDS.items():
            node = tree.root.add(f"{kind}", expand=True, data=("kind", kind, text))
            for name in self.registry.names(kind):
                node.add_leaf(name, data=("plugin", kind, name))
        yield tree
        with VerticalScroll(id="plugin-detail"):
            yield Static("Pick a plugin to see its options and documentation.", id="plugin-doc", markup=False)

    def on_mount(self) -> None:
        self.query_one(Tree).cursor_line = 1  # the first plugin, so the pane opens with a document

    def on_tree_node_highlighted(self, event: Tree.NodeHighlighted) -> None:
        data = event.node.data
        if not data:
            return
        doc = self.query_one("#plugin-doc", Static)
        if data[0] == "kind":
            names = self.registry.names(data[1])
            doc.update(f"{data[1]}: {data[2]}\n\ninstalled: {', '.join(names) or 'none'}\n\n"
                       f"Entry-point group: workbench.{data[1]}")
        else:
            doc.update(describe(self.registry, data[1], data[2]))
