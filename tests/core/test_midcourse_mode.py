"""MAESTRO mode 3 as the ``midcourse`` mode plugin on the translunar case
(cases/maestro/rae_b_midcourse.yaml: the Earth's point mass and the DE421 Moon): each
guidance law meets its constraints within the case's tolerances, the minimum-fuel correction
has no part along the critical direction and is the smallest, JET's start, and the answer
flown again by scipy's DOP853 with the Moon read from the jpl-de plugin (an integration
independent of the engine) reaches the desired periapsis and inclination."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from workbench import cli
from workbench.case import loads_case
from workbench.constants import mu_of
from workbench.errors import CaseError
from workbench.registry import default_registry
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "rae_b_midcourse.yaml"
# the case scans four execution times; the tests but the scan's solve the first one
SCAN = "  scan_count: 4            # JMC: the correction at 12, 24, 36 and 48 h (KTF = 0), as a mission analysis\n"
CASE_TEXT = CASE.read_text()
TEXT = CASE_TEXT.replace(SCAN, "  scan_count: 1\n")
assert TEXT != CASE_TEXT
R_P, INC = 2.838e6, math.radians(116.5)  # PSID(1), PSID(2)
T_F, V_INF, EXCESS = 72 * 3600.0, 1000.0, 800.0  # the case's PSID(3)-(5)
LAWS = ("minimum-fuel", "fixed-time-of-arrival", "fixed-target-energy", "variable-target-energy")


def _text(law, jet=False):
    return TEXT.replace("law: minimum-fuel", f"law: {law}").replace("jet: false", f"jet: {str(jet).lower()}")


@pytest.fixture(scope="module")
def solved():
    return {law: run(loads_case(_text(law), "rae_b_midcourse.yaml")) for law in LAWS}


def test_the_section_is_validated():
    assert loads_case(TEXT, "m.yaml").mode == "midcourse"
    at = TEXT.splitlines().index("midcourse:") + 1
    with pytest.raises(CaseError) as exc:
        loads_case(TEXT.replace("law: minimum-fuel", "law: minimum-time"), "m.yaml")
    assert str(exc.value).startswith(f"m.yaml:{at + 2}: midcourse.law: ") and "fixed-time-of-arrival" in str(exc.value)
    with pytest.raises(CaseError) as exc:
        loads_case(_text("fixed-target-energy").replace("  v_infinity: 1000 m/s", "  #"), "m.yaml")
    assert str(exc.value) == (f"m.yaml:{at + 1}: midcourse.v_infinity: the fixed-target-energy law needs the "
                              "approach's v-infinity (e.g. 620 m/s)")
    with pytest.raises(CaseError) as exc:
        loads_case(TEXT.replace("execution_time: 12 h", "execution_time: -1 h"), "m.yaml")
    assert str(exc.value).startswith(f"m.yaml:{at + 1}: midcourse.execution_time: expected a value >= 0")


@pytest.mark.parametrize("law", LAWS)
def test_each_law_meets_its_constraints(solved, law):
    res = solved[law]
    assert res.status == "converged", res.message
    b = res.block
    psi, tol = np.abs(b["psi"]), np.array(b["tolerances"])
    assert np.all(psi[:len(tol)] <= tol)
    got = b["achieved"]
    assert abs(got["b_t"] - got["desired_b_t"]) <= 1e3 and abs(got["b_r"] - got["desired_b_r"]) <= 1e3  # m
    # the periapsis constraints behind the B-vector: within 1 km of B, 0.2 km and 0.005 deg here
    assert abs(got["radius_at_closest_approach"] - R_P) < 500.0  # m
    assert abs(got["inclination"] - INC) < math.radians(0.01)
    third = {"fixed-time-of-arrival": ("flight_time", T_F, 10.0), "fixed-target-energy": ("v_infinity", V_INF, 0.1),
             "variable-target-energy": ("excess", EXCESS, 0.1)}.get(law)
    if third:
        name, want, tol3 = third
        assert abs(got[name] - want) <= tol3
    unc = b["uncorrected"]  # the coast the correction was needed for: 1223 km at 22 deg
    assert abs(unc["radius_at_closest_approach"] - R_P) > 1e6 and abs(unc["inclination"] - INC) > 1.0


def test_minimum_fuel_is_normal_to_the_critical_direction_and_smallest(solved):
    """MFG (l. 4787-4823): the correction lies in the critical plane and is the least that
    meets B.T and B.R, so no larger than the laws with a third constraint (measured 32.14
    against FTA 36.14, VTE 87.30 and FTE 94.34 m/s)."""
    mfg = solved["minimum-fuel"].block
    dv = np.array(mfg["dv"])
    c = np.array(mfg["critical_direction"])
    assert abs(np.linalg.norm(c) - 1.0) < 1e-12
    assert abs(dv @ c) < 1e-9 * np.linalg.norm(dv)  # m/s
    for law in LAWS[1:]:
        assert mfg["dv_size"] <= solved[law].block["dv_size"]
    assert abs(solved["fixed-time-of-arrival"].block["dv_along_critical"]) > 1.0  # FTA uses that direction


class Scipy:
    """The case's force model written out for scipy's DOP853 (rtol 1e-12): the Earth's point
    mass and the Moon's direct and indirect terms, the Moon from the jpl-de plugin; an optional
    thrust of exhaust speed c and flow mdot along u."""

    def __init__(self):
        self.case = loads_case(TEXT, "m.yaml")
        self.eph = default_registry().get("ephemerides", "jpl-de")(frame="icrf")
        self.mu_e, self.mu_m = self.case.inputs["forces.point-mass.mu"], mu_of("moon")
        self.t0 = self.case.inputs["epoch"]

    def moon(self, t):
        return np.asarray(self.eph.state("moon", "earth", self.t0 + t), float)

    def rhs(self, t, y, thrust=None):
        m = self.moon(t)[:3]
        d = y[:3] - m
        a = -self.mu_e * y[:3] / np.linalg.norm(y[:3]) ** 3 - self.mu_m * (d / np.linalg.norm(d) ** 3
                                                                          + m / np.linalg.norm(m) ** 3)
        if thrust is None:
            return np.concatenate([y[3:6], a, [0.0]])
        u, c, mdot = thrust
        return np.concatenate([y[3:6], a + c * mdot / y[6] * u, [-mdot]])

    def fly(self, t1, t2, y, thrust=None):
        sol = solve_ivp(self.rhs, (t1, t2), y, method="DOP853", rtol=1e-12, atol=1e-6, args=(thrust,))
        return sol.y[:, -1]

    def closest(self, t1, y):
        """(distance, inclination, time) at closest approach of the Moon."""
        def ca(t, y, _):
            x = self.moon(t)
            return (y[:3] - x[:3]) @ (y[3:6] - x[3:])
        ca.terminal, ca.direction = True, 1
        sol = solve_ivp(self.rhs, (t1, 6 * 86400.0), y, method="DOP853", rtol=1e-12, atol=1e-6, events=ca,
                        args=(None,))
        t, y = sol.t_events[0][0], sol.y_events[0][0]
        x = self.moon(t)
        d, w = y[:3] - x[:3], y[3:6] - x[3:]
        h = np.cross(d, w)
        return np.linalg.norm(d), math.acos(h[2] / np.linalg.norm(h)), t


def test_the_answer_flown_by_scipy_reaches_the_desired_orbit(solved):
    """The case's coast with the MFG correction at 12 h, flown again by scipy."""
    b = solved["minimum-fuel"].block
    sp = Scipy()
    y0 = np.array([sp.case.inputs[f"initial.{k}"] for k in ("x", "y", "z", "vx", "vy", "vz")] + [331.4])
    y1 = sp.fly(0.0, b["execution_time"], y0)
    assert np.linalg.norm(y1[:3] - b["execution_state"][:3]) < 10.0  # m: the engine's execution state
    y1[3:6] += b["dv"]
    r, inc, t = sp.closest(b["execution_time"], y1)
    assert abs(r - b["achieved"]["radius_at_closest_approach"]) < 50.0  # m
    assert abs(t - b["achieved"]["flight_time"]) < 1.0  # s
    assert abs(r - R_P) < 1000.0 and abs(inc - INC) < 1e-3


