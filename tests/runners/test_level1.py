"""Level 1 end to end: NBODY Example 1's start problem and a problem with a closed-form
answer (a Hohmann transfer), with both solver plugins."""

import math
from dataclasses import replace
from types import MappingProxyType

import pytest

from workbench.case import loads_case
from workbench.case.model import PluginUse
from workbench.constants import AU, MU_SUN
from workbench.runners import run


def with_solver(case, name, **opts):
    return replace(case, level1=replace(case.level1, solver=PluginUse(name, MappingProxyType(opts))))


@pytest.mark.parametrize("solver", ["nbody-hybrid", "scipy-root"])
def test_example1_start_problem(example1, solver):
    result = run(with_solver(example1, solver))
    assert result.status == "converged"
    # NBODY needed 3 runs with integrated partials (l. 1745-1747); the issue allows 4
    assert result.runs <= 4
    assert result.trajectories == result.runs  # integrated partials: no perturbation flights
    h = result.headline()
    # printed: PAY = 0.6285279, DELV = 22769.807 m/s (l. 1748)
    assert abs(h["payload_ratio"] - 0.6285279) < 2e-4
    assert abs(h["delta_v"] - 22769.807) < 5.0  # m/s
    # converged run-3 costates, printed l. 1747: within 0.1 %
    printed = {"costate.lambda_v.x": 3.30499, "costate.lambda_v.y": 4.37739,
               "costate.lambda_r.x": 1.06218e-6, "costate.lambda_r.y": 3.65895e-7}
    for name, value in printed.items():
        assert result.solution[name] == pytest.approx(value, rel=1e-3)
    # achieved end conditions (l. 1747): r 7.05280e11 m, v 16570.0 m/s, gamma 30, theta 138
    assert result.achieved["r"] == pytest.approx(7.0528e11, rel=2e-5)
    assert result.achieved["v"] == pytest.approx(16570.0, abs=1.0)
    assert math.degrees(result.achieved["gamma"]) == pytest.approx(30.0, abs=0.02)
    assert math.degrees(result.achieved["theta"]) == pytest.approx(138.0, abs=0.02)
    assert result.final_flight.switches == 2  # thrust-coast-thrust, N = 2 in every row


def test_example1_with_finite_difference_partials(example1):
    """NOPT = -2 forces finite differences (Table IV note a): more trajectories, the same
    solution."""
    case = replace(example1, level1=replace(example1.level1, partials="finite-difference"))
    result = run(case)
    assert result.status == "converged"
    assert result.trajectories > result.runs
    assert abs(result.headline()["payload_ratio"] - 0.6285279) < 2e-4


R1, R2 = AU, 1.524 * AU
A = 0.5 * (R1 + R2)
TOF = math.pi * math.sqrt(A**3 / MU_SUN)  # half the transfer-orbit period
HOHMANN = f"""\
name: Hohmann transfer, 1 to 1.524 AU
model:
  integrator: {{use: nbody-rk4, eref: 1.0e-10}}
vehicle:
  stages:
    - duration: {TOF!r} s
      mass: 1000 kg
initial_state:
  position: [{R1!r} m, 0, 0]
  velocity: [100 m/s, 31500 m/s, 0]
level1:
  vary: [initial.vx, initial.vy]
  match:
    r: {R2!r} m
    theta: 180 deg
  tolerance: 1.0e-10
  solver: {{use: SOLVER}}
"""


@pytest.mark.parametrize("solver", ["nbody-hybrid", "scipy-root"])
def test_hohmann_transfer_has_the_closed_form_velocity(solver):
    """The level-1 answer is the perihelion speed of the transfer ellipse,
    v_p = sqrt(2 mu r2 / (r1 (r1 + r2))), radial speed zero (vis-viva)."""
    case = loads_case(HOHMANN.replace("SOLVER", solver), "hohmann.yaml")
    result = run(case)
    assert result.status == "converged", result.message
    vp = math.sqrt(2 * MU_SUN * R2 / (R1 * (R1 + R2)))
    assert abs(result.solution["initial.vy"] - vp) < 1e-3  # m/s
    assert abs(result.solution["initial.vx"]) < 1e-3  # m/s


def test_non_convergence_is_a_result_not_an_exception(example1):
    case = replace(example1, level1=replace(example1.level1, maxnum=2))
    result = run(case)
    assert result.status == "not-converged"
    assert "MAXNUM = 2" in result.message
    assert result.final_flight is not None  # the best trajectory is kept


def test_cancel_keeps_the_best_trajectory(example1):
    calls = {"n": 0}

    def stop():
        calls["n"] += 1
        return calls["n"] > 2

    result = run(example1, should_stop=stop)
    assert result.status == "cancelled"
    assert result.runs == 2
    assert result.final_flight is not None
