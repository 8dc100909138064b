"""Fixtures for the runner tests: Example 1's full sweep and a ballistic level-2 problem
whose optimum is known in closed form."""

import math
import pytest

from workbench.case import load_case, loads_case
from workbench.constants import AU, MU_SUN

from paths import NBODY_CASES as CASES

# Ballistic flight from periapsis at 1 AU (tangential start, v > circular speed). Level 1
# varies the starting speed to give the two-body energy E = -mu / (2 a) of a = 1.5 AU;
# level 2 maximizes the final distance r over the flight time. Kepler: r is largest at
# apoapsis, reached after half a period, t* = pi sqrt(a^3 / mu), where r* = 2 a - r0.
ELLIPSE_A = 1.5 * AU
ELLIPSE_T_HALF = math.pi * math.sqrt(ELLIPSE_A**3 / MU_SUN)  # s (335.51 d)
ELLIPSE_R_MAX = 2.0 * ELLIPSE_A - AU  # m (2 AU)


def ellipse_text(level2: str, energy_a: float = 1.5, days: float = 300.0) -> str:
    return f"""
schema: 1
name: ballistic ellipse, apoapsis by level 2
model:
  dimensions: 2
  forces: [{{use: point-mass, body: sun}}]
  integrator: {{use: nbody-rk4, eref: 1.0e-7}}
vehicle:
  stages:
    - duration: {days} d
      mass: 1000 kg
initial_state:
  position: [{AU} m, 0 m, 0 m]
  velocity: [0 m/s, 33000 m/s, 0 m/s]
level1:
  vary: [initial.vy]
  match:
    energy: {-MU_SUN / (2 * energy_a * AU)}
  tolerance: 1.0e-10
{level2}
"""


@pytest.fixture(scope="session")
def apoapsis():
    """(t*, r*) of the ballistic problem: half the period and the apoapsis distance."""
    return ELLIPSE_T_HALF, ELLIPSE_R_MAX


@pytest.fixture
def ellipse():
    def make(level2: str, energy_a: float = 1.5, days: float = 300.0):
        return loads_case(ellipse_text(level2, energy_a, days), "ellipse.yaml")
    return make


@pytest.fixture(scope="session")
def example1_sweep_path():
    return CASES / "example1_jupiter_rendezvous.yaml"


@pytest.fixture(scope="session")
def example1_sweep(example1_sweep_path):
    return load_case(example1_sweep_path)


@pytest.fixture(scope="session")
def example1_start_text():
    return (CASES / "example1_jupiter_rendezvous_start.yaml").read_text()
