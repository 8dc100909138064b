"""Launch vehicles in the engine: Earth-fixed start, stages, mass model, case validation.

Truth: eqs. (126)-(127) inverted independently (oblate_earth.inertial_to_earth_fixed),
Example 4's printed state at the end of the vertical rise (l. 2593-2597), the manual's
derivation of the structure factor (l. 2531-2535) and of the payload ratio (l. 2888), and
the exact error messages of the case loader.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.errors import CaseError
from workbench.kernels.layout import IM, IR, IV, REC_EVENT, REC_START
from workbench.kernels.oblate_earth import AE, OMEGA_EARTH, inertial_to_earth_fixed

EX4 = (Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example4_nuclear_shuttle.yaml").read_text()


def case(text=EX4):
    return loads_case(text, "cases/x.yaml")


def error(text) -> str:
    with pytest.raises(CaseError) as exc:
        case(text)
    return str(exc.value)


def three_d(text=EX4, lat="0 deg", azi="90 deg", rise="20 s", speed="0 m/s", rotation=True, oblate=False):
    text = text.replace("  dimensions: 2", "  dimensions: 3")
    text = text.replace("    latitude: 0 deg ", f"    latitude: {lat} ").replace("    azimuth: 90 deg ", f"    azimuth: {azi} ")
    text = text.replace("    vertical_rise: 20 s ", f"    vertical_rise: {rise} ").replace("    speed: 0 m/s ", f"    speed: {speed} ")
    text = text.replace("costates:                    # alternative set at the start of phase 2 (NBVP = 2)\n"
                        "  psi0: 54 deg               # PS\n  psi_dot0: 0.053 deg/s      # DPS\n",
                        "costates:\n  lambda_v: [1, 1, 0.1]\n")
    text = text.replace("\nlevel1:", "\nxlevel1:").split("\nxlevel1:")[0] + "\n"
    if not rotation:
        text = text.replace("    - use: earth-rotation    # 7.29211515e-5 rad/s (Table I)\n", "")
    if oblate:
        text = text.replace("    - use: aerodynamics\n", "    - use: oblate-earth\n    - use: aerodynamics\n")
    return text


def test_example4_state_after_the_vertical_rise_matches_the_print():
    """l. 2590-2597 (first trajectory, ELEV = 89.4 deg): X = 6378713.7, Y = 9302.8701,
    VX = 57.377169, VY = 465.83565, RMASS = 1862904.0, R = 6378720.4 (single precision)."""
    c = case()
    model = FlightModel(c)
    inputs = dict(c.inputs, **{"earth_fixed.elevation": math.radians(89.4)})
    y = model.initial_state(inputs)
    assert y[IR:IR + 3] == pytest.approx([6378713.7, 9302.8701, 0.0], abs=0.15)
    assert y[IV:IV + 3] == pytest.approx([57.377169, 465.83565, 0.0], abs=5e-4)
    assert y[IM] == pytest.approx(1862904.0, abs=0.05)
    d = model.departure(inputs)
    assert d.t0 == 20.0
    assert d.R_liftoff == pytest.approx([AE + 10.0, 0.0, 0.0])
    assert d.V_liftoff == pytest.approx([0.0, OMEGA_EARTH * (AE + 10.0), 0.0])  # at rest on the Earth
    lat, lon, alt, vr, elev, azi = inertial_to_earth_fixed(d.R, d.V, OMEGA_EARTH, AE)
    assert (lat, alt, vr, elev, azi) == pytest.approx((0.0, 560.54, 58.059772, 89.4, 90.0), abs=1e-2)
    assert lon == pytest.approx(math.degrees(OMEGA_EARTH * 20.0), abs=1e-12)  # the site turned


@pytest.mark.parametrize("lat, azi", [("28.5 deg", "72 deg"), ("-51.6 deg", "160 deg"), ("80 deg", "300 deg")])
def test_earth_fixed_round_trip(lat, azi):
    """Eqs. (126)-(127) and back, with no rise and no latitude corrections (spherical,
    non-rotating), then with rotation: the velocity's vertical tilts north by eq. (133)."""
    c = case(three_d(lat=lat, azi=azi, rise="0 s", speed="250 m/s", rotation=False))
    inputs = dict(c.inputs)
    y = FlightModel(c).initial_state(inputs)
    got = inertial_to_earth_fixed(y[IR:IR + 3], y[IV:IV + 3], 0.0, AE)
    want = [math.degrees(inputs[f"earth_fixed.{k}"]) if k in ("latitude", "longitude", "elevation", "azimuth")
            else inputs[f"earth_fixed.{k}"] for k in ("latitude", "longitude", "altitude", "speed", "elevation",
                                                       "azimuth")]
    want[5] %= 360.0
    assert got == pytest.approx(want, abs=1e-9)
    # rotating Earth: the same site; with elevation 90 deg the relative velocity points along
    # the latitude phi + dphi, dphi = omega^2 r cos(phi) sin(phi) / g (eq. (133))
    text = three_d(lat=lat, azi=azi, rise="0 s", speed="250 m/s").replace("89.3642712 deg", "90 deg")
    c = case(text)
    inputs = dict(c.inputs)
    y = FlightModel(c).initial_state(inputs)
    R, V = y[IR:IR + 3], y[IV:IV + 3]
    Vr = V - OMEGA_EARTH * np.array([-R[1], R[0], 0.0])
    phi = inputs["earth_fixed.latitude"]
    r = np.linalg.norm(R)
    dphi = OMEGA_EARTH**2 * r * math.cos(phi) * math.sin(phi) / (3.98600991e14 / r**2)
    assert math.asin(Vr[2] / np.linalg.norm(Vr)) == pytest.approx(phi + dphi, abs=1e-12)
    assert math.asin(R[2] / r) == pytest.approx(phi, abs=1e-12)  # the position keeps phi