def test_verification_with_the_finite_burn():
    """Mode 5's check: the MFG correction burnt over 216.5 s (4.77 kg at Table I's 0.02204 kg/s,
    ASPMC 226 s) centred on the execution time moves closest approach by metres (measured:
    B.T +9.2 m, r_ca -3.5 m; ten times less for a ten times shorter burn); the same burn
    integrated by scipy with the thrust along DV lands 0.06 m from the closed form's, and the
    burn flown by the engine (mode 5 proper) 0.010 m from it."""
    res = run(loads_case(TEXT.replace("  jet: false", "  jet: false\n  verify: true"), "m.yaml"))
    assert res.status == "converged", res.message
    b = res.block
    v = b["verification"]
    assert abs(v["burn_time"] - b["fuel"] / 0.02204) < 1e-6 and abs(v["ignition_time"] - (43200.0 - v["burn_time"] / 2)) < 1e-9
    assert abs(v["shift"]["b_t"]) < 50.0 and abs(v["shift"]["radius_at_closest_approach"]) < 20.0  # m
    assert abs(v["shift"]["flight_time"]) < 0.1  # s
    sp = Scipy()
    y_ig = np.concatenate([v["ignition_state"], [331.4]])
    dv = np.array(b["dv"])
    y_bo = sp.fly(v["ignition_time"], v["burnout_time"], y_ig, (dv / np.linalg.norm(dv), 9.80665 * 226.0, 0.02204))
    assert abs(y_bo[6] - v["mass_at_burnout"]) < 1e-9  # kg
    r, inc, t = sp.closest(v["burnout_time"], y_bo)
    assert abs(r - v["achieved"]["radius_at_closest_approach"]) < 2.0  # m
    assert abs(t - v["achieved"]["flight_time"]) < 0.1  # s
    # the same burn flown by the engine itself (steering: inertial along DV, the chemical motor):
    # the rocket equation's |DV| and fuel, and closest approach within 1 m of MCBURN's closed form
    # (measured 0.010 m in r_ca, 0.015 m in B.T) and of scipy's burn
    e = v["engine"]
    assert abs(e["delta_v"] - b["dv_size"]) < 1e-6 and abs(e["fuel"] - b["fuel"]) < 1e-6  # m/s, kg
    assert abs(e["mass_at_burnout"] - v["mass_at_burnout"]) < 1e-9  # kg
    u = np.array([math.cos(e["thrust_declination"]) * math.cos(e["thrust_right_ascension"]),
                  math.cos(e["thrust_declination"]) * math.sin(e["thrust_right_ascension"]),
                  math.sin(e["thrust_declination"])])
    assert np.linalg.norm(u - dv / np.linalg.norm(dv)) < 1e-12
    # the stations' view at ignition (12 h out, 1.6e8 m from the Earth: some of the eight see it)
    views = e["stations_at_ignition"]
    assert len(views) == 8 and any(w["visible"] for w in views) and not all(w["visible"] for w in views)
    assert all(abs(e["minus_closed_form"][k]) < 1.0 for k in ("b_t", "b_r", "radius_at_closest_approach"))  # m
    assert abs(e["minus_closed_form"]["flight_time"]) < 0.01  # s
    assert abs(r - e["achieved"]["radius_at_closest_approach"]) < 2.0 and abs(t - e["closest_approach_time"]) < 0.1


