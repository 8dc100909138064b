"""Contract tests over the registry: every registered plugin of every kind against its
kind's protocol (workbench.protocols), with its declared options valid as declared; and
the plugins that break are refused with their name and the reason, never a traceback:
an import error, a wrong signature, a name registered twice, another plugin API."""

import sys
import textwrap
from importlib.metadata import EntryPoint

import pytest

from workbench import cli, plugin
from workbench.case.schema import Section
from workbench.errors import PluginError
from workbench.options import Option, validate
from workbench.protocols import BY_KIND, contract_problems
from workbench.registry import API_VERSION, KINDS, Registry

REGISTRY = Registry()
PLUGINS = [(kind, name) for kind in KINDS for name in REGISTRY.names(kind)]


def test_every_kind_has_plugins_and_a_protocol():
    assert set(BY_KIND) | {"sections"} == set(KINDS)
    empty = {kind for kind in KINDS if not REGISTRY.names(kind)}
    assert empty <= {"sections"}, empty  # the example package adds the exporter and a mode


@pytest.mark.parametrize("kind, name", PLUGINS, ids=[f"{k}:{n}" for k, n in PLUGINS])
def test_registered_plugin_keeps_its_protocol(kind, name):
    obj = REGISTRY.get(kind, name)  # loading checks the API version and the protocol already
    assert contract_problems(kind, obj) == []
    if kind == "sections":
        assert all(isinstance(s, Section) for s in (obj if isinstance(obj, tuple) else (obj,)))
        return
    assert isinstance(obj, type) and isinstance(obj.description, str) and obj.description
    assert isinstance(BY_KIND[kind], type) and issubclass(obj, object)
    options = tuple(obj.options)
    assert all(isinstance(o, Option) for o in options)
    assert len({o.name for o in options}) == len(options)
    if not any(o.required for o in options):
        # the declared defaults pass the declared checks (None: "not given") and build the plugin
        given = {o.name: o.default for o in options if o.default is not None}
        values = validate(options, given, lambda key, message: pytest.fail(f"{name}.{key}: {message}"))
        if kind not in ("forces",):  # force terms may resolve values from the case (point-mass's body)
            obj(**values)
    section = getattr(obj, "section", None)
    assert section is None or isinstance(section, Section)


def _module(tmp_path, monkeypatch, name, source):
    (tmp_path / f"{name}.py").write_text(textwrap.dedent(source))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, name, raising=False)


def _registry_with(kind, name, value):
    reg = Registry()
    reg._eps[kind][name] = EntryPoint(name, value, f"workbench.{kind}")
    return reg


def test_a_plugin_for_another_api_is_refused_naming_both_versions(tmp_path, monkeypatch):
    _module(tmp_path, monkeypatch, "future_solver", '''
        plugin_api = "2.0"

        class Solver:
            description = "from the future"
            options = ()

            def solve(self, problem, x0):
                pass
    ''')
    reg = _registry_with("solvers", "future", "future_solver:Solver")
    with pytest.raises(PluginError) as exc:
        reg.get("solvers", "future")
    assert str(exc.value) == ("solver plugin 'future' (future_solver:Solver) is refused: it is built for plugin "
                              f"API 2.0, and this workbench has plugin API {API_VERSION}")
    assert API_VERSION == plugin.API_VERSION == "1.0"


def test_a_wrong_signature_is_named(tmp_path, monkeypatch):
    _module(tmp_path, monkeypatch, "bad_mode", '''
        class Mode:
            description = "runs nothing"
            options = ()

            def applies(self, case):
                return False

            def run(self, case):
                pass
    ''')
    reg = _registry_with("modes", "bad", "bad_mode:Mode")
    with pytest.raises(PluginError) as exc:
        reg.get("modes", "bad")
    assert str(exc.value) == ("mode plugin 'bad' (bad_mode:Mode) does not implement the modes protocol: "
                              "run(self, case) cannot take the protocol's arguments run(self, case, registry, "
                              "observer: 'Callable | None' = None, should_stop: 'Callable[[], bool] | None' = None)")


def test_a_missing_method_and_an_import_error_are_named(tmp_path, monkeypatch):
    _module(tmp_path, monkeypatch, "half_exporter", '''
        class Exporter:
            description = "writes nothing"
            options = ()
    ''')
    reg = _registry_with("exporters", "half", "half_exporter:Exporter")
    with pytest.raises(PluginError, match=r"exporter plugin 'half' \(half_exporter:Exporter\) does not implement "
                                          r"the exporters protocol: missing class attribute 'suffix'; missing "
                                          r"method export\(self, result, case, path\)"):
        reg.get("exporters", "half")
    reg = _registry_with("forces", "gone", "no_such_module_abc:Force")
    with pytest.raises(PluginError, match=r"force plugin 'gone' \(no_such_module_abc:Force\) failed to load: "
                                          r"ModuleNotFoundError: No module named 'no_such_module_abc'"):
        reg.get("forces", "gone")


