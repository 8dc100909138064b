"""The TUI's headless helpers: comment-keeping YAML edits, the form specs, the case
store and history, run jobs, plot data and templates (no terminal needed)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from workbench.case import loads_case
from workbench.errors import WorkbenchError
from workbench.options import Option
from workbench.registry import Registry, default_registry
from workbench.tui import formspec, jobs, plotdata, store, templates, yamledit


EXAMPLE1 = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
TEXT = EXAMPLE1.read_text()


def _diff(a: str, b: str) -> list[tuple[str, str]]:
    """Changed lines (old, new) of two texts of the same length in lines."""
    return [(x, y) for x, y in zip(a.splitlines(), b.splitlines()) if x != y]


# --- yamledit ----------------------------------------------------------------------
def test_splice_keeps_comments_and_layout():
    new, rewritten = yamledit.set_value(TEXT, ("vehicle", "stages", 0, "isp"), yamledit.scalar("4500 s"))
    assert not rewritten
    assert _diff(TEXT, new) == [("      isp: 5000 s            # ISP", "      isp: 4500 s            # ISP")]
    new, _ = yamledit.set_value(TEXT, ("initial_state", "velocity", 1), yamledit.scalar("30 km/s"))
    assert "  velocity: [0 m/s, 30 km/s, 0 m/s]" in new.splitlines()


def test_insert_wrap_and_delete():
    new, rw = yamledit.set_value(TEXT, ("level1", "solver", "max_cutbacks"), "4")
    assert not rw and "    use: nbody-hybrid\n    max_cutbacks: 4\n" in new
    new, rw = yamledit.set_value(TEXT, ("level1", "match", "v", "weight"), yamledit.scalar("10 m/s"),
                                 wrap_key="target")
    assert not rw and "    v: {target: 16570 m/s, weight: 10 m/s}\n" in new
    new, rw = yamledit.delete(TEXT, ("model", "integrator", "erlimt"))
    assert not rw and "erlimt" not in new and "eref: 1.0e-4        # EREF" in new
    new, rw = yamledit.delete(TEXT, ("level1", "match", "gamma", "weight"))
    assert not rw and "    gamma: {target: 30 deg}   # WEIGHT(3) = 365\n" in new
    new, rw = yamledit.delete(TEXT, ("vehicle", "stages", 0, "duration"))  # the dash's own line
    assert not rw and "    - mass: 1000 kg          # VMASS\n" in new
    new, rw = yamledit.set_value(TEXT, ("events",), "[]")  # a new top-level key
    assert not rw and new.endswith("events: []\n")


def test_duplicate_item_then_delete_is_identity():
    two, rw = yamledit.duplicate_item(TEXT, ("vehicle", "stages"), 0)
    assert not rw and two.count("thrust_to_weight: 2.0e-4   # TW") == 2
    assert len(loads_case(two).stages) == 2
    back, rw = yamledit.delete(two, ("vehicle", "stages", 1))
    assert not rw and back == TEXT


def test_fallback_rewrites_and_says_so():
    text = "name: x\nlist:\n  - a\n  - b\n"
    new, rewritten = yamledit.set_value(text, ("list",), "[c]")  # a block list replaced whole
    assert rewritten and new == "name: x\nlist: [c]\n"


@pytest.mark.parametrize("typed, written", [("30 deg", "30 deg"), ("1.0e-4", "1.0e-4"), ("true", "true"),
                                             ("a: b", '"a: b"'), ("x # y", '"x # y"'), ("[1, 2]", '"[1, 2]"'),
                                             ("", '""')])
def test_scalar_cannot_break_the_document(typed, written):
    assert yamledit.scalar(typed) == written


# --- formspec ----------------------------------------------------------------------
def test_form_sections_of_example1():
    case = loads_case(TEXT)
    sections = {s.title: s for s in formspec.build(TEXT, default_registry(), case)}
    # every section of the schema, in a case file's order; the ones the case lacks are added by one action
    assert list(sections)[:3] == ["Model", "Vehicle", "Stage 1"] and list(sections)[-2:] == ["Case", "More sections"]
    add = sections["More sections"].actions[0]
    assert (add.label, add.choices[:3]) == ("Add section", ("vehicle.aerodynamics", "vehicle.electric",
                                                             "vehicle.launch"))
    assert {"level2", "sweep", "vehicle.spiral", "vehicle.capture", "events", "level1.start"} <= set(add.choices)
    assert "initial_state.earth_fixed" not in add.choices  # position and velocity given: the other forms hidden
    fields = {f.key: f for s in sections.values() for f in s.fields}
    isp = fields["vehicle.stages[1].isp"]
    assert (isp.value, isp.unit) == ("5000 s", "s") and "specific impulse" in isp.help
    assert fields["level1.match.gamma.target"].value == "30 deg"
    assert fields["level1.match.gamma.weight"].value == "365 deg"
    assert fields["level1.match.r"].unit == "m" and fields["level1.match.r.weight"].wrap_key == "target"
    assert fields["model.integrator.eref"].default == "0.0001"  # from NbodyRK4.options
    assert fields["level1.solver.use"].choices == tuple(default_registry().names("solvers"))
    assert "costate.lambda_v.x" in sections["Level 1"].note  # what the preset varies


def test_form_fields_come_from_declared_options():
    class ThirdPartyIntegrator:
        description = "a plugin from another package"
        options = (Option("order", int, 8, low=2, description="method order"),
                   Option("dense", bool, False, description="dense output"),
                   Option("scheme", str, "a", choices=("a", "b"), description="tableau"))

    reg = Registry(extra={"integrators": {"thirdparty-rk": ThirdPartyIntegrator}})
    text = TEXT.replace("use: nbody-rk4\n    error_test: all     # NBODY's rule: the partials take part in "
                        "the step-size test too\n    eref: 1.0e-4        # EREF, NBODY default; ERLIMT = "
                        "3 EREF = 3e-4, NBODY's default\n", "use: thirdparty-rk\n")
    assert "thirdparty-rk" in text
    fields = {f.key: f for s in formspec.build(text, reg) for f in s.fields}
    assert fields["model.integrator.order"].kind == "text" and fields["model.integrator.order"].default == "8"
    assert fields["model.integrator.dense"].kind == "bool"
    assert fields["model.integrator.scheme"].choices == ("a", "b")
    new, _ = formspec.set_field(text, fields["model.integrator.order"], "1", reg)
    with pytest.raises(WorkbenchError, match=r"model.integrator.order: expected a value >= 2"):
        loads_case(new, None, reg)


def test_form_actions():
    sections = formspec.build(TEXT, default_registry())
    add_target = next(a for s in sections for a in s.actions if a.label == "Add target")
    new, _ = formspec.apply_action(TEXT, add_target, "mass")
    assert "    mass: 0\n" in new
    with pytest.raises(WorkbenchError, match="they must be equal"):
        loads_case(new)
    add_var = next(a for s in sections for a in s.actions if a.label == "Add variable")
    both, _ = formspec.apply_action(new, add_var, "stage[1].duration")
    assert '  vary: ["stage[1].duration"]\n' in both  # quoted: brackets are flow syntax
    assert loads_case(both).level1.vary[-1] == "stage[1].duration"


# --- store, jobs, plot data, templates ------------------------------------------------
def test_discover_and_history(tmp_path):
    (tmp_path / "a.yaml").write_text(TEXT)
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "bad.yml").write_text("vehicle: [\n")
    entries = store.discover([tmp_path])
    assert [e.kind for e in entries] == ["level 1", "invalid"]
    assert "YAML syntax" in entries[1].error
    hist = store.History(tmp_path / "state" / "history.jsonl")
    hist.add({"file": str((tmp_path / "a.yaml").resolve()), "status": "converged", "payload_ratio": 0.6285,
              "runs": 3})
    again = store.History(tmp_path / "state" / "history.jsonl")
    assert store.short_result(again.last(tmp_path / "a.yaml")) == "converged 0.62850, 3 runs"
    again.rename(tmp_path / "a.yaml", tmp_path / "b.yaml")
    assert store.History(tmp_path / "state" / "history.jsonl").last(tmp_path / "b.yaml")["runs"] == 3


def test_execute_turns_failures_into_messages():
    case = loads_case(TEXT)

    def broken(case, registry, observer, should_stop):
        raise ZeroDivisionError("a plugin bug")

    job = jobs.execute(jobs.RunJob(1, case, None), broken)
    assert job.status == "failed" and job.error == "ZeroDivisionError: a plugin bug"

    def refused(case, registry, observer, should_stop):
        raise WorkbenchError("bad input")

    assert jobs.execute(jobs.RunJob(2, case, None), refused).error == "bad input"


def test_templates_are_valid_and_plot_data():
    kinds = {}
    for name in templates.TEMPLATES:
        case = loads_case(templates.render(name, "A: name with a colon"))
        assert case.name == "A: name with a colon"
        e = case.electric
        kinds[name] = (case.mode, case.sweep.scheme if case.sweep else None,
                       e is not None and e.launch and e.capture, case.initial_form == "earth-fixed")
    # one per kind of case the bundled examples show
    assert {k[:2] for k in kinds.values()} >= {("level1", None), ("trajectory", None), ("level2", None),
                                              ("sweep", "manual"), ("sweep", "automatic"),
                                              ("sweep", "multidimensional"), ("sweep", "grid")}
    assert any(electric for _, _, electric, _ in kinds.values())  # electric, with launch and capture
    assert any(launch for *_, launch in kinds.values())  # a launch vehicle
    case = loads_case(templates.render("single trajectory (optimal steering)", "t"))
    from workbench.runners import run

    result = run(case)
    plane, kap, mass = plotdata.specs(case, result)
    assert [s.label for s in plane.series] == ["trajectory", "departure orbit"]
    assert plane.series[0].x[0] == pytest.approx(1.49597893e11 / plotdata.AU)
    assert kap.series[-1].right and set(kap.series[-1].y) <= {0.0, 1.0}
    assert mass.series[0].y[0] == pytest.approx(1000.0)
    assert plotdata.target_radius(loads_case(TEXT)) == pytest.approx(7.0528e11)
    assert math.isclose(plane.series[1].x[0], plane.series[0].x[0], rel_tol=1e-9)


def test_form_adds_the_sections_and_plugins_a_case_lacks():
    """Every section the schema declares is in the form; Add writes its template (or a
    chosen plugin's block) and the case still loads."""
    sections = formspec.build(TEXT, default_registry())
    actions = {a.label: a for s in sections for a in s.actions}
    for label, chosen, check in (("Add section", "level2", lambda c: c.mode == "level2"),
                                 ("Add section", "sweep", lambda c: c.sweep.scheme == "manual"),
                                 ("Add section", "vehicle.electric", lambda c: c.electric is not None),
                                 ("Add section", "events", lambda c: c.events[0].quantity == "r"),
                                 ("Add ephemeris", "nbody-table1", lambda c: c.ephemeris.name == "nbody-table1"),
                                 ("Add force", "third-body", lambda c: c.forces[-1].name == "third-body")):
        new, _ = formspec.apply_action(TEXT, actions[label], chosen)
        assert check(loads_case(new)), label
