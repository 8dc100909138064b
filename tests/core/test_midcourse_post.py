"""POST's quantities of the midcourse mode (CR-132910 l. 6623-6645) and BELL's execution-error
statistics (l. 2193-2325) on the translunar case (cases/maestro/rae_b_midcourse.yaml), and the
inclinations about the Moon's true equator (``equator: body``, M50LEQ).

References independent of the workbench: the Sun from pyerfa's epv00 (the Earth's heliocentric
position, VSOP87-based) and the Moon's pole from the IAU WGCCRE 2009 rotation model (Archinal
et al. 2011, Table 2); BELL's linear dispersion against a Monte Carlo of the executed burns
flown by the mode's own flights."""

import math
from pathlib import Path

import erfa
import numpy as np
import pytest

from workbench.case import loads_case
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "rae_b_midcourse.yaml"
# the case scans four execution times; the tests but the scan's solve the first one
SCAN = "  scan_count: 4            # JMC: the correction at 12, 24, 36 and 48 h (KTF = 0), as a mission analysis\n"
CASE_TEXT = CASE.read_text()
TEXT = CASE_TEXT.replace(SCAN, "  scan_count: 1\n")
assert TEXT != CASE_TEXT
AU = 149597870700.0


def _jd(t_abs):
    """(jd1, jd2) TDB of TDB seconds past J2000."""
    return 2451545.0, t_abs / 86400.0


def _sun_from_earth(t_abs):
    pvh, _ = erfa.epv00(*_jd(t_abs))
    return -np.asarray(pvh[0]) * AU  # m, ICRF axes (the BCRS's)


def _angle(a, b):
    return math.atan2(np.linalg.norm(np.cross(a, b)), float(np.dot(a, b)))


def _moon_pole_iau(t_abs):
    """The IAU WGCCRE 2009 lunar pole (RA, Dec of date in ICRF), unit vector."""
    d = t_abs / 86400.0
    T = d / 36525.0
    E = [math.radians(c + r * d) for c, r in ((125.045, -0.0529921), (250.089, -0.1059842), (260.008, 13.0120009),
                                              (176.625, 13.3407154), (357.529, 0.9856003), (15.134, -0.1589763),
                                              (25.053, 12.9590088))]
    a0 = (269.9949 + 0.0031 * T - 3.8787 * math.sin(E[0]) - 0.1204 * math.sin(E[1]) + 0.0700 * math.sin(E[2])
          - 0.0172 * math.sin(E[3]) + 0.0072 * math.sin(E[4]) - 0.0052 * math.sin(E[5]) + 0.0043 * math.sin(E[6]))
    d0 = (66.5392 + 0.0130 * T + 1.5419 * math.cos(E[0]) + 0.0239 * math.cos(E[1]) - 0.0278 * math.cos(E[2])
          + 0.0068 * math.cos(E[3]) - 0.0029 * math.cos(E[4]) + 0.0009 * math.cos(E[5]) + 0.0008 * math.cos(E[6]))
    a0, d0 = math.radians(a0), math.radians(d0)
    return np.array([math.cos(d0) * math.cos(a0), math.cos(d0) * math.sin(a0), math.sin(d0)])


@pytest.fixture(scope="module")
def mfg():
    case = loads_case(TEXT.replace("  jet: false", "  jet: false\n  right_ascension: 40 deg\n  declination: -20 deg"
                                   "\n  second_time: 36 h"), "m.yaml")
    res = run(case)
    assert res.status == "converged", res.message
    return case, res


