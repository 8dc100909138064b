"""MAESTRO modes 1 and 2 as the ``approach`` mode plugin, through the case path
(cases/maestro/rae_b_approach.yaml): the flight to closest approach against the hyperbola the
case was built from, the circularizing retro (DELV = v_p - sqrt(mu / r_p) against the velocity
at periapsis leaves the 2838 km circle: e = 0, no trim), the three KAPOPT grids, RETDV's DELV,
and mode 1 (the finite burn integrated) against mode 2 (the impulse) for short burns."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from workbench import cli
from workbench.case import loads_case
from workbench.errors import CaseError
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "rae_b_approach.yaml"
TEXT = CASE.read_text()
MU = 4902780915138.736  # m^3/s^2, the case's point-mass Moon
R_P, V_INF, INC = 2.838e6, 620.0, math.radians(59.0)  # the hyperbola the case's state was built from
V_P = math.sqrt(V_INF**2 + 2.0 * MU / R_P)  # vis-viva at periapsis
SMALL = TEXT.replace("kfire: 4", "kfire: 2").replace("jra: 4", "jra: 2").replace("jdec: 4", "jdec: 2")


def _run(text):
    res = run(loads_case(text, "rae_b_approach.yaml"))
    assert res.status == "completed", res.message
    return res.block


@pytest.fixture(scope="module")
def impulsive():
    return _run(TEXT)


def test_the_section_is_validated():
    case = loads_case(TEXT, "rae_b_approach.yaml")
    assert case.mode == "approach" and case.sections["approach"]["spread"] == pytest.approx(math.radians(5.0))
    at = TEXT.splitlines().index("approach:") + 1
    with pytest.raises(CaseError) as exc:
        loads_case(TEXT.replace("burn: impulsive", "burn: precise"), "a.yaml")
    assert str(exc.value).startswith(f"a.yaml:{at + 1}: approach.burn: ") and "impulsive, finite" in str(exc.value)
    with pytest.raises(CaseError) as exc:
        loads_case(TEXT.replace("kapopt: 1", "kapopt: 4"), "a.yaml")
    assert str(exc.value).startswith(f"a.yaml:{at + 2}: approach.kapopt: ")
    with pytest.raises(CaseError) as exc:
        loads_case(TEXT.replace("kapopt: 1", "kapopt: 3\n  tfire1: 100 s\n  tfire2: -100 s"), "a.yaml")
    assert str(exc.value) == (f"a.yaml:{at + 4}: approach.tfire2: expected a firing time after tfire1 (100 s), "
                              "got -100 s")


def test_the_flight_reaches_the_closest_approach_of_the_built_hyperbola(impulsive):
    conic = impulsive["approach_conic"]
    assert abs(conic["periapsis"] - R_P) < 1.0  # m
    assert abs(conic["v_infinity"] - V_INF) < 1e-4  # m/s
    assert abs(conic["inclination"] - INC) < 1e-9  # rad
    # |B| = |a| sqrt(e^2 - 1) = r_p sqrt(1 + 2 mu / (r_p v_inf^2)) (the asymptote's miss distance)
    assert abs(conic["b_mag"] - R_P * math.sqrt(1.0 + 2.0 * MU / (R_P * V_INF**2))) < 2.0  # m
    assert abs(conic["time_to_closest_approach"]) < 1e-3  # s: the flight stopped there


def test_retdv_and_the_grid_shapes(impulsive):
    """RETDV (l. 7050-7082): 71.1 kg at 282.5 s from 331.4 kg (the inventory's 669.02 m/s)."""
    assert abs(impulsive["delv"] - 9.80665 * 282.5 * math.log(331.4 / (331.4 - 71.1))) < 1e-9
    assert abs(impulsive["delv"] - 669.02) < 0.01  # m/s
    assert np.array(impulsive["min_eccentricity"]).shape == (5, 5) and impulsive["trials"] == 125
    times = impulsive["firing_times"]
    assert times[2] == 0.0 and abs(times[0] + times[4]) < 1e-9  # symmetric about closest approach


def test_the_circularizing_retro_is_found_at_the_centre():
    delv = V_P - math.sqrt(MU / R_P)  # 645.09 m/s
    b = _run(TEXT.replace("  retro_fuel: 71.1 kg", f"  delv: {delv!r} m/s\n  retro_fuel: 71.1 kg"))
    best = b["best"]
    assert best["time"] == 0.0 and best["orbit"]["e"] < 1e-6
    assert abs(best["orbit"]["periapsis"] - R_P) < 5.0  # m
    assert best["trim_dv"] < 0.02 and best["trim_fuel"] < 0.002  # m/s, kg
    assert b["min_eccentricity"][2][2] == best["orbit"]["e"]
    # the anti-velocity at closest approach: (RA, Dec) of -v_p (cos i y + sin i z)
    assert abs(best["ra"] - math.atan2(-math.cos(INC), 0.0)) < 1e-9 and abs(best["dec"] + INC) < 1e-9


def test_kapopt_2_and_3_grids():
    two = _run(SMALL.replace("kapopt: 1", "kapopt: 2\n  ra0: 10 deg\n  dec0: -20 deg\n  delra: 2 deg\n  deldec: 3 deg"))
    assert np.allclose(np.degrees(two["right_ascensions"]), [10.0, 12.0]) and np.allclose(
        np.degrees(two["declinations"]), [-20.0, -17.0])
    edge = math.acos(-1.0 / two["approach_conic"]["e"])  # the asymptotes
    assert np.allclose(two["firing_true_anomalies"], [-edge / 2, 0.0, edge / 2])
    three = _run(SMALL.replace("kapopt: 1", "kapopt: 3\n  tfire1: -900 s\n  tfire2: 300 s"))
    t = three["firing_times"]
    assert abs(t[0] + 900.0) < 1e-6 and abs(t[-1] - 300.0) < 1e-6  # s, Kepler's equation both ways


def test_mode_1_agrees_with_mode_2_for_short_burns(tmp_path):
    """The finite burn centred on the firing point tends to the impulse as the burn shortens
    (measured on this grid: eccentricities within 2.7e-5 at RBURN's 20 s, 2.4e-6 at 2 s;
    trim fuel within 1.8 g and 0.16 g)."""
    imp = _run(SMALL)
    gaps = {}
    for burn in (20.0, 2.0):
        path = tmp_path / f"finite_{burn:g}.yaml"
        path.write_text(SMALL.replace("burn: impulsive", "burn: finite").replace("burn_time: 20 s",
                                                                                 f"burn_time: {burn:g} s"))
        out = tmp_path / f"finite_{burn:g}.json"
        assert cli.main(["run", str(path), "--json", str(out), "--quiet"]) == 0
        fin = json.loads(out.read_text())["approach"]
        assert fin["mode"] == 1 and fin["burn_time"] == burn
        de = np.max(np.abs(np.array(fin["min_eccentricity"]) - np.array(imp["min_eccentricity"])))
        dm = np.max(np.abs(np.array(fin["trim_fuel"]) - np.array(imp["trim_fuel"])))
        gaps[burn] = de
        assert de < 5e-5 * burn / 20.0 and dm < 4e-3 * burn / 20.0  # eccentricity; kg
    assert gaps[2.0] < gaps[20.0] / 5.0  # the gap falls with the burn's length


def test_sun_angle_and_shadows_of_the_best_trial(impulsive):
    """POST's lighting of the retro (the case's DE421 Sun, 1973-06-13): the best trial's spin
    axis (anti-parallel to its retro thrust) to the Sun against pyerfa's Sun (epv00) and Moon
    (moon98) within 1e-4 rad; the umbra and penumbra times per revolution of its post-retro
    orbit (SHORB2's quartic) against a brute-force count over 40 000 instants of a period
    (astro.kepler, each point classed by workbench.shadow.region), within two instants (0.65 s).
    Measured: 35.85 deg, umbra 22.69 min and penumbra 24.07 min of the 3.603 h orbit."""
    import erfa

    from workbench.astro import kepler
    from workbench.retro import attitude
    from workbench.shadow import PENUMBRA, UMBRA, region

    b = impulsive["best"]
    case = loads_case(TEXT, "rae_b_approach.yaml")
    t_ca = float(case.inputs["epoch"]) + 10 * 3600.0 + impulsive["approach_conic"]["time_to_closest_approach"]
    pvh, _ = erfa.epv00(2451545.0, t_ca / 86400.0)
    moon = np.asarray(erfa.moon98(2451545.0, t_ca / 86400.0)[0])
    sun = (-np.asarray(pvh[0]) - moon) * 149597870700.0  # the Sun from the Moon, m
    r, v = np.array(b["state_after_retro"][:3]), np.array(b["state_after_retro"][3:])
    u = sun - r
    axis = -attitude(b["ra"], b["dec"])
    assert abs(b["sun_angle"] - math.atan2(np.linalg.norm(np.cross(axis, u)), axis @ u)) < 1e-4
    sh = b["shadow"]
    n = 40000
    period = sh["period"]
    rs, _ = kepler(MU, r, v, np.arange(n) * (period / n))
    kinds = [region(x, sun, 1.7374e6) for x in rs]
    umbra = sum(k == UMBRA for k in kinds) * period / n
    penumbra = sum(k in (UMBRA, PENUMBRA) for k in kinds) * period / n
    assert abs(sh["umbra"]["duration"] - umbra) < 2 * period / n
    assert abs(sh["penumbra"]["duration"] - penumbra) < 2 * period / n
    assert sh["umbra"]["duration"] > 600.0  # s: this orbit is eclipsed
    grid = impulsive["umbra_duration"]
    assert len(grid) == len(impulsive["right_ascensions"]) and all(x is not None for row in grid for x in row)


def test_inclinations_about_the_lunar_true_equator(impulsive):
    """``equator: body``: the approach conic's and the post-retro orbits' inclinations about
    the Moon's true equator of date (M50LEQ in the ICRF): the conic's is the angle of its
    angular momentum to that pole, which is within 0.03 deg of the IAU WGCCRE 2009 lunar pole
    (the test's own formula). The hyperbola built at 59 deg to the ICRF equator is at 35.83 deg
    to the lunar one, so the trim to the 59 deg circle grows: measured 494.41 m/s for the best
    trial against 23.06 m/s about the ICRF's z."""
    from test_midcourse_post import _moon_pole_iau

    block = _run(TEXT.replace("equator: frame", "equator: body"))
    case = loads_case(TEXT, "rae_b_approach.yaml")
    t_ca = float(case.inputs["epoch"]) + 10 * 3600.0 + block["approach_conic"]["time_to_closest_approach"]
    k = np.array(block["pole"])
    assert math.degrees(math.acos(k @ _moon_pole_iau(t_ca))) < 0.03
    c = block["approach_conic"]
    h = np.cross(c["closest_approach_position"], c["closest_approach_velocity"])
    assert abs(c["inclination"] - math.acos(h @ k / np.linalg.norm(h))) < 1e-12
    assert abs(impulsive["approach_conic"]["inclination"] - INC) < 1e-6  # about z, as built
    assert abs(c["inclination"] - INC) > math.radians(10.0)
    assert block["best"]["trim_dv"] > 10.0 * impulsive["best"]["trim_dv"]


def test_mode_1_on_the_engine_equals_scipy():
    """Mode 1's retro flown by the engine (``integrator: engine``, the default: the case's forces,
    the thrust held inertially fixed by ``steering: inertial``) against scipy's DOP853 about
    the point-mass Moon (``integrator: scipy``, an independent integration of the same burn):
    the post-retro eccentricities within 1e-9 and the burnout states within 1e-4 m and 1e-6
    m/s (measured 1.5e-11, 5.4e-7 m and 7.4e-9 m/s) on the 27-trial grid at RBURN 20 s."""
    text = SMALL.replace("burn: impulsive", "burn: finite")
    engine = _run(text.replace("burn_time: 20 s", "burn_time: 20 s\n  integrator: engine"))
    scipy = _run(text.replace("burn_time: 20 s", "burn_time: 20 s\n  integrator: scipy"))
    de = np.max(np.abs(np.array(engine["min_eccentricity"]) - np.array(scipy["min_eccentricity"])))
    assert de < 1e-9
    a, b = np.array(engine["best"]["state_after_retro"]), np.array(scipy["best"]["state_after_retro"])
    assert np.max(np.abs(a[:3] - b[:3])) < 1e-4 and np.max(np.abs(a[3:] - b[3:])) < 1e-6


def test_the_stations_that_see_the_firing_points(impulsive):
    """POST's station elevations at the retro (KEL): the spacecraft on the approach conic is
    within 2 hours' flight (at most ~3e7 m, less than 0.1 of the Earth-Moon distance) of the Moon's
    centre, so each of Table I's stations whose elevation of the Moon's centre is above 6 deg
    (arctan of 3e7 / 3.6e8 m, plus margin) sees it and each below -6 deg does not; the
    best trial's views are those of its own firing point."""
    from workbench import tracking
    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry

    case = loads_case(TEXT, "rae_b_approach.yaml")
    model = FlightModel(case, default_registry())
    t_ca = float(case.inputs["epoch"]) + 10 * 3600.0 + impulsive["approach_conic"]["time_to_closest_approach"]
    seen = impulsive["stations_seeing_firing_points"]
    assert len(seen) == len(impulsive["firing_times"])
    for names, t in zip(seen, impulsive["firing_times"]):
        moon = model.body_state("moon", "earth", t_ca + t)
        for w in tracking.views(t_ca + t, moon[:3], moon[3:], model.ephemeris, center="earth"):
            if w["elevation"] > math.radians(6.0):
                assert w["name"] in names
            elif w["elevation"] < math.radians(-6.0):
                assert w["name"] not in names
    best = impulsive["best"]["stations_at_firing"]
    k = int(np.argmin([abs(t - impulsive["best"]["time"]) for t in impulsive["firing_times"]]))
    assert [w["name"] for w in best if w["visible"]] == seen[k]
