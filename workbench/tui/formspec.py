"""The case form as data: sections of fields, generated from the case schema
(:mod:`workbench.case.schema`), the plugins' declared options and the quantity catalogue.

Nothing here names a case key or a plugin option but the few with a form of their own
(``_SPECIAL``: level 1's targets and variables): every section comes from its
declaration, a plugin's too (an analysis mode's ``section``), a force model, integrator
or solver from a third-party package gets its fields from its ``options`` declaration,
and every quantity field takes its unit and help from :mod:`workbench.quantities`. The widgets in
:mod:`workbench.tui.panes.editor` only render these specs. Headless: no Textual here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import yaml

from .. import quantities as Q
from ..case import schema as case_schema
from ..case.loader import PRESETS
from ..errors import WorkbenchError
from ..registry import singular
from . import yamledit


@dataclass(frozen=True)
class Field:
    path: tuple  # where the value lives in the YAML document
    label: str
    unit: str = ""
    help: str = ""
    kind: str = "text"  # text | choice | bool
    choices: tuple = ()
    default: str = ""  # shown when the key is absent; an emptied field removes the key
    value: str = ""  # the scalar as written in the file
    wrap_key: str | None = None  # see yamledit.set_value
    required: bool = False
    plugin_kind: str | None = None  # a ``use:`` field: changing it drops foreign options

    @property
    def key(self) -> str:
        """The loader's key path, as error messages print it (``vehicle.stages[1].isp``)."""
        out = ""
        for p in self.path:
            out += f"[{p + 1}]" if isinstance(p, int) else (f".{p}" if out else str(p))
        return out


@dataclass(frozen=True)
class Action:
    label: str
    op: str  # delete | duplicate | add (a chosen name) | set | use, append-use (a chosen plugin) | add-section
    path: tuple
    arg: object = None
    choices: tuple = ()


@dataclass
class Section:
    title: str
    fields: list[Field] = field(default_factory=list)
    actions: list[Action] = field(default_factory=list)
    note: str = ""


def _quantity(name: str) -> tuple[str, str]:
    try:
        q = Q.get(name)
    except KeyError:
        return "", f"unknown quantity {name!r}"
    return q.unit, q.description + (f" (NBODY {q.nbody})" if q.nbody else "")


def _scalar_text(root, path) -> str:
    chain = yamledit._walk(root, path) if root is not None else []
    if len(chain) - 1 != len(path):
        return ""
    node = chain[-1][1]
    if isinstance(node, yaml.ScalarNode) and not node.tag.endswith(":null"):
        return node.value
    return ""


def _get(data, *path, default=None):
    for key in path:
        try:
            data = data[key]
        except (KeyError, IndexError, TypeError):
            return default
    return data


class _Builder:
    def __init__(self, text, registry):
        self.root = yamledit.compose(text)
        self.data = yaml.safe_load(text) or {}
        if not isinstance(self.data, dict):
            self.data = {}
        self.registry = registry

    def value(self, path):
        return _scalar_text(self.root, path)

    def quantity_field(self, path, label, qname, required=False):
        unit, text = _quantity(qname)
        return Field(path, label, unit, text, value=self.value(path), required=required)

    def choice(self, path, label, choices, help="", default=""):
        return Field(path, label, help=help, kind="choice", choices=tuple(map(str, choices)),
                     value=self.value(path), default=default)

    def plugin(self, section, path, kind, label, default):
        """The ``use:`` field of a plugin block and one field per declared option."""
        block = _get(self.data, *path)
        name = block if isinstance(block, str) else _get(block, "use", default=default)
        section.fields.append(Field(path + ("use",), label, kind="choice", help=f"installed {kind}",
                                    choices=tuple(self.registry.names(kind)), value=str(name or ""),
                                    required=True, plugin_kind=kind))
        try:
            cls = self.registry.get(kind, str(name))
        except WorkbenchError:
            return  # the validation line says which names are installed
        for opt in getattr(cls, "options", ()):
            p = path + (opt.name,)
            kind_ = "bool" if opt.type is bool else "choice" if opt.choices and opt.type is not list else "text"
            section.fields.append(Field(
                p, opt.name, opt.unit, opt.describe(), kind_, tuple(map(str, opt.choices)),
                "" if opt.default is None else str(opt.default).lower() if opt.type is bool
                else str(opt.default), self.value(p), required=opt.required))


def input_names(n_stages: int) -> list[str]:
    """Input quantities, with the stage quantities of every stage of the case."""
    base = Q.names("input")
    stage1 = [n for n in base if n.startswith("stage[1].")]
    more = [n.replace("stage[1]", f"stage[{i}]") for i in range(2, n_stages + 1) for n in stage1]
    return base + more