def test_sun_angles_at_the_midcourse_and_the_retro(mfg):
    """The spin axis (along DV at the midcourse; along the periapsis velocity at TARGET's retro,
    anti-parallel to its thrust) to the Sun, against pyerfa's Sun: within 2e-5 rad (the
    Sun's place from VSOP87 against DE421, about 1e-6 rad, and the Moon's from DE421)."""
    case, res = mfg
    b, p = res.block, res.block["post"]
    epoch = float(case.inputs["epoch"])
    r_mc = np.array(b["execution_state"][:3])
    sun_mc = _sun_from_earth(epoch + b["execution_time"]) - r_mc
    assert abs(p["sun"]["midcourse"] - _angle(b["dv"], sun_mc)) < 2e-5
    # the retro: at closest approach; the Moon from the case's ephemeris (DE421)
    t_ca = b["achieved"]["flight_time"]
    assert p["retro_ignition_time"] == t_ca
    from workbench.engine.flight import FlightModel
    moon = FlightModel(case).body_state("moon", "earth", epoch + t_ca)[:3]
    axis = np.array(p["retro_spin_axis"])
    sun_retro = _sun_from_earth(epoch + t_ca) - moon  # the spacecraft is 2838 km from the Moon: 2e-8 rad
    assert abs(p["sun"]["retro"] - _angle(axis, sun_retro)) < 2e-5
    # the turn from RAI/DECI to DV, its attitude fuel (AFUEL 0.1678 kg/rad) and SUNMIN's bound
    before = np.array([math.cos(math.radians(-20)) * math.cos(math.radians(40)),
                       math.cos(math.radians(-20)) * math.sin(math.radians(40)), math.sin(math.radians(-20))])
    assert abs(p["turn_to_midcourse"] - _angle(before, b["dv"])) < 1e-12
    assert abs(p["attitude_fuel"] - 0.1678 * p["turn_to_midcourse"]) < 1e-12
    assert p["sun"]["least_turning_to_midcourse"] <= min(p["sun"]["midcourse"], _angle(before, sun_mc)) + 1e-12
    ra, dec = p["retro_right_ascension"], p["retro_declination"]
    assert np.linalg.norm(axis - [math.cos(dec) * math.cos(ra), math.cos(dec) * math.sin(ra), math.sin(dec)]) < 1e-12


def test_bell_against_a_monte_carlo(mfg):
    """BELL's 1-sigma dispersions of r_p, i and t_f from SIGATM 0.7 deg and SIGDVM 2 % (with the
    0.1 m/s resolution) against 150 executed burns drawn by workbench.dispersions (MONTE's
    model) and flown by the mode's coast: within 25 % (the sample's own standard error is 6 %,
    the rest the nonlinearity over 0.6 m/s errors). At 95 % the values are PRX = 1.959964 sigma.
    Measured: r_p 101.4 km (sample 99.3), i 1.131 deg (1.087), t_f 84.4 s (75.2)."""
    from workbench import dispersions
    from wb_builtin.maestro.midcourse import Coast, measures

    case, res = mfg
    b = res.block
    st = b["post"]["statistics"]
    assert abs(st["prx"] - 1.959964) < 1e-6
    for k, s in st["sigma"].items():
        assert abs(st["at_level"][k] - st["prx"] * s) < 1e-9 * max(1.0, s)
    spec = dict(case.sections["midcourse"])
    coast = Coast(case, None, spec)
    y = np.concatenate([b["execution_state"], [b["mass"]]])
    rng = np.random.default_rng(11)
    burns = dispersions.execution_errors(np.array(b["dv"]), 0.02, math.radians(0.7), rng, n=150)
    got = []
    for dv in burns:
        rel, v, t = coast.arrive(y, dv)
        m = measures(spec, coast.mu_t, rel, v, t)
        got.append((m["radius_at_closest_approach"], m["inclination"], m["flight_time"]))
    sample = np.std(np.array(got), axis=0, ddof=1)
    for k, s in zip(("radius_at_closest_approach", "inclination", "flight_time"), sample):
        assert abs(st["sigma"][k] / s - 1.0) < 0.25, (k, st["sigma"][k], s)


def test_the_second_correction(mfg):
    """BELL's second midcourse at TMC2 = 36 h for MFG: EXV2 = PRX sqrt(tr(M C M^T)) with
    M = -pinv(dB/dDV2) dB/dDV1 over (B.T, B.R), checked here by flying the MFG correction at
    36 h for 40 sampled first burns (the mode's own solver on the errant coast): their 1-sigma
    size, scaled by PRX, agrees within 30 % (the expected size is an RMS; the sample's standard
    error is 11 %; measured 2.333 m/s against 2.180)."""
    from workbench import dispersions, guidance
    from wb_builtin.maestro.midcourse import Coast, measures

    case, res = mfg
    b = res.block
    sec = b["post"]["statistics"]["second"]
    assert sec["constraints"] == ["b_t", "b_r"] and sec["time"] == 36 * 3600.0
    left = b["mass"] * math.exp(-b["dv_size"] / (9.80665 * 226.0))
    assert abs(sec["expected_fuel"] - left * -math.expm1(-sec["expected_dv"] / (9.80665 * 226.0))) < 1e-9
    spec = dict(case.sections["midcourse"])
    coast = Coast(case, None, spec)
    y = np.concatenate([b["execution_state"], [b["mass"]]])
    target = np.array([b["achieved"]["b_t"], b["achieved"]["b_r"]])
    rng = np.random.default_rng(5)
    sizes = []
    for dv in dispersions.execution_errors(np.array(b["dv"]), 0.02, math.radians(0.7), rng, n=40):
        y1 = y.copy()
        y1[3:6] += dv
        y2 = coast.state_at(36 * 3600.0, y1, b["execution_time"])

        def psi(d2):
            m = measures(spec, coast.mu_t, *coast.arrive(y2, d2, 36 * 3600.0))
            return np.array([target[0] - m["b_t"], target[1] - m["b_r"], 0.0])
        out = guidance.target(psi, np.zeros(3), [100.0, 100.0], "minimum-fuel")
        assert out.converged
        sizes.append(np.linalg.norm(out.dv))
    rms = math.sqrt(np.mean(np.square(sizes)))
    assert abs(sec["expected_dv"] / (1.959964 * rms) - 1.0) < 0.30


