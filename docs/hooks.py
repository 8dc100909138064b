"""MkDocs hooks: the generated parts of the documentation, written at build time from the code.

A page holds a marker line ``<!-- generated: NAME -->`` where :data:`GENERATORS` ``[NAME]``
inserts its Markdown:

* ``case-reference``: the case file's keys. ``workbench.case.schema.reference_markdown()``
  when the workbench has it (the case schema as data); until then rendered here from the
  loader itself: every ``known()`` key list, ``number()`` value (unit, bounds, default),
  ``choice()`` and ``use:`` block of ``workbench/case/*.py`` (read from the source's syntax
  tree, so the page follows the loader), with each plugin's declared options.
* ``nbody-variables``: NBODY's NAMELIST inputs -> case keys and quantities
  (``workbench.nbody_deck.variables``, the table the deck importer reads).
* ``nbody-common``: NBODY's COMMON locations -> quantity names (the catalogue's NBODY column).
* ``quantities``: the quantity catalogue.

Run ``python docs/hooks.py NAME`` to print one of them.
"""

from __future__ import annotations

import ast
import importlib
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MARKER = re.compile(r"^<!-- generated: ([\w-]+) -->$", re.M)


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _table(heads, rows) -> str:
    lines = ["| " + " | ".join(heads) + " |", "|" + "---|" * len(heads)]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


# --- the case reference -----------------------------------------------------------------------
# f-string placeholders of the loader's key paths, as the reference shows them
_PLACEHOLDERS = {"sp": "vehicle.stages[i]", "ep": "events[i]", "p": "level2.vary[i]", "path": "<block>",
                 "label": "forces.<plugin>", "i": "i", "i + 1": "i", "key": "<key>", "k": "<key>"}


def _path_text(node, src) -> str | None:
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.Name) and node.id in _PLACEHOLDERS:
        return _PLACEHOLDERS[node.id]
    if isinstance(node, ast.JoinedStr):
        out = []
        for part in node.values:
            if isinstance(part, ast.Constant):
                out.append(str(part.value))
            else:
                expr = ast.get_source_segment(src, part.value) or "?"
                out.append(_PLACEHOLDERS.get(expr, f"<{expr}>"))
        return "".join(out)
    return None


def _literal(node, src, namespace):
    """The value of a key-list argument: a literal, or an expression of the module's names
    (and of the literal tuples the module assigns anywhere, e.g. a function's key lists)."""
    expr = ast.get_source_segment(src, node) or ""
    if "SWEEP_KEYS[" in expr:  # the sweep's keys depend on its scheme: all of them
        keys = list(namespace["_SWEEP_COMMON"])
        for scheme_keys in namespace["SWEEP_KEYS"].values():
            keys += [k for k in scheme_keys if k not in keys]
        return keys
    try:
        return eval(compile(ast.Expression(node), "<loader>", "eval"), dict(namespace))  # noqa: S307 - our source
    except Exception:  # noqa: BLE001 - a list built at run time: shown as its source
        return expr


def _literal_names(tree) -> dict:
    """Names bound to literal tuples anywhere in a module (``direct_keys = ("lambda_v", ...)``)."""
    out = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            try:
                out[node.targets[0].id] = ast.literal_eval(node.value)
            except (ValueError, SyntaxError, TypeError):
                pass
    return out


def _const(node):
    return node.value if isinstance(node, ast.Constant) else None