def test_jet_start_and_the_json_block(tmp_path):
    """JET's patched-conic first guess (MCKLUG): measured 3.9 m/s from the FTA answer, which
    then takes no more trials than from zero."""
    path = tmp_path / "fta.yaml"
    path.write_text(_text("fixed-time-of-arrival", jet=True))
    out = tmp_path / "fta.json"
    assert cli.main(["run", str(path), "--json", str(out), "--quiet"]) == 0
    data = json.loads(out.read_text())
    assert data["mode"] == "midcourse" and data["status"] == "converged"
    b = data["midcourse"]
    assert np.linalg.norm(np.array(b["jet"]["dv"]) - np.array(b["dv"])) < 10.0  # m/s
    cold = run(loads_case(_text("fixed-time-of-arrival"), "m.yaml")).block
    assert b["trials"] <= cold["trials"] and abs(b["dv_size"] - cold["dv_size"]) < 0.01  # m/s
    assert b["history"][0]["dv"] == b["minimum_fuel_start"]["dv"]
    # POST: the fuel by the rocket equation at ASPMC = 226 s, the burn time at the motor's flow
    assert abs(b["fuel"] - b["mass"] * -math.expm1(-b["dv_size"] / (9.80665 * 226.0))) < 1e-9
    assert abs(b["burn_time"] - b["fuel"] / 0.02204) < 1e-6  # s at constant flow