def test_oblate_start_aligns_the_vertical_with_j2_gravity():
    from workbench.kernels.launch_site import geodetic_latitude

    c = case(three_d(lat="45 deg", rise="0 s", speed="100 m/s", rotation=False, oblate=True)
             .replace("89.3642712 deg", "90 deg"))
    y = FlightModel(c).initial_state(dict(c.inputs))
    V = y[IV:IV + 3]
    r = np.linalg.norm(y[IR:IR + 3])
    assert math.asin(V[2] / np.linalg.norm(V)) == pytest.approx(geodetic_latitude(math.pi / 4, r, AE, 1082.7e-6))


def test_structure_factor_and_payload_ratio_as_in_example4():
    """k_s = [0.02 (2e6)(1.25) + (1/3)(140)(1200)] / 2e6 = 0.053 (l. 2535); payload ratio
    m_f/m0 - k_t m_p/m0 - k_s: NBODY's 0.169404 - 0.1 (0.830596) - 0.053 = 0.033344 (l. 2888)."""
    c = case()
    f = FlightModel(c, optimum_angle=True).fly(dict(c.inputs))
    assert f.ok
    assert f.structure_factor == pytest.approx(0.053, abs=1e-15)
    assert f.tankage_factor == 0.1
    mr = f.final_mass / f.initial_mass
    assert f.initial_mass == 2.0e6
    assert f.payload_ratio == pytest.approx(mr - 0.1 * (1 - mr) - 0.053, abs=1e-15)
    assert f.stages[0].t_start == 0.0 and f.stages[0].m_start == 2.0e6  # DELV includes the rise
    assert f.stages[0].delta_v == pytest.approx(425 * 9.80665 * math.log(2e6 / (2e6 - 6854.8023 * 222.64879)),
                                                rel=1e-7)


def test_mass_drop_between_stages():
    """VMASS(i) < 0: the mass drops by |VMASS(i)| between stages i-1 and i (l. 1296-1299)."""
    text = EX4.replace("    - duration: 1100 s       # TB(2), level-1 unknown\n",
                       "    - duration: 1100 s       # TB(2), level-1 unknown\n      mass_drop: 50000 kg\n")
    c = case(text)
    f = FlightModel(c, optimum_angle=True).fly(dict(c.inputs))
    s1, s2 = f.stages
    assert s2.m_start == pytest.approx(s1.m_end - 50000.0, abs=1e-6)
    burnt = (s1.m_start - s1.m_end) + (s2.m_start - s2.m_end)
    assert f.payload_ratio == pytest.approx(f.final_mass / 2e6 - 0.1 * burnt / 2e6 - f.structure_factor)


