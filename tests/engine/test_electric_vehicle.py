"""The electric spacecraft in the engine: analytic launch, solar power breaks, the adjoint of
c, the analytic capture, the escape spiral and the printed vehicle lines.

Oracles: the printed first blocks and summary lines of Examples 2 and 3 (TN D-7543,
l. 1866-1926, 2250-2322, OCR-corrected in the inventory sec. 4.2-4.3), the equations'
own identities (lambda_c' = -dH/dc, the located break radii of eq. (8), the jump of the
sensitivities checked by finite differences of whole flights), and eqs. (19), (20), (55)
with their printed coefficients.
"""

import math
import re
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pytest

from workbench.case import load_case, loads_case
from workbench.case.model import PluginUse
from workbench.constants import AU, G0
from workbench.engine.flight import FlightModel
from workbench.dynamics.compose import Composer
from workbench.kernels.electric import solar_power_ratio
from workbench.kernels.layout import IC, ILC, ILM, ILR, ILV, IM, IMD, IR, IV, NY
from workbench.registry import default_registry
from workbench.report import electric_lines

CASES = Path(__file__).resolve().parents[2] / "cases" / "nbody"


@pytest.fixture(scope="module")
def ex2():
    return load_case(CASES / "example2_solar_probe.yaml")


@pytest.fixture(scope="module")
def ex3():
    return load_case(CASES / "example3_jupiter_capture.yaml")


def with_integrator(case, **options):
    return replace(case, integrator=PluginUse("nbody-rk4", MappingProxyType(options)))


def test_example2_departure_from_power_and_launch(ex2):
    """POWER = 10 kW with BOOSTM: m0 from eq. (16), PFLOW from eqs. (4), (7), V0 + v_s,d
    along psi0 (eq. (58)); the alternative set of eqs. (74)-(79) with eq. (79)."""
    y = FlightModel(ex2, optimum_angle=True).initial_state(dict(ex2.inputs))
    assert y[IM] == pytest.approx(2063.5164, abs=1e-3)  # RMASS, l. 1874 (VB1 to 1e-3 m/s)
    assert -y[IMD] == pytest.approx(1.7845157e-05, abs=5e-13)  # PFLOW, l. 1872
    # VX, VY of l. 1874 as recomputed in the inventory (printed 229.345C7, 22171.84C)
    assert y[IV] == pytest.approx(229.34508, abs=2e-3)
    assert y[IV + 1] == pytest.approx(22171.8406, abs=2e-3)
    # L1, L2 (l. 1879, L2 corrected 4.1855394 -> 4.1895394), L4, L5, L7 (l. 1878-1879)
    assert y[ILV] == pytest.approx(0.1265382, abs=1e-7)
    assert y[ILV + 1] == pytest.approx(-4.1895394, abs=1e-7)
    assert y[ILR] == pytest.approx(-4.0914925e-07, rel=2e-7)
    assert y[ILR + 1] == pytest.approx(2.5177062e-08, rel=2e-6)
    assert y[ILM] == pytest.approx(23.490534, abs=1e-6)
    assert y[ILC] == 0.0  # (lambda_c)_0 = 0, eq. (73)


def test_solar_power_breaks_are_located(ex2):
    """Example 2 dives from 1 AU to 0.1 AU in 2.5 revolutions: every crossing of 0.652 AU
    and the final one of 0.13 AU is a record on the break radius (the integrator stops
    there: no step straddles the jump or the cut of eq. (8)), and below 0.13 AU the
    power, hence the flow, is zero."""
    f = FlightModel(ex2, optimum_angle=True).fly(dict(ex2.inputs))
    r = np.linalg.norm(f.y[:, IR:IR + 3], axis=1)
    for rb in (0.652 * AU, 0.13 * AU):
        on = np.abs(r - rb) < 100.0  # a record on the break radius (the root to ~1e-9 rb)
        side = np.sign(r - rb)
        crossings = np.flatnonzero(side[1:] != side[:-1])
        assert len(crossings)
        # each sign change of r - rb is a step that ends (or starts) on the break radius
        for i in crossings:
            assert on[i] or on[i + 1], f"a step straddles r = {rb / AU:.3f} AU at t = {f.t[i]:.6g} s"
    n652 = int(np.sum(np.abs(r - 0.652 * AU) < 100.0))
    assert n652 >= 4  # 2.5 revolutions with perihelia inside 0.652 AU
    cut = np.flatnonzero(np.abs(r - 0.13 * AU) < 100.0)
    assert len(cut) == 1 and r[-1] < 0.13 * AU
    assert np.all(f.y[cut[0]:, IM] == f.y[cut[0], IM])  # no power, no flow after the cut


