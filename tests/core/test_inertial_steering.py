"""``steering: inertial`` (the control plugin ``inertial``): the thrust held along a fixed
right ascension and declination of the case's frame, as MAESTRO's midcourse motor burns
(ATT from RAI/DECI). A 100 s burn in low Earth orbit flown by the engine equals the same
burn integrated by scipy's DOP853 (an independent integration of r'' = -mu r / r^3 +
(mdot c / m) u); the keys are refused on other steering with a located message."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.errors import CaseError

TEXT = """schema: 1
name: inertial burn
model:
  dimensions: 3
  forces:
    - use: point-mass
      body: earth
  integrator: {use: dop853, rtol: 1.0e-12, atol: 1.0e-6}
vehicle:
  stages:
    - duration: 100 s
      mass: 331.4 kg
      isp: 226 s
      flow_rate: 0.02204 kg/s
      steering: inertial
      right_ascension: 30 deg
      declination: 20 deg
initial_state:
  position: [7000 km, 0 km, 0 km]
  velocity: [0 m/s, 7546 m/s, 0 m/s]
"""


def test_the_engine_burn_equals_scipy():
    case = loads_case(TEXT, "inertial.yaml")
    model = FlightModel(case)
    f = model.fly(dict(case.inputs))
    assert f.ok, f.message
    mu = model.environment(case.inputs).mu
    ra, dec = math.radians(30.0), math.radians(20.0)
    u = np.array([math.cos(dec) * math.cos(ra), math.cos(dec) * math.sin(ra), math.sin(dec)])
    c, mdot = 226.0 * 9.80665, 0.02204

    def rhs(t, y):
        r = y[:3]
        return np.concatenate([y[3:6], -mu * r / np.linalg.norm(r) ** 3 + mdot * c / y[6] * u, [-mdot]])

    ref = solve_ivp(rhs, (0.0, 100.0), [7e6, 0, 0, 0, 7546.0, 0, 331.4], method="DOP853", rtol=1e-13,
                    atol=1e-9).y[:, -1]
    assert np.linalg.norm(f.final_y[:3] - ref[:3]) < 1e-6  # m (measured 1.2e-9)
    assert np.linalg.norm(f.final_y[3:6] - ref[3:6]) < 1e-9  # m/s
    assert abs(f.final_y[6] - ref[6]) < 1e-9  # kg


def test_the_keys_need_inertial_steering():
    text = TEXT.replace("steering: inertial", "steering: specified")
    with pytest.raises(CaseError) as err:
        loads_case(text, "inertial.yaml")
    msg = str(err.value)
    assert "inertial.yaml:" in msg and "right_ascension" in msg and "steering: inertial" in msg
    with pytest.raises(CaseError) as err:
        loads_case(TEXT.replace("declination: 20 deg", "declination: 120 deg"), "inertial.yaml")
    assert "declination" in str(err.value)