def test_b_plane_constraints_bvd():
    """IBTR 1 with Table I's BVD (B.T = B.R = 6000 km): MFG and FTA meet them within TOL."""
    text = TEXT.replace("constraints: periapsis", "constraints: b-plane\n  b_t: 6000 km\n  b_r: 6000 km")
    sizes = {}
    for law in ("minimum-fuel", "fixed-time-of-arrival"):
        res = run(loads_case(text.replace("law: minimum-fuel", f"law: {law}"), "m.yaml"))
        assert res.status == "converged", res.message
        got = res.block["achieved"]
        assert abs(got["b_t"] - 6.0e6) <= 1e3 and abs(got["b_r"] - 6.0e6) <= 1e3  # m
        sizes[law] = res.block["dv_size"]
    assert sizes["minimum-fuel"] <= sizes["fixed-time-of-arrival"]  # measured 38.60 against 52.42 m/s


def test_scan_over_execution_times():
    """PROTO's scan (KTF = 0, JMC times DELTMC apart): every point meets the constraints and a
    later correction costs more (measured 32.14, 38.44, 49.48, 70.87 m/s at 12, 24, 36, 48 h)."""
    res = run(loads_case(CASE_TEXT, "rae_b_midcourse.yaml"))  # the case as it is bundled
    assert res.status == "converged", res.message
    rows = res.block["scan"]
    assert [r["execution_time"] for r in rows] == [43200.0, 86400.0, 129600.0, 172800.0]
    assert all(r["converged"] and abs(r["achieved"]["radius_at_closest_approach"] - R_P) < 500.0 for r in rows)
    sizes = [r["dv_size"] for r in rows]
    assert all(b > a for a, b in zip(sizes, sizes[1:]))
    assert rows[0]["dv_size"] == res.block["dv_size"]  # the block's correction is the first point's


def test_mars_arrival_b_plane_targeting():
    """The mode about another central body and target (cases/maestro/mars_arrival_bplane.yaml:
    the Sun and DE421's Mars): MFG and FTA (to the uncorrected arrival time) meet B.T = 8000 km,
    B.R = 4000 km within 1 km; the achieved hyperbola satisfies |B|^2 = r_p^2 + 2 mu r_p /
    v_inf^2 (the asymptote's miss distance, from the energy and the angular momentum)."""
    text = (Path(__file__).resolve().parents[2] / "cases" / "maestro" / "mars_arrival_bplane.yaml").read_text()
    sizes = {}
    for law in ("minimum-fuel", "fixed-time-of-arrival"):
        res = run(loads_case(text.replace("law: minimum-fuel", f"law: {law}"), "mars.yaml"))
        assert res.status == "converged", res.message
        b = res.block
        got = b["achieved"]
        assert abs(got["b_t"] - 8.0e6) <= 1e3 and abs(got["b_r"] - 4.0e6) <= 1e3  # m
        r_p, v = got["radius_at_closest_approach"], got["v_infinity"]
        assert abs(math.hypot(got["b_t"], got["b_r"]) - math.sqrt(r_p**2 + 2 * mu_of("mars") * r_p / v**2)) < 100.0
        assert b["uncorrected"]["radius_at_closest_approach"] < 3.4e6  # m: it would hit Mars (radius 3390 km)
        sizes[law] = b["dv_size"]
    assert sizes["minimum-fuel"] <= sizes["fixed-time-of-arrival"]  # m/s: measured 0.61 against 4.97


