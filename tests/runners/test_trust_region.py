"""The default level-1 solver ``trust-region`` (Levenberg-Marquardt with a trust region in
scaled variables): its step against an independent constrained minimizer, the manual's
Example 1, a closed-form transfer, and a clear message where the problem has no solution."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import NonlinearConstraint, minimize

from wb_builtin.trust_region import trust_region_step
from workbench.case import loads_case
from workbench.case.model import PluginUse
from workbench.constants import AU, MU_SUN
from workbench.engine.canonical import CanonicalUnits
from workbench.engine.flight import FlightModel
from workbench.runners import run


@pytest.mark.parametrize("radius", [0.05, 0.3, 10.0])
def test_the_step_minimizes_the_linear_model_in_the_trust_region(radius):
    """Against scipy's SLSQP on min |r + J p|^2 s.t. |p| <= radius (an independent solver)."""
    rng = np.random.default_rng(3)
    J = rng.standard_normal((4, 4)) @ np.diag([1.0, 0.3, 1e-2, 1e-4])  # ill-conditioned, as shooting Jacobians are
    r = rng.standard_normal(4)
    p, predicted = trust_region_step(J, r, radius)
    assert np.linalg.norm(p) <= radius * (1 + 1e-9)
    assert predicted == pytest.approx(np.sum((r + J @ p) ** 2), rel=1e-12)
    ref = minimize(lambda q: np.sum((r + J @ q) ** 2), np.zeros(4), method="SLSQP",
                   constraints=[NonlinearConstraint(lambda q: q @ q, 0.0, radius ** 2)],
                   options={"ftol": 1e-14, "maxiter": 500})
    assert predicted <= ref.fun * (1 + 1e-6) + 1e-12


def test_the_default_solver_is_the_trust_region():
    case = loads_case("""
vehicle: {stages: [{duration: 100 d, mass: 1000 kg}]}
initial_state: {position: [1.5e11 m, 0, 0], velocity: [0, 30000 m/s, 0]}
level1: {vary: [initial.vy], match: {r: 1.6e11 m}}
""")
    assert case.level1.solver.name == "trust-region"


def test_example1_start_problem_in_three_runs(example1):
    """From the printed LAMDA (l. 1660) the trust region takes the full Newton steps: 3 runs
    as NBODY (l. 1745-1747), the printed payload ratio 0.6285279 (l. 1748)."""
    case = replace(example1, level1=replace(example1.level1, solver=PluginUse("trust-region")))
    result = run(case)
    assert result.status == "converged"
    assert result.runs == 3
    assert abs(result.headline()["payload_ratio"] - 0.6285279) < 2e-4


R1, R2 = AU, 1.524 * AU
TOF = math.pi * math.sqrt((0.5 * (R1 + R2)) ** 3 / MU_SUN)


def test_hohmann_from_a_poor_guess_to_the_closed_form():
    """From 2 km/s off the answer: the perihelion speed of the transfer ellipse,
    v = sqrt(2 mu R2 / (R1 (R1 + R2))) (vis-viva), to 1 mm/s; with tau to 1e-11."""
    case = loads_case(f"""
model: {{integrator: {{use: dp87, rtol: 1.0e-13, atol: 1.0e-13}}}}
vehicle: {{stages: [{{duration: {TOF!r} s, mass: 1000 kg}}]}}
initial_state: {{position: [{R1!r} m, 0, 0], velocity: [0, 30500 m/s, 0]}}
level1:
  vary: [initial.vy]
  match: {{r: {R2!r} m}}
  tolerance: 1.0e-11
""")
    result = run(case)
    assert result.status == "converged", result.message
    v = math.sqrt(2 * MU_SUN * R2 / (R1 * (R1 + R2)))
    assert result.solution["initial.vy"] == pytest.approx(v, abs=1e-3)


def test_an_unreachable_target_ends_with_a_stall_message():
    """A ballistic flight cannot change its mass: the iteration stalls at a local minimum of
    tau and says so, keeping the best trajectory."""
    case = loads_case("""
vehicle: {stages: [{duration: 100 d, mass: 1000 kg}]}
initial_state: {position: [1.5e11 m, 0, 0], velocity: [0, 30000 m/s, 0]}
level1: {vary: [initial.vy], match: {mass: 900 kg}}
""")
    result = run(case)
    assert result.status == "not-converged"
    assert "stalled" in result.message and "local minimum" in result.message
    assert result.final_flight is not None


def test_variables_are_scaled_by_the_canonical_units(example1):
    """Example 1 departs at 1 AU from the Sun: L = 1.496e11 m, V = sqrt(mu/L) = 29.78 km/s
    (the circular speed the case gives, 29784.7 m/s), M = 1000 kg."""
    units = CanonicalUnits.of(FlightModel(example1), dict(example1.inputs))
    assert units.length == pytest.approx(1.49597893e11)
    assert units.speed == pytest.approx(29784.7, rel=1e-4)
    assert units.mass == 1000.0
    assert units.costate_unit("costate.lambda_v.x") == pytest.approx(1000.0 / units.speed)
    assert units.costate_unit("costate.lambda_r.x") == pytest.approx(1000.0 / units.length)