def test_sensitivities_jump_across_power_breaks(ex2):
    """Integrated partials through the break radii of eq. (8) (the sensitivity jump of
    eq. (82) in matrix form at each located crossing) against central differences of
    whole flights; EREF = 1e-9 so that the differences are smooth."""
    case = with_integrator(ex2, eref=1e-9)
    model = FlightModel(case, optimum_angle=True)
    names = ("psi0", "psi_dot0", "launch.speed")
    base = dict(case.inputs)
    f = model.fly(base, names)
    outputs = ("r", "mass", "primer_over_lambda_m.x", "primer_over_lambda_m.y")
    G = np.array([f.gradient(n) @ f.sens for n in outputs])
    for j, (name, h) in enumerate(zip(names, (2e-7, 2e-12, 1e-3))):
        plus, minus = dict(base), dict(base)
        plus[name] += h
        minus[name] -= h
        fp, fm = model.fly(plus), model.fly(minus)
        fd = np.array([(fp.value(n) - fm.value(n)) / (2 * h) for n in outputs])
        assert G[:, j] == pytest.approx(fd, rel=2e-3), name


LAMBDA_C = """
name: lambda_c
vehicle:
  ELECTRIC
  stages:
    - duration: 100 d
      mass: 812 kg
      isp: 3100 s
      flow_rate: 1.2e-5 kg/s
      steering: optimal
initial_state:
  position: [1.0e11 m, 0, 0]
  velocity: [0, 30000 m/s, 0]
costates:
  lambda_v: [-0.2, 0.97, 0]
  lambda_r: [1.7e-7, -4.4e-8, 0]
  lambda_m: 8.1
"""


def test_lambda_c_is_minus_dH_dc():
    """Eq. (46e): lambda_c' = mdot lambda / m = -dH/dc with H's thrust terms
    eps (c |mdot0| zeta / m) lambda + lambda_m eps mdot0 zeta (constant or solar power)."""
    y = np.zeros(NY)
    y[IR:IR + 3] = [0.5e11, 0.3e11, 0.0]  # inside 0.652 AU and outside: both pieces below
    y[IV:IV + 3] = [-9000.0, 41000.0, 0.0]
    y[IM], y[IC], y[IMD] = 812.0, 3100 * G0, -1.2e-5
    y[ILV:ILV + 3] = [-0.2, 0.97, 0.0]
    y[ILR:ILR + 3] = [1.7e-7, -4.4e-8, 0.0]
    y[ILM] = 8.1
    for solar, scale in ((False, 1.0), (True, 1.0), (True, 2.5)):
        yy = y.copy()
        yy[IR:IR + 3] *= scale
        electric = "  electric:\n    solar: true\n" if solar else "  electric:\n    solar: false\n"
        case = loads_case(LAMBDA_C.replace("  ELECTRIC\n", electric), "lc.yaml")
        sd = Composer(case, default_registry()).stage(case.stages[0])
        p, d = sd.pack(dict(case.inputs), yy), sd.discrete()
        sd.module.initialize(0.0, yy, p, d)
        d[sd.structure.control.od] = 1  # engine on

        def H(c):
            lam = np.linalg.norm(yy[ILV:ILV + 3])
            zeta = solar_power_ratio(np.linalg.norm(yy[IR:IR + 3])) if solar else 1.0
            return -c * yy[IMD] * zeta / yy[IM] * lam + yy[ILM] * yy[IMD] * zeta

        dy = np.zeros(NY)
        sd.module.compiled("rhs")(0.0, yy, p, d, 0, dy, np.zeros(sd.module.WORK))
        h = 1e-3 * yy[IC]
        assert dy[ILC] == pytest.approx(-(H(yy[IC] + h) - H(yy[IC] - h)) / (2 * h), rel=1e-9)
        assert dy[ILC] < 0.0


def _accurate(case):
    return with_integrator(case, eref=1e-7)


