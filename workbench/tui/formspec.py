"""The case form as data: sections of fields, built from the case text, the plugins'
declared options and the quantity catalogue.

Nothing here names a plugin option: a force model, integrator or solver from a
third-party package gets its fields from its ``options`` declaration, and every
quantity field takes its unit and help from :mod:`workbench.quantities`. The widgets in
:mod:`workbench.tui.panes.editor` only render these specs. Headless: no Textual here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import yaml

from .. import quantities as Q
from ..case.loader import PRESETS
from ..case.model import DEFAULT_SOLVER
from ..errors import WorkbenchError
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
    op: str  # delete | duplicate | add (a chosen name) | set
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
    """Sections of the form for the case text (which may be invalid)."""
    b = _Builder(text, registry)
    data = b.data
    out = []

    model = Section("Model")
    dims = _get(data, "model", "dimensions", default=2)
    model.fields.append(b.choice(("model", "dimensions"), "dimensions", (2, 3), default="2",
                                 help="2: planar (z = 0), 3: spatial"))
    forces = _get(data, "model", "forces")
    for i in range(len(forces) if isinstance(forces, list) else 0):
        b.plugin(model, ("model", "forces", i), "forces", f"force {i + 1}", "point-mass")
    b.plugin(model, ("model", "integrator"), "integrators", "integrator", "nbody-rk4")
    out.append(model)

    stages = _get(data, "vehicle", "stages", default=[])
    stages = stages if isinstance(stages, list) else []
    for i, st in enumerate(stages):
        st = st if isinstance(st, dict) else {}
        sec = Section(f"Stage {i + 1}")
        p = ("vehicle", "stages", i)
        n = i + 1
        if "end_time" in st:
            sec.fields.append(Field(p + ("end_time",), "end_time", "s", "cumulative time at the end "
                                    "of this stage (NBODY's negative TB)", value=b.value(p + ("end_time",))))
        else:
            sec.fields.append(b.quantity_field(p + ("duration",), "duration", f"stage[{n}].duration", True))
        sec.fields.append(b.quantity_field(p + ("mass",), "mass", f"stage[{n}].mass", n == 1))
        sec.fields.append(b.quantity_field(p + ("isp",), "isp", f"stage[{n}].isp"))
        thrust = [k for k in ("thrust_to_weight", "flow_rate") if k in st] or ["thrust_to_weight", "flow_rate"]
        for k in thrust:
            sec.fields.append(b.quantity_field(p + (k,), k, f"stage[{n}].{k}"))
        sec.fields.append(b.choice(p + ("steering",), "steering", ("optimal", "specified", "none"),
                                   "optimal: primer steering (eq. 48); specified: alpha, beta; none: ballistic"))
        coast = st.get("coast", True)
        sec.fields.append(Field(p + ("coast",), "coast", help="coast arcs allowed (COAST), eq. (49)",
                                kind="bool", value=str(coast).lower() if isinstance(coast, bool) else "true"))
        if len(stages) > 1:
            sec.actions.append(Action(f"Remove stage {n}", "delete", p))
        if n == len(stages):
            sec.actions.append(Action(f"Add stage (copy of stage {n})", "duplicate", ("vehicle", "stages"), i))
        out.append(sec)

    init = Section("Initial state")
    axes = "xyz" if dims == 3 else "xy"
    for j, ax in enumerate(axes):
        init.fields.append(b.quantity_field(("initial_state", "position", j), f"position {ax}", f"initial.{ax}"))
    for j, ax in enumerate(axes):
        init.fields.append(b.quantity_field(("initial_state", "velocity", j), f"velocity {ax}", f"initial.v{ax}"))
    out.append(init)

    cost = _get(data, "costates", default={}) or {}
    sec = Section("Costates")
    if cost == "auto":
        pass  # level1.start finds them: nothing to enter (the YAML editor sets the start)
    elif isinstance(cost, dict) and any(k in cost for k in ("psi0", "psi_dot0", "kappa0", "kappa_dot0", "lambda0")):
        for k in ("psi0", "psi_dot0", "kappa0", "kappa_dot0", "lambda0"):
            sec.fields.append(b.quantity_field(("costates", k), k, k))
    else:
        for vec, q in (("lambda_v", "costate.lambda_v"), ("lambda_r", "costate.lambda_r")):
            for j, ax in enumerate(axes):
                sec.fields.append(b.quantity_field(("costates", vec, j), f"{vec} {ax}", f"{q}.{ax}"))
        sec.fields.append(b.quantity_field(("costates", "lambda_m"), "lambda_m", "costate.lambda_m"))
    out.append(sec)

    if isinstance(data.get("level1"), dict):
        out.extend(_level1(b, data["level1"], len(stages), case))
    else:
        out.append(Section("Level 1", actions=[Action("Add a level-1 problem", "set", ("level1",),
                                                      "{preset: free, tolerance: 1.0e-4}")],
                           note="No level-1 problem: the case flies one trajectory."))

    outsec = Section("Output")
    outsec.fields.append(Field(("output", "steps"), "steps", help="a full-output block every STEPS "
                               "steps (0: only at interrupts)", value=b.value(("output", "steps")), default="0"))
    out.append(outsec)
    return out


def _level1(b, l1, n_stages, case) -> list[Section]:
    sec = Section("Level 1")
    if "nopt" in l1:
        sec.fields.append(Field(("level1", "nopt"), "nopt", help="NBODY NOPT, Table IV",
                                value=b.value(("level1", "nopt"))))
    else:
        sec.fields.append(b.choice(("level1", "preset"), "preset", PRESETS, default="free",
                                   help="end conditions and variables implied (NBODY NOPT)"))
    sec.fields.append(Field(("level1", "tolerance"), "tolerance", help="TOLER: converged when tau < tolerance",
                            value=b.value(("level1", "tolerance")), default="1e-4"))
    sec.fields.append(Field(("level1", "maxnum"), "maxnum", help="MAXNUM: trajectories allowed",
                            value=b.value(("level1", "maxnum")), default="500"))
    sec.fields.append(b.choice(("level1", "partials"), "partials", ("auto", "integrated", "finite-difference"),
                               default="auto", help="integrated (sensitivity equations) or finite differences"))
    if case is not None and case.level1 is not None:
        sec.note = ("solves for " + ", ".join(case.level1.vary) + "  to match  "
                    + ", ".join(m.quantity for m in case.level1.match))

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

    vary = Section("Varied (vary)", note="besides those the preset implies")
    extra = l1.get("vary") if isinstance(l1.get("vary"), list) else []
    names = input_names(n_stages)
    for i, name in enumerate(extra):
        choices = tuple(names if name in names else [str(name), *names])
        unit, text = _quantity(str(name))
        vary.fields.append(Field(("level1", "vary", i), f"vary {i + 1}", unit, text, "choice", choices,
                                 value=str(name), required=True))
        vary.actions.append(Action(f"Remove {name}", "delete", ("level1", "vary", i)))
    vary.actions.append(Action("Add variable", "add", ("level1", "vary"),
                               choices=tuple(n for n in names if n not in extra)))

    solver = Section("Solver")
    b.plugin(solver, ("level1", "solver"), "solvers", "solver", DEFAULT_SOLVER)
    return [sec, targets, vary, solver]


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
