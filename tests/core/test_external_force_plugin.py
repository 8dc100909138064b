"""A force term from outside the workbench: the example package's cannonball solar
radiation pressure with its umbra event (plugins/example_thirdparty, its own pyproject.toml,
installed next to the workbench by the test command).

Nothing under workbench/ knows of it: it registers through entry points (a force and a
quantity), imports only ``workbench.plugin``, and takes the built-ins' path: its kernel is
composed into the generated right-hand side, its Jacobian into the adjoint and
variational equations (its Hessian left to the engine's differences), its umbra crossing
is a located switch event with the jump of the sensitivities.

Truth: central differences of its own acceleration (the Jacobian), of whole flights (the
integrated partials across umbra crossings), the shadow geometry at the located crossings,
and a level-1 problem whose targets come from a flight with known costates.
"""

import ast
import math
import tomllib
from importlib.metadata import entry_points
from pathlib import Path

import numpy as np
import pytest

from differences import partials_and_differences
from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.registry import default_registry
from workbench.runners import run

PLUGIN = Path(__file__).resolve().parents[2] / "plugins" / "example_thirdparty"

CASE = """
name: radiation pressure through the umbra
model:
  dimensions: 2
  integrator: {use: dp87, rtol: 1.0e-13, atol: 1.0e-13}
  forces:
    - {use: point-mass, body: earth}
    - use: oblate-earth
    - {use: cannonball-srp, area: 100 m^2, reflectivity: 1.3, sun_phase: 0 deg}
vehicle:
  stages:
    - duration: 3.2 h
      mass: 500 kg
      isp: 2000 s
      flow_rate: 1.0e-5 kg/s
      steering: optimal
      coast: false
initial_state:
  position: [7.0e6 m, 0 m, 0 m]
  velocity: [0 m/s, 7546 m/s, 0 m/s]
costates:
  lambda_v: [0.05, 1.0, 0]
  lambda_r: [1.0e-4, -2.0e-4, 0]
  lambda_m: 1.0
"""


@pytest.fixture(scope="module")
def installed():
    names = default_registry().names("forces")
    assert "cannonball-srp" in names, ("the example plugin is not installed: "
                                       "pip install -e plugins/example_thirdparty (the README's test command does)")


def test_the_package_registers_through_its_own_entry_points(installed):
    meta = tomllib.loads((PLUGIN / "pyproject.toml").read_text())
    eps = meta["project"]["entry-points"]
    assert eps["workbench.forces"] == {"cannonball-srp": "wb_example.srp:CannonballSRP"}
    assert eps["workbench.quantities"] == {"srp": "wb_example.srp:QUANTITIES"}
    assert any(ep.value == "wb_example.srp:CannonballSRP" for ep in entry_points(group="workbench.forces"))
    # it uses the plugin API only: no import of the workbench's internals
    tree = ast.parse((PLUGIN / "wb_example" / "srp.py").read_text())
    imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert {m for m in imported if m and m.startswith("workbench")} == {"workbench.plugin"}


def test_its_jacobian_equals_differences_of_its_acceleration(installed):
    case = loads_case(CASE, "srp.yaml")
    model = FlightModel(case)
    dyn = model.dynamics[0]
    y = model.initial_state(dict(case.inputs))
    p, d = dyn.pack(dict(case.inputs), y), dyn.discrete()
    dyn.module.initialize(0.0, y, p, d)
    srp = next(pl for pl in dyn.structure.forces if pl.c.name == "cannonball-srp")
    k = srp.c.kernels
    u = (0.6, 0.8, 0.0)
    J = np.zeros((3, 10))
    k.jacobian(0.0, y, u, p, srp.o, d, srp.od, J)
    for z in (0, 1, 2, 6):
        h = 1e-6 * (abs(y[z]) if z == 6 else np.linalg.norm(y[:3]))
        yp, ym = y.copy(), y.copy()
        yp[z] += h
        ym[z] -= h
        col = (np.array(k.acceleration(0.0, yp, u, p, srp.o, d, srp.od))
               - np.array(k.acceleration(0.0, ym, u, p, srp.o, d, srp.od))) / (2 * h)
        # the differences' round-off: about 1e-16 of the acceleration over the step
        assert J[:, z] == pytest.approx(col, rel=1e-6, abs=1e-15 * np.linalg.norm(k.acceleration(
            0.0, y, u, p, srp.o, d, srp.od)) / h)
    # the magnitude: P0 C_r A / m at 1 AU (4.56e-6 N/m^2, Montenbruck and Gill, sec. 3.4)
    a = np.linalg.norm(k.acceleration(0.0, y, u, p, srp.o, d, srp.od))
    assert a == pytest.approx(4.56e-6 * 1.3 * 100.0 / 500.0, rel=2e-4)  # |R - R_sun| = 1 AU - 7000 km