def test_costates_start_with_the_first_optimal_stage():
    """The alternative set (eqs. (74)-(79)) applies at the start of stage 2 (NBVP): psi is
    54 deg there and lambda_7 = c lambda / m with kappa0 = 0 (l. 2625-2632), and eq. (68a)
    holds at that point."""
    c = case()
    f = FlightModel(c, optimum_angle=True).fly(dict(c.inputs))
    k = next(i for i in range(len(f.t)) if f.t[i] == f.stages[1].t_start and f.kind[i] == REC_START)
    y = f.y[k]
    assert math.degrees(math.atan2(y[8], y[7])) == pytest.approx(54.0)
    assert y[13] == pytest.approx(1200 * 9.80665 / y[IM], rel=1e-12)
    l1, l2, l4, l5 = y[7], y[8], y[10], y[11]
    x, yy, vx, vy = y[0], y[1], y[3], y[4]
    assert l1 * vy - l2 * vx + l4 * yy - l5 * x == pytest.approx(0.0, abs=1e-12 * l1 * vy)
    assert not np.any(f.y[1:k, 7:14])  # no costates during the atmospheric phase


@pytest.mark.parametrize("old, new, message", [
    ("    - duration: 1100 s       # TB(2), level-1 unknown\n      isp: 1200 s\n", "    - isp: 1200 s\n",
     "cases/x.yaml:50: vehicle.stages[2].duration: every stage needs a flight time: duration (TB > 0) or "
     "end_time (TB < 0, the total time of stages 1 to i; l. 1301-1302)"),
    ("      - [8, 0.5, 0, 0]", "      - [0.8, 0.5, 0, 0]",
     "cases/x.yaml:38: vehicle.aerodynamics.drag0[9]: Mach numbers must increase: got 0.8 after 1 "
     "(M_1, a, b, c, M_2, a, b, c, ..., M_n (l. 1325))"),
    ("      - [100]", "      - [100, 3]",
     "cases/x.yaml:35: vehicle.aerodynamics.drag0: expected 4 n + 1 numbers, M_1, a, b, c, M_2, a, b, c, ..., "
     "M_n (l. 1325), got 14"),
    ("    latitude: 0 deg ", "    latitude: 95 deg ",
     "cases/x.yaml:59: initial_state.earth_fixed.latitude: expected a value between -90 and 90 deg, got '95 deg'"),
    ("    latitude: 0 deg ", "    latitude: 5 deg ",
     "cases/x.yaml:59: initial_state.earth_fixed.latitude: a 2-dimensional case keeps z = 0: an equatorial "
     "site (latitude 0) and an east or west launch (azimuth 90 or 270 deg), got '5 deg'"),
    ("    vertical_rise: 20 s ", "    vertical_rise: 300 s ",
     "cases/x.yaml:65: initial_state.earth_fixed.vertical_rise: expected a value below the first stage's "
     "duration (222.649 s), got '300 s'"),
    ("      mass: 2.0e6 kg         # VMASS\n", "      mass: 2.0e6 kg\n      mass_drop: 10 kg\n",
     "cases/x.yaml:43: vehicle.stages[1].mass_drop: the first stage has no stage before it to drop mass "
     "from: give mass"),
    ("      body: earth", "      body: mars",
     "cases/x.yaml:58: initial_state.earth_fixed: an Earth-fixed start needs the Earth as central body "
     "(model.forces: point-mass body: earth), got 'mars'"),
    ("      atmosphere: us1962", "      atmosphere: us1976",
     "cases/x.yaml:22: model.forces[3].atmosphere: expected one of us1962 (installed atmospheres plugins), "
     "got 'us1976'"),
    ("      reference_area: 100 m^2", "      reference_area: -100 m^2",
     "cases/x.yaml:47: vehicle.stages[1].reference_area: expected a value >= 0 m^2, got '-100 m^2'"),
])
def test_bad_launch_input_messages(old, new, message):
    assert old in EX4
    assert error(EX4.replace(old, new)) == message


@pytest.mark.parametrize("integrator,options", [("nbody-rk4", {"eref": 1e-10}),
                                                ("dp87", {"rtol": 1e-12, "atol": 1e-12})])
