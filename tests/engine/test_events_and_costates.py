"""User events (LOOKX/XLOOK/ENDX/LOOKSW/SWLOOK) and the alternative costate input."""

import math

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.kernels.layout import ILM, ILR, ILV

EVENT_CASE = """\
name: events
model:
  integrator: {use: INTEGRATOR}
vehicle:
  stages:
    - duration: 500 d
      mass: 1000 kg
      isp: 5000 s
      thrust_to_weight: 2.0e-4
      steering: optimal
initial_state:
  position: [1.49597893e11 m, 0, 0]
  velocity: [0, 29784.7 m/s, 0]
costates:
  lambda_v: [3.3431, 4.40876, 0]
  lambda_r: [1.072e-6, 3.70e-7, 0]
  lambda_m: 63.3065
events:
EVENTS
"""


def flight(events, integrator="nbody-rk4"):
    text = EVENT_CASE.replace("INTEGRATOR", integrator).replace("EVENTS", events)
    case = loads_case(text, "events.yaml")
    return FlightModel(case).fly(dict(case.inputs))


def test_end_flight_event_is_located_exactly():
    """r = 5e11 m ends the flight; the root is found on the RK4 step map, so r matches to
    round-off, and the time agrees with DOP853's event locator."""
    ev = "  - {quantity: r, equals: 5.0e11 m, action: end-flight}\n"
    f = flight(ev)
    ref = flight(ev, "dop853")
    assert f.value("r") == pytest.approx(5.0e11, rel=1e-12)
    assert len(f.events) == 1 and f.events[0][1] == "r"
    # accuracy of the EREF = 1e-4 trajectory itself: the time agrees to about an hour
    assert abs(f.final_t - ref.final_t) < 3600.0  # s
    assert f.final_t < 500 * 86400


def test_continue_event_with_delay_and_once():
    """gamma = 45 deg is crossed twice (up on the first thrust arc, down later); with
    armed_when time > 100 d only the later crossing counts; 'once' stops the search after it."""
    base = "  - {quantity: gamma, equals: 45 deg, action: continue}\n"
    all_crossings = flight(base)
    delayed = flight("  - {quantity: gamma, equals: 45 deg, action: continue, once: true,\n"
                     "     armed_when: {quantity: time, above: 100 d}}\n")
    assert len(all_crossings.events) >= 2
    assert len(delayed.events) == 1
    assert delayed.events[0][0] > 100 * 86400
    t_all = [t for t, _ in all_crossings.events if t > 100 * 86400]
    assert delayed.events[0][0] == pytest.approx(t_all[0], abs=1.0)
    # continuing does not change the trajectory
    assert delayed.final_mass == pytest.approx(all_crossings.final_mass, rel=1e-9)


def test_end_stage_event_moves_to_next_stage():
    """theta = 90 deg ends stage 1 (ENDX = 1); the 100-day coast stage follows."""
    text = EVENT_CASE.replace("INTEGRATOR", "nbody-rk4").replace(
        "EVENTS", "  - {quantity: theta, equals: 90 deg, action: end-stage}\n").replace(
        "      steering: optimal\n",
        "      steering: optimal\n    - duration: 100 d\n")
    case = loads_case(text, "events.yaml")
    f = FlightModel(case).fly(dict(case.inputs))
    assert len(f.stages) == 2
    i_end = int(np.argmin(np.abs(f.t - f.stages[0].t_end)))
    assert math.degrees(f.value_at(i_end, "theta")) == pytest.approx(90.0, abs=1e-9)
    assert f.final_t == pytest.approx(f.stages[0].t_end + 100 * 86400, rel=1e-12)
    assert f.stages[1].m_end == f.stages[1].m_start  # no thrust in the coast stage


ALT = """\
name: alternative set
vehicle:
  stages:
    - duration: 1200 d
      mass: @MASS@ kg
      isp: @ISP@ s
      thrust_to_weight: 3.73e-5
      steering: optimal
initial_state:
  position: [1.49597893e11 m, 0, 0]
  velocity: [@VX@ m/s, @VY@ m/s, 0]
costates:
  psi0: @PSI@
  psi_dot0: @DPSI@
  kappa0: @KAPPA@
  lambda0: @LAMBDA@
level1:
  preset: free-optimum-angle
  vary: [psi0]
  match: {r: 7.778e11 m}
"""


@pytest.mark.parametrize("values,expected", [
    # Example 3, first trajectory (inventory sec. 3.4 from l. 2258-2263): printed
    # CK = 2.9379649E-06, L4 = 1.7100721E-07, L5 = -4.4758067E-08, L7 = 6.7942726
    (dict(MASS=1000, ISP=3650, VX=-793.9756, VY=33204.286, PSI=103, DPSI=8.97e-6, KAPPA=29, LAMBDA=1),
     dict(kdot=2.9379649e-6, l4=1.7100721e-7, l5=-4.4758067e-8, l7=6.7942726)),
    # Example 3, converged trajectory (l. 2453-2458, inventory sec. 4.3): PSI 102.69922
    # (OCR 102.65922), DPSI 9.1234558E-06, K 22.262549, L7 = 8.1405917 printed;
    # L4 1.7308383e-7 and L5 -4.373973e-8 [calc in the inventory]
    (dict(MASS=1000, ISP=3100.2576, VX=-703.16284, VY=32885.578, PSI=102.69922, DPSI=9.1234558e-6,
          KAPPA=22.262549, LAMBDA=1),
     dict(kdot=2.4541203e-6, l4=1.7308383e-7, l5=-4.373973e-8, l7=8.1405917)),
])
def test_alternative_costates_eqs_74_to_79(values, expected):
    text = ALT
    for k, v in values.items():
        text = text.replace(f"@{k}@", repr(float(v)))
    case = loads_case(text, "alt.yaml")
    model = FlightModel(case, optimum_angle=True)
    y = model.initial_state(dict(case.inputs))
    lam = values["LAMBDA"]
    psi = math.radians(values["PSI"])
    assert y[ILV] == pytest.approx(lam * math.cos(psi), rel=1e-12)  # (74)
    assert y[ILV + 1] == pytest.approx(lam * math.sin(psi), rel=1e-12)  # (75)
    c = values["ISP"] * 9.80665
    if expected:
        assert y[ILR] == pytest.approx(expected["l4"], rel=2e-6)  # (76) with (79)
        assert y[ILR + 1] == pytest.approx(expected["l5"], rel=2e-6)  # (77)
        assert y[ILM] == pytest.approx(expected["l7"], rel=1e-7)  # (78)
    else:
        assert y[ILM] == pytest.approx(c * lam / values["MASS"] - values["KAPPA"], rel=1e-12)
    # eq. (79) makes eq. (68a) hold at departure
    x, vx, vy = 1.49597893e11, values["VX"], values["VY"]
    c68 = y[ILV] * vy - y[ILV + 1] * vx + y[ILR] * 0.0 - y[ILR + 1] * x
    assert abs(c68) < 1e-9 * abs(y[ILV] * vy)
