"""MAESTRO's analytic Sun and Moon (the ``maestro-sun-moon`` ephemeris; SOL and LUNA of
NASA CR-132910, l. 7816-7869 and 4188-4318).

Oracles: the mean elements of the Explanatory Supplement to the Ephemeris (1961, the
manual's ref. 1; Brown's Moon and Newcomb's Sun, 1900 Jan 0.5 based) evaluated at the
manual's epoch; pyerfa's IERS 2003 fundamental arguments (fal03, faom03, faf03, falp03)
for the rates; DE421 (the jpl-de plugin reading skyfield-data's kernel, itself checked
against the de421 package in test_ephemerides.py) for the positions."""

import math
from pathlib import Path

import erfa
import numpy as np
import pytest

from workbench import epochs
from workbench.kernels import ephemeris as K
from workbench.kernels import sun_moon as SM
from workbench.registry import default_registry

REG = default_registry()
DAY = 86400.0
T1965 = (SM.JD_1965 - SM.JD_J2000) * DAY  # 1965 Jan 0.5 ET, s past J2000
TIMES = np.linspace(epochs.parse("1960-01-01"), epochs.parse("2040-01-01"), 3001)


def _ephem(name, **options):
    return REG.get("ephemerides", name)(**options)


def _esaa_1900(jd):
    """The Supplement's mean elements (deg; d days and T centuries from 1900 Jan 0.5):
    Moon's mean longitude, perigee and node, Sun's mean longitude, perigee and mean anomaly."""
    d = jd - SM.JD_1900
    T = d / 36525.0
    return (270.434164 + 13.1763965268 * d - 0.001133 * T * T + 0.0000019 * T ** 3,
            334.329556 + 0.1114040803 * d - 0.010325 * T * T - 0.000012 * T ** 3,
            259.183275 - 0.0529539222 * d + 0.002078 * T * T + 0.0000022 * T ** 3,
            279.696678 + 0.9856473354 * d + 0.000303 * T * T,
            281.220844 + 0.0000470684 * d + 0.000453 * T * T + 0.000003 * T ** 3,
            358.475833 + 0.9856002670 * d - 0.000150 * T * T - 0.000003 * T ** 3)


def _wrap(x):
    return (x + math.pi) % (2.0 * math.pi) - math.pi


def test_printed_epoch_values_are_the_supplement_elements_of_1965_jan_0_5():
    """LUNA eq. (1) (l. 4232-4236) and eq. (6) (l. 4270): the printed constants lambda =
    4.3853720, gamma = 1.730894, Omega = 1.4312588, lambda_s = 4.8860536 rad are the
    Supplement's elements at JD 2438761.0 (1965 Jan 0.5) within 6.1e-5 rad (measured:
    5.6e-6, 6.0e-5, 3.6e-8, 9.4e-7 rad); the printed gamma_s = 4.9082294 rad is the
    Supplement's 1900 value (281.220844 deg, 2.5e-7 rad), its 1965 value is 4.9277362."""
    lam, gam, node, lam_s, gam_s, _ = (math.radians(x) for x in _esaa_1900(SM.JD_1965))
    printed = (4.3853720, 1.730894, 1.4312588, 4.8860536)
    measured = [abs(_wrap(a - b)) for a, b in zip((lam, gam, node, lam_s), printed)]
    assert max(measured) < 6.1e-5 and measured[0] < 6e-6 and measured[2] < 1e-7 and measured[3] < 1e-6
    assert abs(math.radians(281.220844) - 4.9082294) < 3e-7
    assert abs(_wrap(gam_s - SM.SUN_PERIGEE_1965)) < 1e-12
    # the kernel's clock: at 1965 Jan 0.5 the mean elements are the printed constants
    got = SM.moon_mean_elements(T1965, False)
    assert np.allclose(got[:4], printed, atol=1e-12, rtol=0)


