"""The orbit-element formulation (eqs. (109)-(125), MODEI = -2, 1) against Cowell's on a
perturbed orbit whose eccentricity passes close to zero (J2 and a retrograde thrust)."""

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.errors import WorkbenchError
from workbench.engine.flight import FlightModel
from workbench.kernels import elements as E
from workbench import report

CASE = """
schema: 1
name: a low orbit circularized through e = 0
model:
  dimensions: 3
  formulation: FORM
  forces:
    - use: point-mass
      body: earth
    - use: oblate-earth
  integrator: {use: dp87, rtol: 1.0e-11, atol: 1.0e-9}
vehicle:
  stages:
    - duration: 6000 s
      mass: 1000 kg
      isp: 3000 s
      thrust_to_weight: 1.0e-2
      steering: specified
      alpha: 180 deg
INITIAL
"""
CARTESIAN = """initial_state:
  position: [7.0e6 m, 0 m, 0 m]
  velocity: [0 m/s, 6567.7 m/s, 3791.9 m/s]
"""
ELEMENTS = "{use: orbit-elements, e_min: 2.0e-3, resume: 1.0e-3}"


def _fly(form, initial=CARTESIAN):
    case = loads_case(CASE.replace("FORM", form).replace("INITIAL\n", initial), "el.yaml")
    return FlightModel(case).fly(dict(case.inputs))


@pytest.fixture(scope="module")
def flights():
    return _fly("{use: cowell}"), _fly(ELEMENTS)


def test_elements_agree_with_cowell_through_a_switch_near_e_0(flights):
    """Starting at e = 0.010 the retrograde thrust drives e through 0.002: the formulation
    integrates rectangular coordinates from there until e is back at 0.003. After 6000 s
    (1.1 revolutions) the two formulations agree to 1 mm and 1e-6 m/s (measured 0.5 mm,
    6.5e-7 m/s at rtol 1e-11)."""
    cowell, elements = flights
    assert cowell.ok and elements.ok
    assert [m for _, m in elements.mode_switches] == ["rectangular", "elements"]
    mu = elements.params[0][0]
    for (t, _), e in zip(elements.mode_switches, (2.0e-3, 3.0e-3)):
        i = int(np.flatnonzero(elements.t == t)[0])
        assert E.from_cartesian(*elements.y[i, :6], mu)[0] == pytest.approx(e, abs=1e-9)
    assert np.linalg.norm(cowell.final_y[:3] - elements.final_y[:3]) < 1e-3
    assert np.linalg.norm(cowell.final_y[3:6] - elements.final_y[3:6]) < 1e-6
    assert cowell.final_mass == pytest.approx(elements.final_mass, abs=1e-9)
    text = "\n".join(report.full_output(elements))
    assert "INTEGRATION SHIFTED TO RECTANGULAR COORDINATES AT TIME= 317" in text
    assert "REFER=EART  ELEM 1" in text and "REFER=EART  RECT 3" in text


def test_element_input_is_the_same_start():
    """initial_state.elements (NBODY's E, OMEGA, NODE, INCL, MA, RECTUM) gives the state of
    eqs. (115)-(118)."""
    cart = _fly("{use: cowell}")
    mu = cart.params[0][0]
    e, w, node, inc, M, p = map(float, E.from_cartesian(*cart.y[0, :6], mu))
    initial = (f"initial_state:\n  elements: {{eccentricity: {e!r}, argument_of_pericenter: {float(np.degrees(w))!r} deg, "
               f"node: {float(np.degrees(node))!r} deg, inclination: {float(np.degrees(inc))!r} deg, "
               f"mean_anomaly: {float(np.degrees(M))!r} deg, semilatus_rectum: {p!r} m}}\n")
    f = _fly(ELEMENTS, initial)
    assert np.allclose(f.y[0, :6], cart.y[0, :6], rtol=1e-12, atol=1e-6)


def test_no_costates_no_sensitivities():
    with pytest.raises(WorkbenchError, match="no adjoint equations"):
        text = CASE.replace("FORM", ELEMENTS).replace("INITIAL\n", CARTESIAN + "costates:\n  lambda_v: [1, 0, 0]\n")
        text = text.replace("steering: specified\n      alpha: 180 deg", "steering: optimal")
        FlightModel(loads_case(text, "el.yaml"))
    case = loads_case(CASE.replace("FORM", ELEMENTS).replace("INITIAL\n", CARTESIAN), "el.yaml")
    with pytest.raises(WorkbenchError, match="no sensitivity columns"):
        FlightModel(case).fly(dict(case.inputs), ["initial.vx"])