def build(text: str, registry, case=None) -> list[Section]:
    """Sections of the form for the case text (which may be invalid), generated from the
    case schema (:mod:`workbench.case.schema`): every installed section, a plugin's
    included. A section the case has shows a field per declared key (and the options of
    the plugins it names); the sections it lacks are the choices of the closing *Add
    section* action."""
    return _Form(_Builder(text, registry), case).sections()


def _text(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


class _Form:
    """Walks the declarations over the case's data (headless)."""

    def __init__(self, b: _Builder, case):
        self.b, self.case, self.data = b, case, b.data
        self.decls = case_schema.by_path(b.registry)
        self.dims = _get(self.data, "model", "dimensions", default=2)
        stages = _get(self.data, "vehicle", "stages", default=[])
        self.n_stages = len(stages) if isinstance(stages, list) else 0
        self.out: list[Section] = []
        self.absent: dict[str, tuple] = {}  # key path -> (path, template, title) of the sections the case lacks

    def sections(self) -> list[Section]:
        self.section(self.decls[case_schema.ROOT], ())  # its children: every top-level section
        if self.absent:  # one control for every section the case lacks (few widgets to mount)
            names = tuple(self.absent)
            self.out.append(Section("More sections", note="not in this case: " + ", ".join(
                f"{k} ({self.absent[k][2]})" for k in names), actions=[Action(
                    "Add section", "add-section", (), {k: v[:2] for k, v in self.absent.items()}, names)]))
        return self.out

    def children(self, decl) -> dict[str, object]:
        """Sections declared (by plugins too) inside ``decl``, by key name."""
        return {d.name: d for d in self.decls.values() if d.path and d.parent == decl.path and d is not decl}

    def section(self, decl, prefix: tuple, index: int | None = None) -> None:
        path = prefix if decl.path == case_schema.ROOT else prefix + ((decl.name,) if index is None else (index,))
        node = self.data if decl.path == case_schema.ROOT else _get(self.data, *path)
        title = decl.title if index is None else f"{decl.title} {index + 1}"
        if decl.path != case_schema.ROOT and node is None:
            holder = _get(self.data, *prefix) if prefix else self.data
            if isinstance(holder, dict) or not prefix:  # offered by the closing "Add section" action
                self.absent[Field(path, "").key] = (path, f"[{decl.template}]" if decl.repeated else decl.template,
                                                    decl.title)
            return
        sec = Section(title, note=self.note(decl, node))
        root = decl.path == case_schema.ROOT
        if not root:  # the case's own keys (name, mode, ...) close the form: the model comes first
            self.out.append(sec)
        if not isinstance(node, dict):
            return  # costates: auto, an ephemeris start by name: nothing to enter here
        hidden = self.hidden(decl, node)
        nested = []
        keys = list(decl.keys) + [case_schema.Key(name, "sections" if d.repeated else "section", section=d.path,
                                                  doc=d.doc)
                                  for name, d in self.children(decl).items() if name not in decl.names()]
        scheme = node.get("scheme") if decl.path == "sweep" else None
        for k in keys:
            if k.name in hidden or (scheme and k.schemes and scheme not in k.schemes):
                continue
            p = path + (k.name,)
            if k.type in ("section", "sections"):
                nested.append(k)
            elif (decl.path, k.name) in _SPECIAL:
                _SPECIAL[decl.path, k.name](self, sec, node)
            else:
                self.key(sec, decl, k, p, index)
        if index is not None and decl.repeated:
            n = len(_get(self.data, *prefix) or [])
            if n > 1:
                sec.actions.append(Action(f"Remove {decl.title.lower()} {index + 1}", "delete", path))
            if index == n - 1:
                sec.actions.append(Action(f"Add {decl.title.lower()} (copy of {decl.title.lower()} {index + 1})",
                                          "duplicate", prefix, index))
        for k in nested:
            sub = self.decls.get(k.section)
            if sub is None:
                continue
            if k.type == "sections":
                items = node.get(k.name)
                if not isinstance(items, list) or not items:
                    self.section(sub, path)  # the Add action
                    continue
                for i, item in enumerate(items if isinstance(items, list) else []):
                    if isinstance(item, dict):
                        self.section(sub, path + (k.name,), i)
                    else:  # a name where a mapping may stand (level2.vary: [stage[1].isp])
                        self.named_item(sub, path + (k.name,), i, item)
            else:
                self.section(sub, path)
        if root:
            self.out.append(sec)

    def hidden(self, decl, node) -> set[str]:
        """The keys of the alternatives the case does not give."""
        out: set[str] = set()
        for groups in decl.alternatives:
            given = next((g for g in groups if any(k in node for k in g)), groups[0])
            out |= {k for g in groups if g is not given for k in g}
        return out

    def note(self, decl, node) -> str:
        lists = [k.name for k in decl.keys if k.type in ("table", "list", "quantities", "mapping", "epoch")
                 and (decl.path, k.name) not in _SPECIAL and isinstance(node, dict) and k.name in node
                 and not isinstance(node.get(k.name), (str, int, float))]
        parts = [f"{decl.owner} plugin" if decl.owner != "core" else ""]
        if not isinstance(node, dict) and node is not None:
            parts.append(f"{decl.path}: {node}")
        if decl.path == "level1" and self.case is not None and self.case.level1 is not None:
            parts.append("solves for " + ", ".join(self.case.level1.vary) + "  to match  "
                         + ", ".join(m.quantity for m in self.case.level1.match))
        if lists:
            parts.append("edit in the YAML editor (Ctrl+T): " + ", ".join(lists))
        return "; ".join(p for p in parts if p)

    def qname(self, k, index, axis=""):
        q = k.quantity.replace("[i]", f"[{(index or 0) + 1}]")
        return q.replace("{x}", axis) if axis else q

    def key(self, sec, decl, k, p, index) -> None:
        b = self.b
        if k.type == "use":
            if _get(self.data, *p) is not None or k.default:
                b.plugin(sec, p, k.plugin_kind, k.name, k.default)
            else:
                sec.actions.append(Action(f"Add {k.name}", "use", p, choices=tuple(b.registry.names(k.plugin_kind))))
            return
        if k.type == "uses":
            items = _get(self.data, *p)
            items = items if isinstance(items, list) else []
            for i in range(len(items)):
                b.plugin(sec, p + (i,), k.plugin_kind, f"{singular(k.plugin_kind)} {i + 1}", k.default)
                if len(items) > 1:
                    sec.actions.append(Action(f"Remove {singular(k.plugin_kind)} {i + 1}", "delete", p + (i,)))
            sec.actions.append(Action(f"Add {singular(k.plugin_kind)}", "append-use", p,
                                      choices=tuple(b.registry.names(k.plugin_kind))))
            return
        if k.type == "vector":
            axes = "xyz" if self.dims == 3 else "xy"
            for j, ax in enumerate(axes):
                q = self.qname(k, index, ax)
                unit, text = _quantity(q)
                sec.fields.append(Field(p + (j,), f"{k.name} {ax}", unit or k.unit, text, value=b.value(p + (j,))))
            return
        if k.type in ("table", "list", "quantities", "mapping", "sections", "section"):
            return  # in the note: edited in the YAML editor
        unit, text = _quantity(self.qname(k, index)) if k.quantity and "{" not in k.quantity else ("", "")
        if not unit and not text.strip() or text.startswith("unknown quantity"):
            unit, text = k.unit, k.describe()
        elif k.nbody and k.nbody not in text:
            text += f"; NBODY {k.nbody}"
        if unit == "(the quantity's)":
            unit = ""
        required = k.required
        if k.type == "flag":
            value = _get(self.data, *p)
            sec.fields.append(Field(p, k.name, help=text, kind="bool", default=_text(k.default),
                                    value=_text(value) if isinstance(value, bool) else _text(k.default)))
        elif k.type == "choice" or (k.type == "text" and k.plugin_kind):
            choices = k.choices or tuple(b.registry.names(k.plugin_kind))
            sec.fields.append(Field(p, k.name, help=text, kind="choice", choices=tuple(map(str, choices)),
                                    value=b.value(p), default=_text(k.default), required=required))
        else:
            sec.fields.append(Field(p, k.name, "" if unit == "1" else unit, text, value=b.value(p),
                                    default=_text(k.default), required=required))

    def named_item(self, decl, prefix, i, name) -> None:
        """A list item given by name (``level2.vary: [stage[1].isp]``): one field."""
        names = input_names(self.n_stages)
        unit, text = _quantity(str(name))
        sec = Section(f"{decl.title} {i + 1}")
        sec.fields.append(Field(prefix + (i,), "quantity", unit, text, "choice",
                                tuple(names if name in names else [str(name), *names]), value=str(name),
                                required=True))
        sec.actions.append(Action(f"Remove {name}", "delete", prefix + (i,)))
        self.out.append(sec)


def _targets(form, sec, l1) -> None:
    """``level1.match``: a target and a weight field per quantity."""
    b = form.b
    targets = Section("Targets (match)")
    match = l1.get("match") if isinstance(l1.get("match"), dict) else {}
    for key, spec in match.items():
        unit, text = _quantity(str(key))
        p = ("level1", "match", key)
        tp = p + ("target",) if isinstance(spec, dict) else p
        targets.fields.append(Field(tp, f"{key}", unit, text, value=b.value(tp), required=True))
        targets.fields.append(Field(p + ("weight",), f"{key} weight", unit, "weight w of eq. (93); "
                                    "blank: eq. (94)'s default", value=b.value(p + ("weight",)),
                                    wrap_key="target"))
        targets.actions.append(Action(f"Remove {key}", "delete", p))
    outputs = [n for n in Q.names("state") + Q.names("vehicle") if n not in match]
    targets.actions.append(Action("Add target", "add", ("level1", "match"), choices=tuple(outputs)))
    form.out.append(targets)


def _vary(form, sec, l1) -> None:
    """``level1.vary``: the quantities varied besides the preset's."""
    vary = Section("Varied (vary)", note="besides those the preset implies")
    extra = l1.get("vary") if isinstance(l1.get("vary"), list) else []
    names = input_names(form.n_stages)
    for i, name in enumerate(extra):
        choices = tuple(names if name in names else [str(name), *names])
        unit, text = _quantity(str(name))
        vary.fields.append(Field(("level1", "vary", i), f"vary {i + 1}", unit, text, "choice", choices,
                                 value=str(name), required=True))
        vary.actions.append(Action(f"Remove {name}", "delete", ("level1", "vary", i)))
    vary.actions.append(Action("Add variable", "add", ("level1", "vary"),
                               choices=tuple(n for n in names if n not in extra)))
    form.out.append(vary)


def _nopt(form, sec, l1) -> None:
    """``preset`` or ``nopt``, whichever the case gives (preset by default)."""
    b = form.b
    if "nopt" in l1:
        sec.fields.append(Field(("level1", "nopt"), "nopt", help="NBODY NOPT, Table IV", value=b.value(("level1", "nopt"))))
    else:
        sec.fields.append(b.choice(("level1", "preset"), "preset", PRESETS, default="free",
                                   help="end conditions and variables implied (NBODY NOPT)"))


# keys with a form of their own: (section, key) -> renderer(form, the section's data)
_SPECIAL = {("level1", "match"): _targets, ("level1", "vary"): _vary, ("level1", "preset"): _nopt,
            ("level1", "nopt"): lambda form, sec, l1: None}


def signature(sections) -> tuple:
    """What decides the widgets: rebuild the form when this changes, not on every value."""
    return tuple((s.title, tuple((f.path, f.kind, f.choices) for f in s.fields),
                  tuple((a.op, a.path, a.choices) for a in s.actions), s.note) for s in sections)


def apply_action(text: str, action: Action, chosen: str | None = None) -> tuple[str, bool]:
    """Text after a form action (returns (text, rewritten) like yamledit)."""
    if action.op == "delete":
        return yamledit.delete(text, action.path)
    if action.op == "duplicate":
        return yamledit.duplicate_item(text, action.path, action.arg)
    if action.op == "set":
        return yamledit.set_value(text, action.path, action.arg)
    if action.op == "add-section" and chosen in (action.arg or {}):  # a section the case lacks, its template
        path, template = action.arg[chosen]
        return yamledit.set_value(text, path, template)
    if action.op == "use" and chosen:  # a plugin block the case lacks
        return yamledit.set_value(text, action.path, f"{{use: {yamledit.scalar(chosen)}}}")
    if action.op == "append-use" and chosen:  # one more plugin in a list of blocks (model.forces)
        if isinstance(yamledit.get(text, action.path), list):
            return yamledit.append_item(text, action.path, f"{{use: {yamledit.scalar(chosen)}}}")
        return yamledit.set_value(text, action.path, f"[{{use: {yamledit.scalar(chosen)}}}]")
    if action.op == "add" and chosen:
        if action.path[-1] == "vary":
            current = yamledit.get(text, action.path)
            if isinstance(current, list):
                return yamledit.append_item(text, action.path, yamledit.scalar(chosen))
            return yamledit.set_value(text, action.path, f"[{yamledit.scalar(chosen)}]")
        return yamledit.set_value(text, action.path + (chosen,), "0")
    return text, False


def set_field(text: str, f: Field, raw: str, registry=None) -> tuple[str, bool]:
    """Text after the user typed ``raw`` into field ``f`` (blank removes the key)."""
    text, rewritten = yamledit.set_field_text(text, f.path, raw, f.wrap_key)  # never a structural change
    if not raw.strip():
        return text, rewritten
    if f.plugin_kind and registry is not None:
        # a new plugin: drop the options the old one had and the new one does not know
        try:
            known = {o.name for o in getattr(registry.get(f.plugin_kind, raw), "options", ())}
        except WorkbenchError:
            return text, rewritten
        block = yamledit.get(text, f.path[:-1])
        for key in [k for k in (block or {}) if k != "use" and k not in known]:
            text, rw = yamledit.delete(text, f.path[:-1] + (key,))
            rewritten |= rw
    return text, rewritten