def test_example3_first_trajectory_against_the_print(ex3):
    """Run 1 of Example 3 (l. 2258-2322): the departure state of eqs. (58), (74)-(79) and
    the seven end conditions r, v~, gamma~ (eq. (62)) and T_c, T_mdot0, T_vl, T_vr
    (eqs. (70a)-(70d)) of the printed first guess, from an accurate integration (the
    manual's own EREF = 1e-3 trajectory ends 5e-3 kg lighter than the converged one)."""
    from workbench.runners.level1 import build
    from workbench.registry import default_registry

    _, problem, _ = build(_accurate(ex3), default_registry())
    ev = problem.evaluate(problem.x0())
    y0 = ev.flight.y[0]
    assert y0[IV] == pytest.approx(-793.97561, abs=1e-4)  # VX [calc], printed -793.47552
    assert y0[IV + 1] == pytest.approx(33204.286, abs=1e-3)  # VY, l. 2258
    assert y0[ILR] == pytest.approx(1.7100721e-07, rel=1e-6)  # L4 (l. 2263)
    assert y0[ILR + 1] == pytest.approx(-4.4758067e-08, rel=1e-6)  # L5
    assert y0[ILM] == pytest.approx(6.7942726, abs=1e-6)  # L7 (l. 2262)
    y = dict(zip(problem.outputs, ev.y))
    assert y["r"] == pytest.approx(7.80617e11, rel=1e-4)  # Y1 (l. 2321)
    assert y["v"] == pytest.approx(12742.8, abs=0.5)  # Y2 [calc from the print, inv sec. 4.3]
    assert math.degrees(y["gamma"]) == pytest.approx(2.03368, abs=0.01)  # Y3 (l. 2322)
    assert y["transversality.isp"] == pytest.approx(-6.59810e-02, abs=2e-5)  # Y4
    assert y["transversality.flow_rate"] == pytest.approx(-9.25637e-02, abs=2e-5)  # Y5
    assert y["transversality.launch_speed"] == pytest.approx(8.34189e-02, abs=3e-5)  # Y6
    # Y7: the kernel test recomputes 0.402728 from the printed arrival primer (2e-4)
    assert y["transversality.retro_speed"] == pytest.approx(0.40262, abs=1.5e-3)
    assert ev.tau == pytest.approx(0.4273, abs=1e-3)  # error of run 1 (l. 2321)
    assert ev.flight.switches == 1


def test_capture_modifies_the_arrival_velocity(ex3):
    """v, gamma, vx, vy at arrival are those of V~ = V_a + v_s,a Lambda_a/lambda_a (eq. (62));
    r, mass and the full-output blocks keep the heliocentric state."""
    f = FlightModel(ex3, optimum_angle=True).fly(dict(ex3.inputs))
    ya = f.y[-1]
    L = ya[ILV:ILV + 3]
    v_sa = math.sqrt(43200.0**2 - 2 * 30500.0**2 * (1 - 1 / 345.0))  # eq. (63)
    assert f.arrival_speed == pytest.approx(v_sa, rel=1e-14)
    vt = ya[IV:IV + 3] + v_sa * L / np.linalg.norm(L)
    R = ya[IR:IR + 3]
    assert f.value("v") == pytest.approx(np.linalg.norm(vt), rel=1e-14)
    assert f.value("vx") == pytest.approx(vt[0], rel=1e-14)
    assert f.value("gamma") == pytest.approx(math.asin(R @ vt / (np.linalg.norm(R) * np.linalg.norm(vt))),
                                             rel=1e-12)
    assert f.value("r") == pytest.approx(np.linalg.norm(R), rel=1e-15)
    assert abs(f.value("v") - np.linalg.norm(ya[IV:IV + 3])) > 3000.0


def _numbers(lines):
    """{label: value} of the printed ``LABEL= value`` pairs."""
    out = {}
    for line in lines:
        for key, val in re.findall(r"([A-Z0-9/]+)=\s*([-+0-9.E]+)", line):
            out[key] = float(val)
    return out


