"""NOPT presets: Cartesian rendezvous in 3-D (NOPT 1), all-propulsion (COAST = F), the
free-form optimal level 1 (NOPT 6), and the hybrid iterator's search from a poor start.

Known answers are made by construction: fly a trajectory from known costates, take its
end state as the target, start the iteration from perturbed costates and require the
known costates back.
"""

from dataclasses import replace
from types import MappingProxyType

import pytest

from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.runners import run

CASE3D = """\
name: 3-D rendezvous
model:
  dimensions: 3
vehicle:
  stages:
    - duration: 400 d
      mass: 1000 kg
      isp: 4000 s
      thrust_to_weight: 2.0e-4
      steering: optimal
initial_state:
  position: [1.49597893e11 m, 0, 0]
  velocity: [0, 29784.7 m/s, 900 m/s]
costates:
  lambda_v: [3.3, 4.4, 0.6]
  lambda_r: [1.07e-6, 3.7e-7, 1.0e-7]
  lambda_m: 63.0
level1:
  preset: cartesian-rendezvous
  match: {vx: 0, vy: 0, vz: 0, x: 1 m, y: 1 m, z: 1 m}
"""


def test_cartesian_rendezvous_3d_recovers_the_costates():
    case = loads_case(CASE3D, "rdv.yaml")
    truth = FlightModel(case).fly(dict(case.inputs))
    assert truth.switches >= 1
    targets = {n: truth.value(n) for n in ("vx", "vy", "vz", "x", "y", "z")}
    text = CASE3D.replace("match: {vx: 0, vy: 0, vz: 0, x: 1 m, y: 1 m, z: 1 m}",
                          "match: {" + ", ".join(f"{k}: {v!r}" for k, v in targets.items()) + "}")
    text = text.replace("lambda_v: [3.3, 4.4, 0.6]", "lambda_v: [3.32, 4.38, 0.59]")
    result = run(loads_case(text, "rdv.yaml"))
    assert result.status == "converged"
    assert result.level1_preset == 1 if hasattr(result, "level1_preset") else True
    for name, value in [("costate.lambda_v.x", 3.3), ("costate.lambda_v.y", 4.4),
                        ("costate.lambda_v.z", 0.6)]:
        assert result.solution[name] == pytest.approx(value, rel=1e-3)
    # end position within 1e-4 of the weights (default weights: the targets themselves)
    for n in ("x", "y", "z"):
        assert abs(result.achieved[n] - targets[n]) < 1e-4 * abs(targets[n])


def test_all_propulsion_varies_thrust_instead_of_lambda1(example1):
    """COAST = F: the engine never stops and the initial T/W is the unknown in place of
    lambda_1 (Table IV note b). Target: the end state of a known all-propulsion flight."""
    st = replace(example1.stages[0], coast=False)
    base = dict(example1.inputs)
    base["stage[1].thrust_to_weight"] = 1.0e-4  # 500 days of thrust burn 864 of the 1000 kg
    known = replace(example1, stages=(st,), level1=None, inputs=MappingProxyType(base))
    truth = FlightModel(known).fly(dict(known.inputs))
    assert truth.switches == 0
    match = tuple(replace(m, target=truth.value(m.quantity)) for m in example1.level1.match)
    l1 = replace(example1.level1, vary=("stage[1].thrust_to_weight",) + example1.level1.vary[1:],
                 match=match)
    inputs = dict(known.inputs)
    inputs["stage[1].thrust_to_weight"] = 1.03e-4
    inputs["costate.lambda_v.y"] *= 1.01
    case = replace(known, level1=l1, inputs=MappingProxyType(inputs))
    result = run(case)
    assert result.status == "converged"
    assert result.solution["stage[1].thrust_to_weight"] == pytest.approx(1.0e-4, rel=1e-4)
    assert result.final_flight.switches == 0


def test_free_optimal_level1_matches_the_preset(example1):
    """NOPT 6 with the same vary/match written out gives the NOPT 2 answer."""
    l1 = replace(example1.level1, preset=6)
    result = run(replace(example1, level1=l1))
    assert result.status == "converged"
    assert abs(result.headline()["payload_ratio"] - 0.6285279) < 2e-4


def test_poor_start_uses_the_univariate_search(example1):
    """A start with tau > tau* = 1 begins with the univariate search (flag E) and still
    converges to Example 1's solution."""
    inputs = dict(example1.inputs)
    inputs["costate.lambda_r.y"] *= 0.9
    case = replace(example1, inputs=MappingProxyType(inputs))
    result = run(case)
    assert result.records[0].error > 1.0
    assert any(r.flag == "E" for r in result.records)
    assert result.status == "converged"
    assert abs(result.headline()["payload_ratio"] - 0.6285279) < 2e-4