def loader_keys() -> dict[str, dict]:
    """Per key path: the keys the loader allows there and its numbers, choices and plugin
    blocks, from the syntax tree of the case modules."""
    sections: dict[str, dict] = {}

    def section(path):
        return sections.setdefault(path, {"keys": [], "numbers": [], "choices": [], "uses": []})

    for file in sorted((ROOT / "workbench" / "case").glob("*.py")):
        name = f"workbench.case.{file.stem}" if file.stem != "__init__" else "workbench.case"
        module = importlib.import_module(name)
        src = file.read_text()
        tree = ast.parse(src)
        namespace = {**_literal_names(tree), **vars(module)}
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)):
                continue
            what, args = node.func.attr, node.args
            kw = {k.arg: k.value for k in node.keywords}
            if what == "known" and len(args) >= 3:
                path = _path_text(args[2], src)
                keys = _literal(args[1], src, namespace)
                if path is not None and not path.startswith("<"):
                    entry = section(path)
                    for k in keys if isinstance(keys, (tuple, list)) else [keys]:
                        if k not in entry["keys"]:
                            entry["keys"].append(k)
            elif what == "number" and len(args) >= 4:
                path, unit = _path_text(args[2], src), _const(args[3])
                if path is None or path.startswith("<"):  # a generic helper's (plugin options, vectors)
                    continue
                bounds = []
                low, high = kw.get("low"), kw.get("high")
                strict = _const(kw.get("strict_low")) if kw.get("strict_low") is not None else False
                if low is not None:
                    bounds.append(f"{'>' if strict is True else '>='} {ast.get_source_segment(src, low)}")
                if high is not None:
                    bounds.append(f"<= {ast.get_source_segment(src, high)}")
                default = kw.get("default")
                required = _const(kw.get("required")) if kw.get("required") is not None else None
                parent, _, key = path.rpartition(".")
                section(parent)["numbers"].append(
                    (path, unit if isinstance(unit, str) else "the quantity's unit",
                     ", ".join(bounds), "required" if required is True else
                     (ast.get_source_segment(src, default) if default is not None else "")))
            elif what == "choice" and len(args) >= 4:
                path = _path_text(args[2], src)
                choices = _literal(args[3], src, namespace)
                if path is not None:
                    parent = path.rpartition(".")[0]
                    section(parent)["choices"].append(
                        (path, ", ".join(map(str, choices)) if isinstance(choices, (tuple, list)) else choices,
                         ast.get_source_segment(src, args[4]) if len(args) > 4 else ""))
            elif what == "use" and len(args) >= 4:
                path, kind = _path_text(args[2], src), _const(args[3])
                if path is not None:
                    section(path.rpartition(".")[0])["uses"].append((path, kind))
    return sections


def plugin_options_markdown() -> str:
    from workbench.registry import KINDS, default_registry

    reg = default_registry()
    out = []
    for kind in KINDS:
        names = reg.names(kind)
        if not names or kind == "quantities":
            continue
        out.append(f"### `{kind}` plugins\n")
        for name in names:
            try:
                cls = reg.get(kind, name)
            except Exception as exc:  # noqa: BLE001 - a broken plugin is listed as such
                out.append(f"* `{name}`: broken ({exc})\n")
                continue
            opts = getattr(cls, "options", ())
            out.append(f"**`{name}`**: {getattr(cls, 'description', '')}\n")
            if opts:
                out.append(_table(("option", "type", "default", "unit", "bounds / choices", "description"),
                                  [(f"`{o.name}`", getattr(o.type, "__name__", o.type), o.default, o.unit or "",
                                    _bounds(o), o.description) for o in opts]))
            out.append("")
    return "\n".join(out)


def _bounds(o) -> str:
    parts = []
    if getattr(o, "low", None) is not None:
        parts.append(f">= {o.low}")
    if getattr(o, "high", None) is not None:
        parts.append(f"<= {o.high}")
    if getattr(o, "choices", None):
        parts.append("one of " + ", ".join(map(str, o.choices)))
    return "; ".join(parts)