def test_minimum_total_fuel_is_no_worse_than_mfg_or_fta(solved):
    """MTF (MINTF): FTA inside a search of the flight time for the least total correction fuel
    (the midcourse fuel and POST's trim fuel after RETDV's retro at closest approach). Measured:
    22.22 kg at 73.84 h against MFG's 22.82 kg and FTA's 24.19 kg (at 72 h)."""
    res = run(loads_case(_text("minimum-total-fuel"), "m.yaml"))
    assert res.status == "converged", res.message
    b = res.block
    total = b["post"]["total_fuel"]
    assert total <= solved["minimum-fuel"].block["post"]["total_fuel"]
    assert total <= solved["fixed-time-of-arrival"].block["post"]["total_fuel"]
    assert abs(total - min(p["total_fuel"] for p in b["mintf"])) < 1e-12
    times = [p["flight_time"] for p in b["mintf"]]
    assert b["mintf"][0]["law"] == "minimum-fuel" and abs(times[1] - times[0] - 1800.0) < 10.0  # s: MINTF's step
    got = b["achieved"]
    assert abs(got["radius_at_closest_approach"] - R_P) < 500.0 and abs(got["inclination"] - INC) < math.radians(0.01)
    p = b["post"]  # the budget: RETDV after the midcourse burn, the trim from the rocket equation
    m_f = 331.4 * math.exp(-b["dv_size"] / (9.80665 * 226.0))
    assert abs(p["retro_dv"] - 9.80665 * 282.5 * math.log(m_f / (m_f - 71.1))) < 1e-9  # m/s
    assert abs(p["trim_fuel"] - (m_f - 71.1) * -math.expm1(-p["trim_dv"] / (9.80665 * 226.0))) < 1e-9  # kg
    assert abs(p["total_fuel"] - p["midcourse_fuel"] - p["trim_fuel"]) < 1e-12


def test_scan_over_flight_times(solved):
    """PROTO's KTF > 0: FTA at five flight times an hour apart from 71 h, each from the last, the
    partials regenerated on the first and fifth (every fourth hour). Each meets its flight time
    within TOL(3) and r_p within TOL; at 72 h it is the FTA answer of the case; none is smaller
    than MFG's correction, the least over all flight times (measured 48.67, 36.14, 32.28, 38.89,
    51.57 m/s against MFG's 32.144 m/s at 72.84 h); reused partials cost 7-8 flights a point
    against 12-16 with new ones."""
    text = TEXT.replace("  jet: false", "  jet: false\n  flight_time_count: 5\n  flight_time_step: 1 h")
    res = run(loads_case(text.replace("flight_time: 72 h", "flight_time: 71 h"), "m.yaml"))
    assert res.status == "converged", res.message
    rows = res.block["flight_time_scan"]
    assert [r["flight_time"] for r in rows] == [(71 + j) * 3600.0 for j in range(5)]
    assert [r["partials_regenerated"] for r in rows] == [True, False, False, False, True]
    for r in rows:
        assert r["converged"] and abs(r["achieved"]["flight_time"] - r["flight_time"]) <= 10.0  # s, TOL(3)
        assert abs(r["achieved"]["radius_at_closest_approach"] - R_P) < 500.0  # m
        assert r["dv_size"] >= solved["minimum-fuel"].block["dv_size"] - 1e-3  # m/s
    assert abs(rows[1]["dv_size"] - solved["fixed-time-of-arrival"].block["dv_size"]) < 0.01  # m/s
    assert max(r["flights"] for r in rows if not r["partials_regenerated"]) < min(
        r["flights"] for r in rows if r["partials_regenerated"])


