"""The case loader: units, presets, and bad input with exact messages (file, line, key,
bad value, allowed values)."""

import pytest

from workbench.case import loads_case
from workbench.errors import CaseError

BASE = """\
schema: 1
name: test
model:
  dimensions: 2
  forces:
    - use: point-mass
      body: sun
vehicle:
  stages:
    - duration: 500 d
      mass: 1000 kg
      isp: 5000 s
      thrust_to_weight: 2.0e-4
initial_state:
  position: [1 au, 0, 0]
  velocity: [0, 29.7847 km/s, 0]
costates:
  lambda_v: [3.3431, 4.40876, 0]
  lambda_r: [1.072e-6, 3.70e-7, 0]
  lambda_m: 63.3065
level1:
  preset: polar-rendezvous
  match:
    r: 7.0528e11 m
    v: 16570 m/s
    gamma: {target: 30 deg, weight: 365 deg}
    theta: 138 deg
"""


def load(text):
    return loads_case(text, "cases/x.yaml")


def error(text):
    with pytest.raises(CaseError) as exc:
        load(text)
    return str(exc.value)


def test_units_and_preset():
    case = load(BASE)
    assert case.inputs["stage[1].duration"] == 500 * 86400.0
    assert case.inputs["initial.x"] == 1.495978730e11
    assert case.inputs["initial.vy"] == pytest.approx(29784.7)
    assert case.level1.vary == ("costate.lambda_v.x", "costate.lambda_v.y",
                                "costate.lambda_r.x", "costate.lambda_r.y")
    assert [m.quantity for m in case.level1.match] == ["r", "v", "gamma", "theta"]
    assert case.level1.match[2].weight == pytest.approx(365 * 3.141592653589793 / 180)
    assert case.mode == "level1"


def test_all_propulsion_replaces_lambda1():
    """COAST = F: the initial T/W replaces lambda_1 in the NOPT 2 unknowns (Table IV note b)."""
    case = load(BASE.replace("      thrust_to_weight: 2.0e-4\n",
                             "      thrust_to_weight: 2.0e-4\n      coast: false\n"))
    assert case.level1.vary[0] == "stage[1].thrust_to_weight"


@pytest.mark.parametrize("old,new,message", [
    ("      isp: 5000 s", "      isp: fast",
     "cases/x.yaml:12: vehicle.stages[1].isp: expected a number or '<number> <unit>', got 'fast'"),
    ("      isp: 5000 s", "      isp: -5",
     "cases/x.yaml:12: vehicle.stages[1].isp: expected a value > 0 s, got -5"),
    ("      isp: 5000 s", "      isp: 5 km",
     "cases/x.yaml:12: vehicle.stages[1].isp: unit 'km' does not fit a quantity in 's'"),
    ("    - use: point-mass", "    - use: point-masss",
     "cases/x.yaml:6: model.forces[1].use: unknown force plugin 'point-masss' (installed: aerodynamics, earth-rotation, n-body, oblate-earth, point-mass, third-body)"),
    ("      body: sun", "      body: vulcan",
     "cases/x.yaml:7: model.forces[1].body: expected one of sun, mercury, venus"),
    ("    r: 7.0528e11 m", "    rr: 7.0528e11 m",
     "cases/x.yaml:23: level1.match: preset NOPT 2 needs a target for 'r' (targets: r, v, gamma, theta)"),
    ("  preset: polar-rendezvous", "  preset: polar",
     "cases/x.yaml:22: level1.preset: expected one of free, cartesian-rendezvous, polar-rendezvous"),
    ("      thrust_to_weight: 2.0e-4", "      thrust_to_weight: 2.0e-4\n      flow_rate: 4e-5",
     "cases/x.yaml:14: vehicle.stages[1].flow_rate: enter only one of thrust_to_weight, flow_rate"),
    ("schema: 1", "schema: 1\nvehicel: {}",
     "cases/x.yaml:2: vehicel: unknown key 'vehicel' (allowed: schema, name, description"),
    ("    - duration: 500 d", "    - duration: 0 d",
     "cases/x.yaml:10: vehicle.stages[1].duration: expected a value > 0 s, got '0 d'"),
])
def test_bad_input_messages(old, new, message):
    assert old in BASE
    assert message in error(BASE.replace(old, new))


def test_yaml_syntax_error_names_the_line():
    msg = error(BASE.replace("  dimensions: 2", "  dimensions: [2"))
    assert msg.startswith("cases/x.yaml:")
    assert "YAML syntax" in msg


def test_vary_match_counts_must_agree():
    text = BASE.replace("  preset: polar-rendezvous\n", "  preset: free\n  vary: ['stage[1].isp']\n")
    msg = error(text)
    assert "level1: 1 varied quantities (stage[1].isp) but 4 targets (r, v, gamma, theta)" in msg


def test_unknown_vary_quantity_lists_valid_names():
    text = BASE.replace("  preset: polar-rendezvous\n", "  preset: free\n  vary: [isq]\n")
    msg = error(text)
    assert "cases/x.yaml:23: level1.vary[1]: unknown input quantity 'isq' (valid: stage[1].duration" in msg