def case_reference_markdown() -> str:
    try:
        schema = importlib.import_module("workbench.case.schema")
    except ImportError:
        schema = None
    if schema is not None and hasattr(schema, "reference_markdown"):
        return schema.reference_markdown()
    out = ["!!! note \"Generated from the loader\"\n    This reference is read from the loader's own key "
           "lists and checks (`workbench/case/*.py`) and the plugins' declared options at build time.\n"]
    sections = loader_keys()
    order = sorted(sections, key=lambda p: (p.count("."), p))
    for path in order:
        s = sections[path]
        if not (s["keys"] or s["numbers"] or s["choices"] or s["uses"]):
            continue
        out.append(f"### `{path or '(top level)'}`\n")
        if s["keys"]:
            out.append("Keys: " + ", ".join(f"`{k}`" for k in s["keys"]) + "\n")
        if s["numbers"]:
            out.append(_table(("value", "unit", "bounds", "default"),
                              [(f"`{p}`", u or "1", b, d) for p, u, b, d in s["numbers"]]))
        if s["choices"]:
            out.append(_table(("choice", "one of", "default"), [(f"`{p}`", c, d) for p, c, d in s["choices"]]))
        if s["uses"]:
            out.append("Plugin blocks (`use: NAME` and the plugin's options, below): "
                       + ", ".join(f"`{p}` ({k})" for p, k in s["uses"]) + "\n")
    out.append("## Plugin options\n")
    out.append("A `use:` block names a plugin and gives its options; a plugin's float options are also the "
               "input quantities `forces.<plugin>.<option>` (level 1, level 2, sweeps and studies can set them).\n")
    out.append(plugin_options_markdown())
    return "\n".join(out)


# --- NBODY -------------------------------------------------------------------------------------
# how the deck importer converts the variables that need more than one key (workbench/nbody_deck/importer.py)
NBODY_CONVERTED = {
    "NUMBOD": "`model.forces`: NUMBOD(1) the `point-mass` body; NUMBOD(2..7) the `n-body` force's `bodies`",
    "OBLATE": "`model.forces`: `{use: oblate-earth}`",
    "ROTATE": "`model.forces`: `{use: earth-rotation}`",
    "EPHEM": "`initial_state.ephemeris` (departure) and, with NOPT 1, `level1.arrival`",
    "VMASS": "`vehicle.stages[i].mass` (VMASS(i) < 0: `mass_drop`)", "ISP": "`vehicle.stages[i].isp`",
    "TB": "`vehicle.stages[i].duration` (TB < 0: `end_time`)",
    "NOPT": "`level1.preset` (1-5) or `level1.nopt` (6, 7; negative: finite-difference partials)",
    "PFLOW": "`vehicle.stages[i].flow_rate`", "TW": "`vehicle.stages[i].thrust_to_weight`",
    "KE": "`vehicle.tankage_factor` (electric: `vehicle.electric.tankage`)",
    "STRUCT": "`vehicle.structure_factor` (electric: `vehicle.electric.structure`)",
    "REFA": "`vehicle.stages[i].reference_area`", "AEXIT": "`vehicle.stages[i].exit_area`",
    "CD0C": "`vehicle.aerodynamics.drag0`", "CDIC": "`vehicle.aerodynamics.drag_induced`",
    "CLC": "`vehicle.aerodynamics.lift`", "SPIR": "`vehicle.spiral`",
    "VC1": "`vehicle.launch.circular_speed` (or `vehicle.spiral.circular_speed`)",
    "DTOFFJ": "`epoch: {julian_day, fraction}` (TDB)", "TOFFT": "`epoch: {julian_day, fraction}`",
    "R": "`initial_state.position`", "V": "`initial_state.velocity`",
    "E": "`initial_state.elements.eccentricity`", "OMEGA": "`initial_state.elements.argument_of_pericenter`",
    "NODE": "`initial_state.elements.node`", "INCL": "`initial_state.elements.inclination`",
    "MA": "`initial_state.elements.mean_anomaly`", "RECTUM": "`initial_state.elements.semilatus_rectum`",
    "ALFCOE": "`vehicle.stages[i].alpha_table`", "ALPHAC": "`vehicle.stages[i].alpha_reference: circumferential`",
    "BETA": "`vehicle.stages[i].beta`", "COAST": "`vehicle.stages[i].coast`",
    "KBODYS": "no key: every body of the `n-body` force is in the adjoint equations here (a deck's KBODYS "
              "is noted); with `oblate-earth` or `aerodynamics` the importer sets `model.adjoints: nbody`, "
              "NBODY's reduced adjoints without the Earth and air terms (l. 462)",
    "LAMDA": "`costates.lambda_v`, `costates.lambda_r`, `costates.lambda_m`",
    "PS": "`costates.psi0`", "DPS": "`costates.psi_dot0`", "KAPPA": "`costates.kappa0`",
    "DKAPPA": "`costates.kappa_dot0`", "LAM": "`costates.lambda0`", "ALF": "`vehicle.stages[i].fixed_angles`",
    "MODEI": "the form of `initial_state` (position/velocity, `elements`, `earth_fixed`) and "
             "`model.formulation: {use: orbit-elements}` (MODEI = -2)",
    "STEP": "`vehicle.stages[i].step`", "LOOKX": "`events[i].quantity`", "XLOOK": "`events[i].equals`",
    "ENDX": "`events[i].action`", "LOOKSW": "`events[i].armed_when.quantity`",
    "SWLOOK": "`events[i].armed_when.above`", "IA": "`level1.vary` (quantity names)",
    "IB": "`level1.match` (quantity names)", "DESIRE": "`level1.match.<q>` (its target; `target.<q>`)",
    "WEIGHT": "`level1.match.<q>.weight`", "NBVP": "`level1.nbvp`",
    "OPTA": "`level1.optimize: [flow_rate]`", "OPTC": "`level1.optimize: [isp]`",
    "OPTVB1": "`level1.optimize: [launch_speed]`", "OPTVB2": "`level1.optimize: [retro_speed]`",
    "IAA": "`level2.vary`, or the swept quantities of `sweep` (quantity names)",
    "IBB": "`level2.objective` / `sweep.criterion`", "PERT2": "`level2.vary[i].perturbation`",
    "NSWEEP": "`sweep.quantity` (manual sweep over stacked data sets)",
    "SVALUE": "`sweep.values` (automatic) or `sweep.to` (multidimensional)",
    "XMASS": "`forces.n-body.xmass` (the `n-body` force's option)", "ETOL": "`model.formulation.e_tol`",
}