def test_fixed_attitude_scan(solved):
    """PROTO's KTF < 0 (FIXATG): the correction held along MFG's direction, its size stepped by
    a quarter of MFG's |DV|: at zero it is the uncorrected arrival, at four steps MFG's (2838.126
    km, 116.498 deg), and the fuel budget is least there (22.82 kg; measured 48.46 and 50.24 kg
    a step either side). No targeting: the scan's status is "completed"."""
    b = solved["minimum-fuel"].block
    dv = np.array(b["dv"])
    size = float(np.linalg.norm(dv))
    ra, dec = math.degrees(math.atan2(dv[1], dv[0])), math.degrees(math.asin(dv[2] / size))
    text = TEXT.replace("  jet: false", f"  jet: false\n  fixed_attitude_count: 6\n  dv_step: {size / 4!r} m/s\n"
                                        f"  right_ascension: {ra!r} deg\n  declination: {dec!r} deg")
    res = run(loads_case(text, "m.yaml"))
    assert res.status == "completed", res.message
    rows = res.block["fixed_attitude_scan"]
    assert len(rows) == 7 and all(r["reached"] for r in rows)
    assert abs(rows[0]["radius_at_closest_approach"] - b["uncorrected"]["radius_at_closest_approach"]) < 1e-3
    assert abs(rows[4]["radius_at_closest_approach"] - b["achieved"]["radius_at_closest_approach"]) < 1.0  # m
    assert abs(rows[4]["inclination"] - b["achieved"]["inclination"]) < 1e-6  # rad
    assert min(range(7), key=lambda k: rows[k]["total_fuel"]) == 4
    assert abs(rows[4]["total_fuel"] - b["post"]["total_fuel"]) < 1e-3  # kg
    assert rows[1]["below_surface"] and not rows[4]["below_surface"]  # 795 km < the Moon's 1737 km


def test_the_two_scans_exclude_each_other():
    text = TEXT.replace("  jet: false", "  jet: false\n  flight_time_count: 2\n  fixed_attitude_count: 3")
    with pytest.raises(CaseError) as err:
        loads_case(text, "m.yaml")
    assert "m.yaml:" in str(err.value) and "fixed_attitude_count" in str(err.value)


def test_the_solver_from_a_given_state(solved):
    """``solve`` as a function of an execution state and the case, without files (the Monte
    Carlo mode's use): from the case's own state it repeats the mode's MFG answer; from a state
    displaced by 10 km it converges to the constraints with another correction."""
    from wb_builtin.maestro.midcourse import Coast, solve

    case = loads_case(TEXT, "m.yaml")
    spec = dict(case.sections["midcourse"])
    coast = Coast(case, default_registry(), spec)
    y = coast.execution_state()
    same = solve(coast, dict(spec), y_exec=y)
    assert np.allclose(same["dv"], solved["minimum-fuel"].block["dv"], rtol=0, atol=1e-9)
    y2 = y.copy()
    y2[0] += 1.0e4
    other = solve(coast, dict(spec), y_exec=y2)
    assert other["converged"] and abs(other["achieved"]["radius_at_closest_approach"] - R_P) < 500.0
    assert np.linalg.norm(np.array(other["dv"]) - np.array(same["dv"])) > 0.01  # m/s