def test_inclination_about_the_lunar_true_equator():
    """``equator: body``: the periapsis constraints about the Moon's true equator of date
    (M50LEQ, turned from EME1950 into the ICRF). The pole agrees with the IAU WGCCRE 2009
    lunar pole within 0.03 deg (measured 0.008 deg); MFG reaches r_p = 2838 km and i = 116.5 deg
    about it (measured 116.4905 deg, 33.459 m/s), which the test recomputes from the achieved
    state and the IAU pole (116.4914 deg); about the ICRF's z the same orbit is at 138.77 deg."""
    from wb_builtin.maestro.post import reference_pole

    text = TEXT.replace("equator: frame", "equator: body").replace("probability: 95", "probability: 0")
    case = loads_case(text, "m.yaml")
    res = run(case)
    assert res.status == "converged", res.message
    b = res.block
    t_ca = float(case.inputs["epoch"]) + b["achieved"]["flight_time"]
    k = reference_pole("body", "moon", "icrf", t_ca)
    iau = _moon_pole_iau(t_ca)
    assert math.degrees(_angle(k, iau)) < 0.03
    got = b["achieved"]
    assert abs(got["radius_at_closest_approach"] - 2.838e6) < 1000.0  # m
    assert abs(got["inclination"] - math.radians(116.5)) < 2e-4  # rad, within TOL's 1 km of B
    assert b["post"]["orbit"]["inclination"] == pytest.approx(got["inclination"], abs=1e-3)
    # recompute about the IAU pole from the answer flown again by the mode's coast
    from wb_builtin.maestro.midcourse import Coast
    coast = Coast(case, None, dict(case.sections["midcourse"]))
    rel, v, _ = coast.arrive(np.concatenate([b["execution_state"], [b["mass"]]]), np.array(b["dv"]))
    h = np.cross(rel, v)
    assert abs(math.acos(h @ iau / np.linalg.norm(h)) - got["inclination"]) < math.radians(0.03)
    icrf = math.acos(h[2] / np.linalg.norm(h))
    assert abs(icrf - got["inclination"]) > math.radians(10.0)


def test_station_views_at_the_midcourse_and_the_retro(mfg):
    """POST's station elevations (KEL, KELR): Table I's eight stations see the spacecraft at
    the retro (closest approach, 2838 km from the Moon's centre) within the angle that 2838 km
    subtends at the Moon's distance (0.46 deg) of where they see the Moon's centre; at the
    midcourse the views are of the state after the correction. The views themselves are
    checked against pyerfa's alt-az in tests/core/test_tracking.py."""
    from workbench import tracking

    case, res = mfg
    post = res.block["post"]
    retro, mid = post["stations_at_retro"], post["stations_at_midcourse"]
    assert [s["name"] for s in retro] == [s.name for s in tracking.MANUAL_STATIONS] and len(mid) == 8
    t_ca = post["retro_ignition_time"]
    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry

    model = FlightModel(case, default_registry())
    epoch = float(case.inputs["epoch"])
    moon = model.body_state("moon", "earth", epoch + t_ca)
    centre = tracking.views(epoch + t_ca, moon[:3], moon[3:], model.ephemeris, center="earth")
    for s, c in zip(retro, centre):
        assert abs(s["elevation"] - c["elevation"]) < math.radians(0.5)
        assert s["visible"] == (s["elevation"] > 0.0 and not s["occulted_by"])
    r_ca = res.block["achieved"]["radius_at_closest_approach"]
    for s, c in zip(retro, centre):
        assert abs(s["range"] - c["range"]) <= r_ca + 1.0  # m