def test_the_umbra_crossings_are_located_and_switch_the_force(installed):
    case = loads_case(CASE, "srp.yaml")
    f = FlightModel(case).fly(dict(case.inputs))
    assert f.ok
    cross = f.event_records("shadow")
    assert len(cross) == 4  # two revolutions of 97 minutes, two crossings each
    lit = f.series("srp.lit")
    assert set(lit) == {0.0, 1.0}
    # at each crossing the spacecraft is on the umbra cylinder: |R_perp| = R_earth on the night side
    from wb_example.srp import sun_position

    srp = next(pl for pl in FlightModel(case).dynamics[0].structure.forces if pl.c.name == "cannonball-srp")
    for i in cross:
        s = np.array(sun_position(f.t[i], f.params[0], srp.o))
        s /= np.linalg.norm(s)
        R = f.y[i, :3]
        assert R @ s < 0.0
        assert np.linalg.norm(R - (R @ s) * s) == pytest.approx(6378160.0, abs=1e-3)  # m, the cylinder's edge
    # in the umbra the acceleration lacks the radiation pressure, so the flight differs
    dark = loads_case(CASE.replace("area: 100 m^2", "area: 0 m^2"), "srp0.yaml")
    off = FlightModel(dark).fly(dict(dark.inputs))
    assert np.linalg.norm(f.final_y[:2] - off.final_y[:2]) > 10.0  # m


def test_integrated_partials_across_the_umbra_match_finite_differences(installed):
    case = loads_case(CASE, "srp.yaml")
    model = FlightModel(case)
    names = ["costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_r.x", "costate.lambda_r.y"]
    outputs = ["r", "v", "gamma", "theta"]
    inputs = dict(case.inputs)
    # a step of 1e-3 balances the differences' truncation and the integration noise
    # (rtol 1e-13): measured agreement 2e-7 of the column
    f, G, D = partials_and_differences(model, inputs, names, outputs, 1e-3)
    assert len(f.event_records("shadow")) == 4
    for j, name in enumerate(names):
        assert np.abs(G[:, j] - D[:, j]).max() <= 1e-5 * np.abs(D[:, j]).max(), name


def test_a_level1_problem_with_the_plugin_converges_on_integrated_partials(installed):
    """Targets from a flight with the case's inputs; level 1 starts 2 % off them and finds
    them again (NOPT 2: r, v, gamma, theta after two revolutions; all-propulsion, so the
    flow rate is varied instead of lambda_1, NBODY's rule)."""
    nominal = FlightModel(loads_case(CASE, "srp.yaml")).fly(dict(loads_case(CASE, "srp.yaml").inputs))
    target = {n: nominal.value(n) for n in ("r", "v", "gamma", "theta")}
    text = CASE.replace("lambda_v: [0.05, 1.0, 0]", "lambda_v: [0.05, 1.02, 0]").replace(
        "lambda_r: [1.0e-4, -2.0e-4, 0]", "lambda_r: [1.02e-4, -1.96e-4, 0]").replace(
        "flow_rate: 1.0e-5 kg/s", "flow_rate: 1.02e-5 kg/s")
    text += ("level1:\n  preset: polar-rendezvous\n  tolerance: 1.0e-9\n  match:\n"
             f"    r: {target['r']!r} m\n    v: {target['v']!r} m/s\n"
             f"    gamma: {math.degrees(target['gamma'])!r} deg\n    theta: {math.degrees(target['theta'])!r} deg\n")
    result = run(loads_case(text, "srp_l1.yaml"))
    assert result.status == "converged", result.message
    assert result.setup["partials"] == "integrated"
    assert result.trajectories == result.runs  # no finite-difference flights
    expected = {"stage[1].flow_rate": 1.0e-5, "costate.lambda_v.y": 1.0, "costate.lambda_r.x": 1.0e-4,
                "costate.lambda_r.y": -2.0e-4}
    assert set(result.solution) == set(expected)
    for name, value in expected.items():
        assert result.solution[name] == pytest.approx(value, rel=1e-6), name