def test_corrected_rates_against_the_supplement_and_erfa():
    """The corrected rates (rad per Julian century) against the Supplement's daily motions
    times 36525 and pyerfa's IERS 2003 arguments at 1965: l = lambda - gamma (fal03),
    Omega (faom03), F = lambda - Omega (faf03), the Sun's l' = lambda_s - gamma_s (falp03),
    within 0.01 rad/cy (measured: 0.0005, 0.00003, 0.0005, 0.03 ...); the printed rates miss
    l by 0.62 rad/cy (0.35 deg a year), Omega by 67.5 and l' by 622."""
    h = 1e-5  # cy: the arguments are reduced modulo 2 pi

    def d(f, T):
        return _wrap(f(T + h) - f(T - h)) / (2 * h)

    T = (SM.JD_1965 - SM.JD_J2000) / 36525.0
    c, p = 0, 1
    lam_r = [SM.MOON_LAMBDA[k][1] for k in (c, p)]
    gam_r = [SM.MOON_PERIGEE[k][1] for k in (c, p)]
    node_r = [SM.MOON_NODE[k][1] for k in (c, p)]
    sun_r = [SM.SUN_LAMBDA[k][1] - SM.SUN_PERIGEE[k][1] for k in (c, p)]
    # the Supplement: 13.1763965268, 0.1114040803, -0.0529539222, 0.9856473354 deg/day
    assert lam_r[c] == pytest.approx(math.radians(13.1763965268 * 36525), abs=1e-4)
    assert gam_r[c] == pytest.approx(math.radians(0.1114040803 * 36525), abs=1e-4)
    assert node_r[c] == pytest.approx(math.radians(-0.0529539222 * 36525), abs=1e-4)
    assert SM.SUN_LAMBDA[c][1] == pytest.approx(math.radians(0.9856473354 * 36525), abs=1e-5)
    checks = ((erfa.fal03, lam_r[c] - gam_r[c], lam_r[p] - gam_r[p], 0.01),
              (erfa.faom03, node_r[c], node_r[p], 0.01),
              (erfa.faf03, lam_r[c] - node_r[c], lam_r[p] - node_r[p], 0.01),
              (erfa.falp03, sun_r[c], sun_r[p], 0.05))
    for f, corrected, printed, tol in checks:
        ref = d(f, T)
        assert abs(corrected - ref) < tol, f.__name__
        assert abs(printed - ref) > 0.6, f.__name__


def test_sol_d_is_days_over_ten_thousand():
    """SOL eq. (1)-(2)'s D: with D = days / 10^4 the printed G and GAM equal the
    Supplement's (T^2 coefficients -1.50e-4 and 4.53e-4 deg) within 2e-5 deg from 1900 to
    2050; read as centuries (as printed) they would not (the D^2 terms 13.3 times too small)."""
    jd = np.linspace(SM.JD_1900, 2469807.5, 200)
    worst_g = worst_gam = 0.0
    for j in jd:
        d = j - SM.JD_1900
        D = d / 1e4
        g = 358.47584 + 0.985600267 * d - 1.12e-5 * D * D - 7e-8 * D ** 3
        gam = 281.22083 + 4.70684e-5 * d + 3.39e-5 * D * D + 7e-8 * D ** 3
        ref = _esaa_1900(j)
        worst_g = max(worst_g, abs(g - ref[5]))
        worst_gam = max(worst_gam, abs(gam - ref[4]))
    assert worst_g < 2e-5 and worst_gam < 2e-5


