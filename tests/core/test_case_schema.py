"""The case schema as data (workbench.case.schema): every key of every case file is
declared, the declarations agree with what the loader does, a plugin's section (at the top
or inside a core section) is validated, documented and shown in the form from its
declaration alone, and the reference renders every section."""

import dataclasses
from pathlib import Path

import pytest
import yaml

from workbench.case import loads_case, model
from workbench.case import schema as S
from workbench.case.loader import LEVEL1, LEVEL2, OUTPUT, START, SWEEP
from workbench.errors import CaseError
from workbench.registry import Registry
from workbench.runners import run
from workbench.tui import formspec

ROOT = Path(__file__).resolve().parents[2]
CASE_FILES = sorted((ROOT / "cases").rglob("*.yaml")) + sorted((ROOT / "plugins").rglob("cases/*.yaml"))
EXAMPLE1 = (ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml").read_text()


def _undeclared(decls, decl, node, path) -> list[str]:
    """Keys of ``node`` the declaration ``decl`` (and the ones below it) do not name."""
    out = []
    if not isinstance(node, dict):
        return out
    for key, value in node.items():
        where = f"{path}.{key}" if path else key
        try:
            k = decl.key(key)
        except KeyError:
            child = decls.get(f"{decl.path}.{key}" if decl.path else key) or decls.get(f"{key}[i]")
            if child is None:
                out.append(where)
            else:
                out += _walk(decls, child, value, where)
            continue
        if k.type in ("section", "sections"):
            out += _walk(decls, decls[k.section], value, where)
    return out


def _walk(decls, decl, value, where):
    if decl.repeated and isinstance(value, list):
        return [x for i, item in enumerate(value) for x in _undeclared(decls, decl, item, f"{where}[{i + 1}]")]
    return _undeclared(decls, decl, value, where)


@pytest.mark.parametrize("path", CASE_FILES, ids=[p.name for p in CASE_FILES])
def test_every_key_of_every_case_is_declared(path):
    decls = S.by_path()
    assert _undeclared(decls, decls[S.ROOT], yaml.safe_load(path.read_text()), "") == []


def test_declared_defaults_are_the_loaders():
    """A declared default is what the case model holds when the key is absent."""
    pairs = [(LEVEL1, model.Level1Spec, ("tolerance", "erstar", "maxnum", "partials", "perturbation",
                                          "search_step")),
             (LEVEL2, model.Level2Spec, ("objective", "tolerance", "max_error", "max_cutbacks")),
             (SWEEP, model.SweepSpec, ("target_error", "max_error", "first_step", "max_growth", "max_cutbacks",
                                       "fit_order", "fit_points")),
             (START, model.StartSpec, ("method", "samples", "seed", "smoothing", "epsilon", "criterion",
                                       "maximize", "thrust_start"))]
    for decl, spec, keys in pairs:
        defaults = {f.name: f.default for f in dataclasses.fields(spec)}
        for key in keys:
            assert decl.key(key).default == defaults[key], (decl.path, key)
    bare = loads_case(EXAMPLE1.split("\noutput:")[0] + "\n")  # the output section is the file's last
    assert (bare.output_steps, bare.output_interval) == (OUTPUT.key("steps").default, OUTPUT.key("interval").default)


def test_counts_and_reference():
    n_sections, n_keys = S.counts()
    core = S.core_sections()
    assert len(core) == 24 and sum(len(s.keys) for s in core) == 165  # as declared (the reference's size;
    # the stage's right_ascension and declination of steering: inertial among them; level1.start.thrust_start
    # and level1.start.draw)
    assert n_sections >= len(core) and n_keys >= 165
    ref = S.reference_markdown()
    for sec in S.sections():
        assert f": `{sec.path}`" in ref or sec.path == S.ROOT
        for k in sec.keys:
            assert f"| `{sec.path}.{k.name}` |" in ref or f"| `{k.name}` |" in ref
    assert "| `vehicle.stages[i].isp` | number | s |  | > 0 s | `stage[i].isp` | specific impulse (required for a " \
           "thrusting stage); NBODY ISP |" in ref
    # the use: blocks' keys: every installed plugin's options
    assert "**`use: nbody-rk4`** (integrator)" in ref and "| `eref` | float |" in ref
    assert "**`use: point-mass`** (force)" in ref
    assert "One of: `position`, `velocity`; `earth_fixed`; `ephemeris`; `elements`." in ref


SAIL = S.Section("vehicle.sail", "Solar sail", (
    S.Key("area", unit="m^2", low=0.0, strict_low=True, required=True, quantity="sail.area",
          doc="sail area"),
    S.Key("reflective", "flag", default=True, doc="a mirror (else black)"),
), owner="sail-plugin", doc="a sail declared by a plugin", template="{area: 100 m^2}")


def test_a_plugin_section_inside_a_core_section_needs_no_core_code():
    reg = Registry(extra={"sections": {"sail": SAIL}})
    text = EXAMPLE1.replace("vehicle:\n", "vehicle:\n  sail: {area: 25 m^2}\n")
    case = loads_case(text, "x.yaml", reg)
    assert dict(case.sections["vehicle.sail"]) == {"area": 25.0, "reflective": True}
    assert case.inputs["sail.area"] == 25.0  # an input: level 2 and sweeps may set it
    with pytest.raises(CaseError) as exc:
        loads_case(text.replace("area: 25 m^2", "area: 25 m^2, colour: red"), "x.yaml", reg)
    line = text.splitlines().index("  sail: {area: 25 m^2}") + 1
    assert str(exc.value) == f"x.yaml:{line}: vehicle.sail.colour: unknown key 'colour' (allowed: area, reflective)"
    with pytest.raises(CaseError) as exc:  # without the plugin the key is unknown, and the allowed ones listed
        loads_case(text, "x.yaml")
    assert "vehicle.sail: unknown key 'sail' (allowed: stages, aerodynamics, tankage_factor" in str(exc.value)
    # the form shows it from the declaration, and offers it where the case lacks it
    fields = {f.key: f for s in formspec.build(text, reg) for f in s.fields}
    assert fields["vehicle.sail.area"].unit == "m^2" and fields["vehicle.sail.reflective"].kind == "bool"
    titles = {s.title: s for s in formspec.build(EXAMPLE1, reg)}
    assert "vehicle.sail" in titles["More sections"].actions[0].choices
    assert "## Solar sail: `vehicle.sail`" in S.reference_markdown(reg)


def test_a_plugin_section_input_can_be_swept():
    reg = Registry(extra={"sections": {"sail": SAIL}})
    text = EXAMPLE1.replace("vehicle:\n", "vehicle:\n  sail: {area: 25 m^2}\n") + \
        "sweep:\n  scheme: manual\n  quantity: sail.area\n  values: [30 m^2]\n"
    case = loads_case(text, "x.yaml", reg)
    assert case.sweep.quantities == ("sail.area",) and case.sweep.values == ((30.0,),)


def test_an_unknown_top_level_key_lists_the_installed_sections():
    with pytest.raises(CaseError) as exc:
        loads_case(EXAMPLE1 + "no_such_section: {}\n", "x.yaml")  # (midcourse is a mode's section now)
    message = str(exc.value)
    assert "unknown key 'no_such_section' (allowed: schema, name, description, reference, mode, epoch, model, " \
           "vehicle, initial_state, costates, events, level1, level2, sweep, output" in message


def test_a_mode_is_chosen_by_name_and_checked():
    with pytest.raises(CaseError) as exc:
        loads_case(EXAMPLE1 + "mode: nowhere\n", "x.yaml")
    message = str(exc.value)
    assert message.startswith(f"x.yaml:{EXAMPLE1.count(chr(10)) + 1}: mode: expected an installed analysis mode (")
    listed = message[message.index("(") + 1:message.rindex(")")].split(", ")
    assert listed == sorted(listed) and {"level1", "level2", "sweep", "trajectory"} <= set(listed)
    assert message.endswith("), got 'nowhere'")
    case = loads_case(EXAMPLE1 + "mode: level1\n", "x.yaml")
    assert case.mode == "level1" == case.structure
    with pytest.raises(CaseError, match=r"mode: the trajectory mode does not apply to this case \(this case's "
                                        r"structure is level1\)"):
        loads_case(EXAMPLE1 + "mode: trajectory\n", "x.yaml")


def test_a_plugin_mode_is_chosen_by_applies_and_runs():
    from workbench.plugin import run_structure

    class Twice:
        description = "the case's own problem, twice"
        options = ()
        section = S.Section("twice", "Twice", (S.Key("note", "text", default=""),), owner="twice-plugin")

        def applies(self, case):
            return "twice" in case.sections

        def run(self, case, registry, observer=None, should_stop=None):
            first = run_structure(case, registry)
            result = run_structure(case, registry)
            result.mode, result.block = "twice", {"first": first.status, "note": case.sections["twice"]["note"]}
            return result

    reg = Registry(extra={"modes": {"twice": Twice}})
    case = loads_case(EXAMPLE1.replace("level1:", "twice: {note: hello}\nlevel1:"), "x.yaml", reg)
    assert case.mode == "twice" and case.structure == "level1"
    result = run(case, reg)
    assert result.status == "converged" and result.to_json()["twice"] == {"first": "converged", "note": "hello"}


def test_a_plugin_section_inside_every_stage():
    sail = S.Section("vehicle.stages[i].sail", "Stage sail", (
        S.Key("area", unit="m^2", low=0.0, required=True, quantity="stage[i].sail_area", doc="sail area"),),
        owner="sail-plugin")
    reg = Registry(extra={"sections": {"stage-sail": sail}})
    text = (ROOT / "cases" / "nbody" / "example4_nuclear_shuttle.yaml").read_text()
    lines = text.splitlines()
    second = [i for i, line in enumerate(lines) if line.startswith("    - duration:")][1]  # stage 2's first line
    lines.insert(second + 1, "      sail: {area: 3 m^2}")
    case = loads_case("\n".join(lines) + "\n", "x.yaml", reg)
    assert dict(case.sections["vehicle.stages[2].sail"]) == {"area": 3.0}
    assert case.inputs["stage[2].sail_area"] == 3.0 and "stage[1].sail_area" not in case.inputs
    bad = "\n".join(lines).replace("{area: 3 m^2}", "{area: -3 m^2}")
    with pytest.raises(CaseError) as exc:
        loads_case(bad, "x.yaml", reg)
    assert str(exc.value) == f"x.yaml:{second + 2}: vehicle.stages[2].sail.area: expected a value >= 0 m^2, got '-3 m^2'"
    fields = {f.key: f for s in formspec.build("\n".join(lines), reg) for f in s.fields}
    assert fields["vehicle.stages[2].sail.area"].unit == "m^2" and "vehicle.stages[1].sail.area" not in fields


def test_the_core_reference_leaves_the_plugins_out():
    core = S.reference_markdown(core_only=True)
    assert "## Stage: `vehicle.stages[i]`" in core and "declared by the plugin" not in core
    assert core.count("\n## ") == len(S.core_sections()) + 1  # and the plugin blocks' options