def test_a_name_registered_twice_is_refused_naming_both(monkeypatch):
    import workbench.registry as R

    real = R.entry_points

    def doubled(group):
        eps = list(real(group=group))
        if group == "workbench.solvers":
            eps.append(EntryPoint("trust-region", "other_package.solvers:TrustRegion", group))
        return eps

    monkeypatch.setattr(R, "entry_points", doubled)
    reg = Registry()
    with pytest.raises(PluginError) as exc:
        reg.get("solvers", "trust-region")
    assert str(exc.value).startswith("solver plugin 'trust-region' is registered twice, for different objects: "
                                     "wb_builtin.trust_region:TrustRegion (from trajectory-workbench); "
                                     "other_package.solvers:TrustRegion")
    assert [(k, n) for k, n, _ in reg.problems()] == [("solvers", "trust-region")]


def test_workbench_plugins_reports_a_broken_plugin_without_a_traceback(tmp_path, monkeypatch, capsys):
    _module(tmp_path, monkeypatch, "raising_force", '''
        raise RuntimeError("this plugin needs a licence file")
    ''')
    reg = _registry_with("forces", "licensed", "raising_force:Force")
    monkeypatch.setattr(cli, "default_registry", lambda: reg)
    assert cli.main(["plugins"]) == 0
    out = capsys.readouterr().out
    assert ("  licensed: broken (force plugin 'licensed' (raising_force:Force) failed to load: RuntimeError: this "
            "plugin needs a licence file)") in out
    assert "Traceback" not in out and "  point-mass: " in out


def test_a_case_naming_a_broken_plugin_gets_its_reason():
    from pathlib import Path

    from workbench.case import loads_case
    from workbench.errors import CaseError

    reg = _registry_with("solvers", "gone", "no_such_module_abc:Solver")
    example1 = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
    text = example1.read_text().replace("use: nbody-hybrid", "use: gone")
    with pytest.raises(CaseError) as exc:
        loads_case(text, "x.yaml", reg)
    assert ": level1.solver.use: solver plugin 'gone' (no_such_module_abc:Solver) failed to load: " \
           "ModuleNotFoundError" in str(exc.value)


def test_a_section_of_a_broken_mode_plugin_names_the_plugin(tmp_path, monkeypatch):
    from pathlib import Path

    from workbench.case import loads_case
    from workbench.errors import CaseError

    _module(tmp_path, monkeypatch, "broken_mode", '''
        import no_such_dependency_xyz
    ''')
    reg = _registry_with("modes", "midcourse", "broken_mode:Midcourse")
    example1 = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
    with pytest.raises(CaseError) as exc:
        loads_case(example1.read_text() + "midcourse: {}\n", "x.yaml", reg)
    assert "x.yaml:" in str(exc.value) and ": midcourse: unknown key 'midcourse' (allowed: " in str(exc.value)
    assert str(exc.value).endswith("; not loaded: mode plugin 'midcourse' (broken_mode:Midcourse) failed to load: "
                                   "ModuleNotFoundError: No module named 'no_such_dependency_xyz'")


CIRCLE = """
name: one circular revolution
model: {forces: [{use: point-mass, body: earth}], integrator: {use: dp87, rtol: 1.0e-10, atol: 1.0e-6}}
epoch: 2030-01-01T00:00:00 TDB
vehicle: {stages: [{duration: 5553.6 s, mass: 100 kg}]}
initial_state: {position: [6778137 m, 0 m], velocity: [0 m/s, 7668.5635 m/s]}
"""


@pytest.fixture(scope="module")
def flown():
    from workbench.case import loads_case
    from workbench.runners import run

    case = loads_case(CIRCLE, "circle.yaml")
    return case, run(case)


@pytest.mark.parametrize("name", REGISTRY.names("modes"))
def test_every_mode_answers_applies(name, flown):
    case, _ = flown
    assert REGISTRY.get("modes", name)().applies(case) in (True, False)
    assert REGISTRY.get("modes", name)().applies(case) == (name == "trajectory")  # only one applies


@pytest.mark.parametrize("name", REGISTRY.names("exporters"))
def test_every_exporter_writes_a_flight(name, flown, tmp_path):
    case, result = flown
    cls = REGISTRY.get("exporters", name)
    path = tmp_path / f"out{cls.suffix}"
    cls().export(result, case, path)
    assert path.stat().st_size > 0


@pytest.mark.parametrize("name", REGISTRY.names("atmospheres"))
def test_every_atmosphere_gives_a_state(name):
    import math

    T, p, rho, a = REGISTRY.get("atmospheres", name)().state(0.0)
    assert all(math.isfinite(x) and x > 0 for x in (T, p, rho, a))


def test_a_failing_exporter_is_named_and_the_result_kept(tmp_path):
    from dataclasses import replace

    from workbench.case import loads_case
    from workbench.case.model import ExportSpec, OutputSpec, PluginUse
    from workbench.runners import run

    class Failing:
        description, options, suffix = "always fails", (), ".x"

        def export(self, result, case, path):
            raise OSError("disk full")

    reg = Registry(extra={"exporters": {"failing": Failing}})
    case = loads_case(CIRCLE, str(tmp_path / "circle.yaml"), reg)
    case = replace(case, output=OutputSpec(exports=(ExportSpec(PluginUse("failing"), "x.x"),)))
    result = run(case, reg)
    assert result.status == "completed" and result.final_flight.ok
    assert result.message.endswith(f"export failing to {tmp_path / 'x.x'} failed: OSError: disk full")