def _angle(a, b):
    c = np.sum(a * b, axis=1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


@pytest.mark.parametrize("moon, sun_deg, moon_deg, moon_km", [
    ("mean", 0.0093, 2.4, 7200.0),
    ("perturbed", 0.0093, 0.34, 10500.0),
])
def test_against_de421_1960_to_2040(moon, sun_deg, moon_deg, moon_km):
    """Geocentric directions and distances against DE421, 3001 dates 1960-2040, ICRF:
    the Sun within 0.0093 deg (measured 0.0092; the Earth about the Earth-Moon barycentre
    alone is 0.0018 deg) and 11 900 km (the mean ellipse has no planetary terms); the mean
    Moon within 2.4 deg (measured 2.37, rms 1.03: evection 1.27, variation 0.66, annual 0.19
    deg left out) and 7200 km; the perturbed Moon within 0.34 deg (measured 0.33, rms 0.089)
    and 10 500 km (measured 10 438: eq. (8) perturbs the longitude, not the radius, but for
    the variation's term in a). Velocities within 16 m/s (Sun) and 40 m/s (Moon)."""
    m = _ephem("maestro-sun-moon", moon=moon, frame="icrf")
    de = _ephem("jpl-de", frame="icrf")
    for body, deg, km, ms in (("sun", sun_deg, 11900.0, 16.0), ("moon", moon_deg, moon_km, 40.0)):
        a, b = m.state(body, "earth", TIMES), de.state(body, "earth", TIMES)
        assert _angle(a[:, :3], b[:, :3]).max() < deg, body
        dr = np.linalg.norm(a[:, :3], axis=1) - np.linalg.norm(b[:, :3], axis=1)
        assert np.abs(dr).max() < km * 1e3, body
        assert np.linalg.norm(a[:, 3:] - b[:, 3:], axis=1).max() < ms, body


def test_printed_rates_drift_away():
    """With the rates as printed the Moon is 31.7 deg off DE421 by 2040 (the lambda rate
    0.62 rad/cy short and the node advancing): the misprints are real. Within 30 days of
    the epoch it is within 1.2 deg (measured 0.99: the printed Sun rate, 2 pi per year
    instead of per century, puts eq. (8)'s solar terms at the wrong phase)."""
    m = _ephem("maestro-sun-moon", moon="perturbed", rates="printed", frame="icrf")
    de = _ephem("jpl-de", frame="icrf")
    ang = _angle(m.state("moon", "earth", TIMES)[:, :3], de.state("moon", "earth", TIMES)[:, :3])
    assert ang.max() > 20.0
    near = np.abs(TIMES - T1965) < 30 * DAY
    assert ang[near].max() < 1.2


def test_osculating_moon_is_de421_at_its_epoch():
    """JMN = 4: the conic through the DE421 Moon at osculating_epoch gives that state
    back (1e-3 m, 1e-6 m/s; measured 3e-7 m, 6e-13 m/s) and drifts from DE421 by less than
    0.9 deg within a week (measured 0.81 deg; 0.0073 deg within a day, 4.6 deg in 30 days)."""
    m = _ephem("maestro-sun-moon", moon="osculating", osculating_epoch="1973-06-15T00:00:00", frame="icrf")
    de = _ephem("jpl-de", frame="icrf")
    t0 = epochs.parse("1973-06-15T00:00:00")
    s, ref = m.state("moon", "earth", t0), de.state("moon", "earth", t0)
    assert np.linalg.norm(s[:3] - ref[:3]) < 1e-3 and np.linalg.norm(s[3:] - ref[3:]) < 1e-6
    week = t0 + np.linspace(-7, 7, 57) * DAY
    assert _angle(m.state("moon", "earth", week)[:, :3], de.state("moon", "earth", week)[:, :3]).max() < 0.9


def test_velocity_is_the_derivative_of_the_position():
    """The velocity (the kernel's fourth-order difference, steps of 1000 s) against the
    same formula over steps of 3000 s from the Python side (truncation below 1e-7 m/s):
    the Moon within 2e-6 m/s, the Sun within 5e-5 m/s (the times' rounding, 2.4e-7 s at
    40 years from J2000, is 2.4e-10 of 30 km/s over a step of 1000 s);
    and re-centring: the Moon about the Sun is the Moon about the Earth minus the Sun
    about the Earth (to rounding: 1 mm at 1.5e8 km)."""
    m = _ephem("maestro-sun-moon", moon="perturbed", frame="icrf")
    t = TIMES[::100]
    h = 3000.0
    for body in ("sun", "moon"):
        v = m.state(body, "earth", t)[:, 3:]
        x = [m.state(body, "earth", t + k * h)[:, :3] for k in (-2, -1, 1, 2)]
        fd = (x[0] - 8 * x[1] + 8 * x[2] - x[3]) / (12 * h)
        assert np.abs(v - fd).max() < (5e-5 if body == "sun" else 2e-6), body
    ms = m.state("moon", "sun", t)
    assert np.allclose(ms, m.state("moon", "earth", t) - m.state("sun", "earth", t), rtol=0, atol=1e-3)
    assert np.allclose(m.state("earth", "moon", t), -m.state("moon", "earth", t), rtol=0, atol=0)


def test_frames_and_bad_options():
    """Frames go through the kernels' one conversion (ICRF = J2000 ecliptic turned by the
    obliquity, as jpl-de); an unknown option value names the valid ones."""
    t = TIMES[::500]
    a = _ephem("maestro-sun-moon", frame="ecliptic").state("moon", "earth", t)
    b = _ephem("maestro-sun-moon", frame="icrf").state("moon", "earth", t)
    eps = K.OBLIQUITY_J2000
    rx = np.array([[1, 0, 0], [0, math.cos(eps), -math.sin(eps)], [0, math.sin(eps), math.cos(eps)]])
    assert np.allclose(b[:, :3], a[:, :3] @ rx.T, rtol=0, atol=1e-4)
    with pytest.raises(Exception, match="perturbed"):
        _ephem("maestro-sun-moon", moon="brown")
    with pytest.raises(Exception, match="no ephemeris of 'mars'"):
        _ephem("maestro-sun-moon").state("mars", "earth", 0.0)


CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "lunar_orbit_l1.yaml"


def test_a_case_selects_it_and_flies_about_the_moon():
    """The lunar case (Moon-centred: the n-body term re-centres the Earth and the Sun on the
    Moon) with ``ephemeris: {use: maestro-sun-moon}`` instead of jpl-de, 2 days: the orbit
    differs by 20 to 200 m (measured 84 m): the Earth's tidal acceleration turns with the
    ephemerides' 0.3 deg difference, a relative 6e-3 of it."""
    from workbench.api import fly
    from workbench.case import loads_case

    text = CASE.read_text().replace("365.25 d", "2 d")
    runs = {}
    for name in ("jpl-de", "maestro-sun-moon"):
        case = loads_case(text.replace("{use: jpl-de, frame: icrf}", f"{{use: {name}, frame: icrf}}"), CASE.name)
        tr = fly(case)
        runs[name] = np.asarray(tr.flight.y)[-1, :3]
    diff = np.linalg.norm(runs["jpl-de"] - runs["maestro-sun-moon"])
    print("lunar orbit, 2 days, jpl-de vs maestro-sun-moon:", diff)
    assert 20.0 < diff < 200.0


SOI_CASE = """
schema: 1
name: leaving the Earth's sphere of influence on the analytic ephemeris
epoch: 1973-06-15T00:00:00 TDB
model:
  dimensions: 3
  ephemeris: {use: maestro-sun-moon, frame: icrf}
  forces:
    - use: point-mass
      body: earth
    - use: n-body
      bodies: [sun, moon]
      origin_shifts: true
  integrator: {use: dop853, rtol: 1.0e-12, atol: 1.0e-6}
vehicle:
  stages:
    - duration: 5 d
      mass: 1000 kg
      steering: none
initial_state:
  position: [-3.26101797e7 m, -4.88758989e8 m, -1.00255808e8 m]
  velocity: [-706.8 m/s, -9703.1 m/s, -1551.6 m/s]
"""


def test_origin_shift_on_the_analytic_ephemeris():
    """Leaving the Earth's sphere of influence (9.25e8 m) the flight moves its origin to the
    Sun through the engine's origin shift: the heliocentric state after the shift is the
    geocentric one before it plus the maestro-sun-moon Earth about the Sun (1e-3 m, 1e-9
    m/s), and the shift is on the sphere (1 m)."""
    from workbench.case import loads_case
    from workbench.engine.flight import FlightModel

    case = loads_case(SOI_CASE, "soi.yaml")
    model = FlightModel(case)
    fl = model.fly(dict(case.inputs))
    assert fl.ok, fl.message
    assert [(a, b) for _, a, b in fl.shifts] == [("earth", "sun")]
    t = fl.shifts[0][0]
    i = np.flatnonzero(fl.t == t)
    before, after = fl.y[i[0], :6], fl.y[i[-1], :6]
    assert abs(np.linalg.norm(before[:3]) - 9.25e8) < 1.0
    earth = _ephem("maestro-sun-moon", frame="icrf").state("earth", "sun", case.inputs["epoch"] + t)
    assert np.linalg.norm(after[:3] - (before[:3] + earth[:3])) < 1e-3
    assert np.linalg.norm(after[3:] - (before[3:] + earth[3:])) < 1e-9
