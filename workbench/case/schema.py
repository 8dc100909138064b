"""The case schema as data: every section of a case file declared once.

A :class:`Section` lists its :class:`Key` declarations (type, unit, bounds, choices,
default, text, the NBODY name and the input quantity the key sets). The core declares
its sections next to the code that reads them (:mod:`workbench.case.loader`,
:mod:`~workbench.case.electric`, :mod:`~workbench.case.launch`,
:mod:`~workbench.case.thrust_program`); plugins declare more, either as the ``section``
class attribute of an analysis mode (``workbench.modes``) or as entry points of the
group ``workbench.sections`` (a :class:`Section` or a tuple of them). From these
declarations come:

* the loader's key checks (:meth:`Section.names`; the top-level keys of
  :func:`top_keys`, so an unknown top-level key lists the installed sections) and its
  reads of plain keys (:meth:`workbench.case.loader._Ctx.key`);
* the parsed values of a plugin's section, ``Case.sections[path]`` (:func:`read_generic`);
* the TUI's case form (:mod:`workbench.tui.formspec`), every section included;
* the case reference (:func:`reference_markdown`) that the documentation includes and
  ``workbench validate --reference`` prints.

Paths name sections as error messages name keys: ``vehicle.electric``,
``vehicle.stages[i]`` (a list of mappings: ``repeated``), ``level1.start``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

#: the key types: how a value is read, shown in the form and documented
TYPES = {
    "number": "a number, with a unit or in the key's unit",
    "whole": "a whole number",
    "flag": "true or false",
    "choice": "one of the listed names",
    "text": "text",
    "quantity": "a quantity name (`workbench quantities`)",
    "quantities": "a list of quantity names",
    "vector": "a list of 2 or 3 numbers (x, y[, z])",
    "use": "a plugin block `{use: NAME, option: value, ...}` (or just the name)",
    "uses": "a list of plugin blocks",
    "section": "a mapping: the section of that name",
    "sections": "a list of mappings, each the section of that name",
    "table": "a list of numbers (a table in NBODY's word order)",
    "mapping": "a mapping (see the text)",
    "list": "a list (see the text)",
    "epoch": "an ISO date with an optional time scale, or a mapping",
}


@dataclass(frozen=True)
class Key:
    """One key of a section.

    ``unit`` is the unit of a bare number (strings with units convert to SI); ``low`` and
    ``high`` are bounds in SI (``strict_low``: strictly above ``low``); ``default`` is the
    value of an absent key (``None``: absent, or required when ``required``);
    ``quantity`` names the input quantity the value becomes (``stage[i].isp``: ``i`` is the
    stage's number); ``plugin_kind`` the registry kind of a ``use``/``uses`` key;
    ``section`` the path of the section a ``section``/``sections`` key holds;
    ``schemes`` the ``sweep.scheme`` values a sweep key belongs to (empty: all)."""

    name: str
    type: str = "number"
    unit: str = ""
    default: Any = None
    doc: str = ""
    low: float | None = None
    high: float | None = None
    strict_low: bool = False
    choices: tuple = ()
    required: bool = False
    quantity: str = ""
    plugin_kind: str = ""
    section: str = ""
    nbody: str = ""
    schemes: tuple[str, ...] = ()

    def __post_init__(self):
        if self.type not in TYPES:
            raise ValueError(f"key {self.name!r}: unknown type {self.type!r} (types: {', '.join(TYPES)})")

    def bounds(self) -> str:
        """The bounds as text (``> 0 s``, ``in [0, 1]``)."""
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        if self.low is not None and self.high is not None:
            return f"in {'(' if self.strict_low else '['}{self.low:g}, {self.high:g}]{unit}"
        if self.low is not None:
            return f"{'>' if self.strict_low else '>='} {self.low:g}{unit}"
        if self.high is not None:
            return f"<= {self.high:g}{unit}"
        return ""

    def describe(self) -> str:
        """One line for messages, the form's help and the reference."""
        parts = [self.doc] if self.doc else []
        if self.nbody:
            parts.append(f"NBODY {self.nbody}")
        return "; ".join(parts)


@dataclass(frozen=True)
class Section:
    """A case section: its path, its keys and what it is for.

    ``quantities`` names the input quantities the section adds (patterns as
    ``workbench quantities`` lists them); ``owner`` is ``core`` or the plugin that declares
    it; ``repeated`` marks a list item (``vehicle.stages[i]``); ``template`` is the flow
    YAML the form's *Add* action writes; ``check(values, fail)`` is a plugin section's own
    test of its values (``fail(key, message)`` raises the located error); ``alternatives``
    are groups of keys of which a case gives one group (the form shows the group given)."""

    path: str
    title: str
    keys: tuple[Key, ...]
    doc: str = ""
    owner: str = "core"
    repeated: bool = False
    quantities: tuple[str, ...] = ()
    manual: str = ""
    template: str = "{}"
    check: Callable | None = None
    alternatives: tuple[tuple[str, ...], ...] = ()

    def __post_init__(self):
        names = [k.name for k in self.keys]
        if len(set(names)) != len(names):
            raise ValueError(f"section {self.path!r}: a key is declared twice ({', '.join(names)})")

    def names(self, scheme: str | None = None) -> tuple[str, ...]:
        """The allowed keys (of one sweep scheme, where keys say which)."""
        return tuple(k.name for k in self.keys if scheme is None or not k.schemes or scheme in k.schemes)

    def key(self, name: str) -> Key:
        for k in self.keys:
            if k.name == name:
                return k
        raise KeyError(f"{self.path}: no key {name!r}")

    @property
    def parent(self) -> str:
        """The path of the enclosing section ("" for a top-level one; ``vehicle.stages[i]``
        for a section inside every stage)."""
        base = self.path[:-3] if self.path.endswith("[i]") else self.path
        return base.rpartition(".")[0]

    @property
    def name(self) -> str:
        """The key of this section in its parent (``electric`` of ``vehicle.electric``)."""
        base = self.path[:-3] if self.path.endswith("[i]") else self.path
        return base.rpartition(".")[2]


ROOT = ""  # the path of the case's own keys (schema, name, ...)


def core_sections() -> tuple[Section, ...]:
    """The sections the workbench itself declares, in the order of a case file."""
    from . import loader  # it gathers the declarations of the modules that own them

    return loader.CORE_SECTIONS


def plugin_sections(registry=None, problems: list | None = None) -> tuple[Section, ...]:
    """Sections declared by plugins: an analysis mode's ``section`` and the entry points of
    ``workbench.sections``. A plugin that fails to load is left out here, its reason
    appended to ``problems`` (the loader names it where a key is unknown)."""
    from ..errors import WorkbenchError
    from ..registry import default_registry

    registry = registry or default_registry()
    out: list[Section] = []
    for kind in ("modes", "sections"):
        for name in registry.names(kind):
            try:
                obj = registry.get(kind, name)
            except WorkbenchError as exc:
                if problems is not None:
                    problems.append(str(exc))
                continue
            decl = getattr(obj, "section", None) if kind == "modes" else obj
            for sec in (decl if isinstance(decl, (tuple, list)) else (decl,)):
                if isinstance(sec, Section) and sec.path not in {s.path for s in out}:
                    out.append(sec)
    return tuple(out)


def sections(registry=None) -> tuple[Section, ...]:
    """Every installed section: the core's, then the plugins' (a plugin cannot replace a
    core section: its declaration of the same path is ignored)."""
    core = core_sections()
    paths = {s.path for s in core}
    return core + tuple(s for s in plugin_sections(registry) if s.path not in paths)


def by_path(registry=None) -> dict[str, Section]:
    return {s.path: s for s in sections(registry)}


def top_keys(registry=None) -> tuple[str, ...]:
    """The allowed top-level keys: the case's own keys, then one per top-level section."""
    secs = sections(registry)
    root = next(s for s in secs if s.path == ROOT)
    return root.names() + tuple(s.name for s in secs if s.path and s.parent == "" and s.name not in root.names())


def children(path: str, registry=None) -> list[Section]:
    return [s for s in sections(registry) if s.path and s.parent == path and s.path != path]


# --- a plugin's section, read from its declaration ------------------------------------------
def read_generic(ctx, section: Section, mapping: dict, path: str, inputs: dict, registry) -> dict:
    """The values of a section declared by a plugin (SI), read by type from its keys; keys
    with a ``quantity`` become inputs (settable by level 1, level 2 and sweeps)."""
    ctx.known(mapping, section.names(), path)
    values: dict[str, Any] = {}
    for k in section.keys:
        if k.type in ("section", "sections", "mapping", "list", "table", "uses"):
            values[k.name] = mapping.get(k.name, k.default)
            continue
        if k.type == "use":
            values[k.name] = ctx.use(mapping, k.name, f"{path}.{k.name}", k.plugin_kind, registry,
                                     default={"use": k.default} if k.default else None)
            continue
        values[k.name] = ctx.key(k, mapping, f"{path}.{k.name}")
        if k.quantity and values[k.name] is not None:
            inputs[k.quantity] = values[k.name]
    if section.check is not None:
        section.check(values, lambda key, message: ctx.fail(mapping, key, f"{path}.{key}" if key else path,
                                                            message))
    return values


# --- the case reference ------------------------------------------------------------------
def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _default(k: Key) -> str:
    if k.required:
        return "required"
    if k.default is None:
        return ""
    if isinstance(k.default, bool):
        return str(k.default).lower()
    if k.type == "number" and isinstance(k.default, (int, float)):
        return f"{k.default:g}" + (f" {k.unit}" if k.unit and k.unit != "1" else "")
    return f"`{k.default}`"


def _type(k: Key) -> str:
    if k.type == "choice":
        return "one of " + ", ".join(f"`{c}`" for c in k.choices)
    if k.type in ("use", "uses"):
        return f"{k.type} ({k.plugin_kind})"
    if k.type in ("section", "sections"):
        return f"{k.type} `{k.section}`"
    return k.type


def reference_markdown(registry=None, core_only: bool = False, title: bool = True) -> str:
    """The case reference as Markdown: one heading and one table per section (the core's,
    and the installed plugins' unless ``core_only``), generated from the declarations;
    ``title`` False leaves out the page's own ``# Case reference`` heading."""
    lines = (["# Case reference", ""] if title else []) + [
             "Generated from the schema (`workbench.case.schema`). A bare number is in the unit of "
             "its key; a value may carry its own unit (`500 d`, `7.8 km/s`). Bounds are in SI. "
             "Inputs are the quantities a key sets (level 1, level 2 and sweeps may vary them).", "",
             "Key types: " + "; ".join(f"**{t}** {d}" for t, d in TYPES.items()) + ".", ""]
    for sec in core_sections() if core_only else sections(registry):
        title = "the case itself (top-level keys)" if sec.path == ROOT else f"`{sec.path}`"
        lines += [f"## {sec.title}: {title}", ""]
        meta = []
        if sec.owner != "core":
            meta.append(f"declared by the plugin `{sec.owner}`")
        if sec.manual:
            meta.append(f"TN D-7543 {sec.manual}")
        if sec.doc:
            lines += [sec.doc + (f" ({'; '.join(meta)})" if meta else ""), ""]
        elif meta:
            lines += ["; ".join(meta).capitalize() + ".", ""]
        if sec.quantities:
            lines += ["Inputs: " + ", ".join(f"`{q}`" for q in sec.quantities) + ".", ""]
        for group in sec.alternatives:
            lines += ["One of: " + "; ".join(", ".join(f"`{k}`" for k in g) for g in group) + ".", ""]
        lines += ["| key | type | unit | default | bounds | input | description |",
                  "|---|---|---|---|---|---|---|"]
        for k in sec.keys:
            lines.append("| " + " | ".join(_cell(x) for x in (
                f"`{sec.path}.{k.name}`" if sec.path else f"`{k.name}`", _type(k), k.unit if k.unit != "1" else "",
                _default(k), k.bounds(),
                f"`{k.quantity}`" if k.quantity else "",
                k.describe() + (f" (sweep schemes: {', '.join(k.schemes)})" if k.schemes else ""))) + " |")
        lines.append("")
    return "\n".join(lines + _plugin_options(registry))


def _plugin_options(registry) -> list[str]:
    """The options of every installed plugin a ``use:`` key names, by kind (the keys of
    those blocks besides ``use``)."""
    from ..errors import WorkbenchError
    from ..registry import KINDS, default_registry, singular

    registry = registry or default_registry()
    kinds = [k for k in KINDS if any(key.plugin_kind == k and key.type in ("use", "uses")
                                     for sec in core_sections() for key in sec.keys)]
    lines = ["## Plugin blocks: the options of `use:`", "",
             "A `use:` block names an installed plugin; its other keys are the plugin's declared options "
             "(`workbench plugins --describe`). Every float option of a force term is also the input "
             "`forces.<plugin>.<option>`.", ""]
    for kind in kinds:
        where = ", ".join(f"`{sec.path}.{key.name}`" if sec.path else f"`{key.name}`" for sec in core_sections()
                          for key in sec.keys if key.plugin_kind == kind and key.type in ("use", "uses"))
        lines += [f"### {KINDS[kind].split(':')[0].split('(')[0].strip().capitalize()} ({where})", ""]
        for name in registry.names(kind):
            try:
                cls = registry.get(kind, name)
            except WorkbenchError as exc:
                lines += [f"* `{name}`: not loaded ({exc})", ""]
                continue
            options = getattr(cls, "options", ())
            lines += [f"**`use: {name}`** ({singular(kind)}): {_cell(getattr(cls, 'description', ''))}", ""]
            if options:
                lines += ["| option | type | unit | default | description |", "|---|---|---|---|---|"]
                lines += ["| " + " | ".join(_cell(x) for x in (
                    f"`{o.name}`", o.type.__name__ + (" (one of " + ", ".join(map(str, o.choices)) + ")"
                                                      if o.choices else ""),
                    o.unit, "required" if o.required else ("" if o.default is None else f"`{o.default}`"),
                    o.description)) + " |" for o in options]
                lines.append("")
    return lines


def counts(registry=None) -> tuple[int, int]:
    """(sections, keys) installed."""
    secs = sections(registry)
    return len(secs), sum(len(s.keys) for s in secs)


__all__ = ["Key", "Section", "TYPES", "ROOT", "sections", "core_sections", "plugin_sections", "top_keys",
           "by_path", "children", "read_generic", "reference_markdown", "counts"]