def test_fixed_attitude_scan_over_attitudes(solved):
    """FIXATG's attitude grid (CONE, JRA, JDEC): 3 x 3 directions 1 deg apart centred on MFG's,
    each at MFG's size: the centre reaches MFG's arrival, and a 1 deg pointing error moves it
    (measured: declination +-1 deg, r_p +21.5 / -20.7 km and i -1.26 / +1.26 deg; right
    ascension +-1 deg, r_p -4.4 / +3.8 km and i +0.25 / -0.26 deg)."""
    b = solved["minimum-fuel"].block
    dv = np.array(b["dv"])
    size = float(np.linalg.norm(dv))
    ra, dec = math.degrees(math.atan2(dv[1], dv[0])), math.degrees(math.asin(dv[2] / size))
    text = TEXT.replace("  jet: false", f"  jet: false\n  fixed_attitude_count: 1\n  dv_step: {size!r} m/s\n"
                                        f"  right_ascension: {ra!r} deg\n  declination: {dec!r} deg\n"
                                        "  attitude_step: 1 deg\n  attitude_ra_steps: 3\n  attitude_dec_steps: 3")
    rows = run(loads_case(text, "m.yaml")).block["fixed_attitude_scan"][1::2]  # the rows at MFG's size
    assert len(rows) == 9
    offsets = [(round(math.degrees(r["right_ascension"]) - ra, 9), round(math.degrees(r["declination"]) - dec, 9))
               for r in rows]
    assert offsets == [(i, j) for i in (-1.0, 0.0, 1.0) for j in (-1.0, 0.0, 1.0)]
    centre = rows[4]
    assert abs(centre["radius_at_closest_approach"] - b["achieved"]["radius_at_closest_approach"]) < 1.0  # m
    assert abs(centre["inclination"] - b["achieved"]["inclination"]) < 1e-6  # rad
    up, down = rows[5], rows[3]  # declination +-1 deg
    assert 1.5e4 < up["radius_at_closest_approach"] - centre["radius_at_closest_approach"] < 3.0e4  # m
    assert 1.5e4 < centre["radius_at_closest_approach"] - down["radius_at_closest_approach"] < 3.0e4
    assert math.radians(1.0) < centre["inclination"] - up["inclination"] < math.radians(1.5)


@pytest.mark.parametrize("law", ["minimum-fuel", "fixed-time-of-arrival"])
def test_the_multiconic_first_pass_and_the_precise_restart(solved, law):
    """KMETHP = 6 (MDCORS l. 4781): the law targeted first on multiconic flights (30 min
    steps, workbench.multiconic), then the precise targeting restarted from that DV and its
    partials. The multiconic answer is within 0.01 m/s of the precise one (measured: 4.5e-4 m/s
    for MFG, 9.0e-4 m/s for FTA; the multiconic's Earth-Moon conics against DOP853 at rtol
    1e-11), the restarted answer meets the same tolerances as the precise-only one (1 km,
    10 s) and is within 0.01 m/s of it, with fewer precise flights (measured: 8 against 16 for
    MFG, 8 against 25 for FTA)."""
    precise = solved[law]
    res = run(loads_case(_text(law).replace("first_method: case", "first_method: multiconic\n"
                                            "  multiconic_step: 30 min"), "m.yaml"))
    assert res.status == "converged", res.message
    b, p = res.block, precise.block
    fp = b["first_pass"]
    assert fp["method"] == "multiconic" and fp["converged"] and fp["flights"] > 0
    assert abs(fp["dv_size"] - p["dv_size"]) < 0.01  # m/s
    assert np.linalg.norm(np.array(fp["dv"]) - np.array(p["dv"])) < 0.01  # m/s
    assert abs(b["achieved"]["radius_at_closest_approach"] - R_P) < 1.0e3  # m, TOL(1)
    if law == "fixed-time-of-arrival":
        assert abs(b["achieved"]["flight_time"] - T_F) < 10.0  # s, TOL(3)
    assert np.linalg.norm(np.array(b["dv"]) - np.array(p["dv"])) < 0.01  # m/s
    assert res.trajectories < precise.trajectories
    assert p["first_pass"] is None


def test_the_multiconic_first_pass_needs_the_target_as_an_n_body():
    text = TEXT.replace("first_method: case", "first_method: multiconic").replace(
        "    - use: n-body\n      bodies: [moon]\n", "    - use: n-body\n      bodies: [sun]\n")
    res = run(loads_case(text, "m.yaml"))
    assert res.status == "failed" and "first_method: multiconic needs the target 'moon'" in res.message