def nbody_variables_markdown() -> str:
    from workbench.nbody_deck.variables import VARIABLES

    rows = []
    for v in VARIABLES:
        if v.unsupported:
            where = f"not available: {v.unsupported}"
        elif v.key:
            where = "`" + ".".join(v.key) + "`"
        else:
            where = NBODY_CONVERTED.get(v.name, "converted by the deck importer")
        size = f"({v.size})" if v.size > 1 else ""
        rows.append((f"`{v.name}{size}`", v.location or "", where, f"`{v.quantity}`" if v.quantity else "",
                     v.lines))
    return _table(("NBODY input", "COMMON", "case key", "quantity", "manual lines"), rows)


def _quantities_table(heads, row, keep=lambda q: True) -> str:
    from workbench import quantities as Q

    return _table(heads, [row(q) for q in Q.all_quantities() if keep(q)])


def nbody_common_markdown() -> str:
    return _quantities_table(("NBODY name and COMMON location", "quantity", "kind", "unit", "description"),
                             lambda q: (q.nbody, f"`{q.name}`", q.kind, q.unit, q.description), lambda q: q.nbody)


def quantities_markdown() -> str:
    return _quantities_table(("quantity", "kind", "unit", "NBODY", "description"),
                             lambda q: (f"`{q.name}`", q.kind, q.unit, q.nbody, q.description)) + \
        "\nStage quantities exist for every stage (`stage[2].isp`, `stage[3].duration`, ...); every float " \
        "option of a force plugin is the input `forces.<plugin>.<option>`; `target.<q>` is the level-1 " \
        "target of a matched quantity.\n"


GENERATORS = {"case-reference": case_reference_markdown, "nbody-variables": nbody_variables_markdown,
              "nbody-common": nbody_common_markdown, "quantities": quantities_markdown}


def on_page_markdown(markdown, page, config, files):
    """Replace each marker with its generated Markdown."""
    def fill(m):
        name = m.group(1)
        if name not in GENERATORS:
            raise KeyError(f"{page.file.src_uri}: unknown generated section {name!r} (known: {', '.join(GENERATORS)})")
        return GENERATORS[name]()

    return MARKER.sub(fill, markdown)


if __name__ == "__main__":
    print(GENERATORS[sys.argv[1]]())