def test_vehicle_lines_of_example3_first_trajectory(ex3):
    """The three summary lines after the first trajectory (l. 2304-2307, OCR-cleaned in the
    inventory: MPP/M1 0.244 -> 0.344), values to the printed digits where this trajectory's
    mass (accurate to ~1e-5 relative at this EREF) allows."""
    f = FlightModel(_accurate(ex3), optimum_angle=True).fly(dict(ex3.inputs))
    lines = electric_lines(f)
    assert lines[0].startswith("KE=.100  STRUCT=.100  ALFPOW= 34.000  PJ/M0= ")
    assert lines[2].startswith("K2=.200  VJET2= 2940.0  VC2= 30500.0  VB2= 43200.000  VSPH2= ")
    got = _numbers(lines)
    printed = {"PJ/M0": (1.0991951e-03, 2e-10), "PJ/M1": (6.5465583e-03, 5e-10), "MPP/M1": (0.344, 5e-4),
               "ETAPOW": (0.646, 5e-4), "ML/M1": (0.29637, 2e-5), "VB1": (11540.0, 0), "VSPH1": (3529.5483, 1e-3),
               "M1/M0": (0.168, 5e-4), "TSPIR": (0.0, 0), "TMISSION": (1200.0, 0), "VSPH2": (3336.5803, 5e-3),
               "ECC2": (1.0, 0), "CAPSML/M0": (0.05141, 1e-5), "K1": (0.369, 0), "VJET1": (4001.0, 0)}
    for key, (value, tol) in printed.items():
        assert got[key] == pytest.approx(value, abs=tol), key
    assert f.payload_ratio == pytest.approx(0.04976, abs=1e-5)  # l. 2302 (from 0.29637 x 0.167904)


SPIRAL = """
name: spiral
vehicle:
  electric: {alpha_ps: 30 kg/kW, tankage: 0.05, structure: 0.02}
  spiral: {circular_speed: 7795 m/s}
  stages:
    - duration: 300 d
      mass: 1000 kg
      isp: 3000 s
      flow_rate: 2.0e-5
      steering: specified
initial_state:
  position: [1.49597893e11 m, 0, 0]
  velocity: [0, 29784.7 m/s, 0]
"""


def test_escape_spiral_with_the_printed_fit():
    """Eqs. (19), (20), (55) with the printed coefficients: m0/m_ref = 1 - xi (1 - e^(-v_c/c)),
    xi = 0.28988 - 0.14084 x - 0.010483 x^2 - 0.00028355 x^3 with x = a0/g, t_s = xi (c/a0)
    (1 - e^(-v_c/c)) added to the mission time; payload = (m0/m_ref)(m_n/m0), eq. (15)."""
    case = loads_case(SPIRAL, "spiral.yaml")
    f = FlightModel(case).fly(dict(case.inputs))
    c, v_c = 3000 * G0, 7795.0
    a0 = 2.0e-5 * c / 1000.0
    x = a0 / G0
    xi = 0.28988 - 0.14084 * x - 0.010483 * x**2 - 0.00028355 * x**3
    t_s = xi * (c / a0) * (1 - math.exp(-v_c / c))
    mu = 1 - xi * (1 - math.exp(-v_c / c))
    assert f.value("spiral_time") == pytest.approx(t_s, rel=1e-13)
    assert f.value("mission_time") == pytest.approx(300 * 86400 + t_s, rel=1e-13)
    assert f.value("launch_mass_ratio") == pytest.approx(mu, rel=1e-13)
    m_p = 1000.0 - f.final_mass
    eta = 0.75 * c**2 / (c**2 + 14350.0**2)
    m_ps = 30e-3 * 2.0e-5 * c**2 / (2 * eta)  # eq. (3): alpha_ps P_r, P_r = -mdot0 c^2/(2 eta)
    m_n = 1000.0 - m_ps - m_p - 0.05 * m_p - 0.02 * 1000.0
    assert f.payload_ratio == pytest.approx(mu * m_n / 1000.0, rel=1e-12)
    lines = electric_lines(f)
    assert "TSPIR= " in lines[1] and _numbers(lines)["TSPIR"] == pytest.approx(t_s / 86400, abs=5e-4)


def test_dop853_agrees_through_the_power_breaks(ex2):
    """The compiled DOP853 (another tableau, error estimate and step control through the
    same event locator and jumps) against the compiled RK4 at tight tolerances: arrival
    mass, radius and the sensitivity column of psi0."""
    flights = []
    for name, opts in (("dop853", {"rtol": 1e-11, "atol": 1e-11}), ("nbody-rk4", {"eref": 1e-9})):
        case = replace(ex2, integrator=PluginUse(name, MappingProxyType(opts)))
        flights.append(FlightModel(case, optimum_angle=True).fly(dict(case.inputs), ("psi0",)))
    ref, rk4 = flights
    assert rk4.final_mass == pytest.approx(ref.final_mass, abs=1e-5)  # kg
    assert rk4.value("r") == pytest.approx(ref.value("r"), abs=1e3)  # m
    for slot in (IR, IR + 1, IV, IV + 1, IM, ILV, ILV + 1, ILM):
        assert rk4.sens[slot, 0] == pytest.approx(ref.sens[slot, 0], rel=1e-5), slot