def test_integrated_partials_with_earth_terms_match_finite_differences(integrator, options):
    """With every force term supplying its Jacobian (rotation, drag through the 1962
    atmosphere, the p A_e loss), Example 4's level 1 gets integrated partials (NBODY used
    finite differences for NOPT 7, l. 706-708): d(altitude, v, gamma)/d(psi0, psi_dot0,
    (t_f)_2) agree with central differences of whole flights to 1e-7 of each column
    (measured: 1.7e-8 with RK4 at EREF 1e-10, 1.8e-9 with dp87 at 1e-12)."""
    from dataclasses import replace
    from types import MappingProxyType

    from workbench.case.model import PluginUse
    from workbench.runners.level1 import Level1Problem

    c = replace(case(), integrator=PluginUse(integrator, MappingProxyType(options)))
    model = FlightModel(c, optimum_angle=True)
    problem = Level1Problem(c, model)
    assert problem.integrated
    x = problem.x0()
    f = model.fly(problem.inputs(x), problem.names)
    G = np.array([f.gradient(n) @ f.sens for n in problem.outputs])
    fd = np.zeros_like(G)
    for j in range(len(x)):
        h = 1e-6 * abs(x[j])
        up, dn = x.copy(), x.copy()
        up[j] += h
        dn[j] -= h
        fu, fm = model.fly(problem.inputs(up)), model.fly(problem.inputs(dn))
        fd[:, j] = [(fu.value(n) - fm.value(n)) / (2 * h) for n in problem.outputs]
    assert (np.abs(G - fd).max(axis=0) <= 1e-7 * np.abs(fd).max(axis=0)).all()


def test_integrated_partials_through_a_stage2_costate_start():
    """Without atmosphere (rotation only, spherical Earth) the integrated partials carry
    d(state)/d(psi0, psi_dot0) from the stage-2 entry, where eqs. (74)-(79) set the costates
    from the entry state: they agree with finite differences."""
    from workbench.engine.flight import FlightModel
    from workbench.runners.level1 import Level1Problem

    text = EX4.replace("    - use: aerodynamics\n      atmosphere: us1962\n", "")
    text = text.replace("      reference_area: 100 m^2    # REFA\n      exit_area: 40 m^2          # AEXIT\n", "")
    G = {}
    for mode in ("integrated", "finite-difference"):
        c = case(text.replace("  tolerance: 1.0e-4", f"  tolerance: 1.0e-4\n  partials: {mode}"))
        problem = Level1Problem(c, FlightModel(c, optimum_angle=True))
        assert problem.integrated == (mode == "integrated")
        G[mode] = problem.evaluate(problem.x0(), partials=True).G / problem.weights[:, None]
    scale = np.abs(G["finite-difference"]).max(axis=0)
    assert np.abs(G["integrated"] - G["finite-difference"]).max(axis=0) == pytest.approx(
        np.zeros(3), abs=2e-3 * scale.max())
    assert (np.abs(G["integrated"] - G["finite-difference"]) <= 2e-3 * scale[None, :]).all()


def test_events_on_atmospheric_quantities():
    """Events (LOOKX) on compiled flight quantities: Mach 1 and a dynamic pressure of 20 kPa
    on the way up are located exactly."""
    text = EX4.replace("""events:                      # LOOKX = -479: one printout when the path angle reaches zero
""", """events:
  - {quantity: mach, equals: 1, once: true}
  - {quantity: dynamic_pressure, equals: 20000 Pa, once: true}
""").replace("  - quantity: gamma\n    equals: 0 deg\n    action: continue\n    once: true\n", "")
    c = case(text.replace("equals: 20 kPa", "equals: 20000 Pa"))
    f = FlightModel(c, optimum_angle=True).fly(dict(c.inputs))
    assert [q for _, q in f.events] == ["dynamic_pressure", "mach"]  # q = 22.4 kPa at Mach 0.93 (l. 2750)
    for t, q in f.events:
        i = next(j for j in range(len(f.t)) if f.t[j] == t and f.kind[j] == REC_EVENT)
        assert f.value_at(i, q) == pytest.approx(1.0 if q == "mach" else 20000.0, rel=1e-9)
