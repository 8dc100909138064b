"""The ephemeris plugins: jpl-de's compiled Chebyshev evaluation against a second read of
DE421, NBODY's mean elements (nbody-table1) against DE421 over 1950-2050, the frames
against pyerfa."""

import erfa
import numpy as np
import pytest

from workbench import epochs
from workbench.kernels import ephemeris as K
from workbench.registry import default_registry

REG = default_registry()
T1950, T2050 = epochs.parse("1950-01-01"), epochs.parse("2050-01-01")
LEGACY = {"mercury": "mercury", "venus": "venus", "earth-moon": "earthmoon", "mars": "mars", "jupiter": "jupiter",
          "saturn": "saturn", "uranus": "uranus", "neptune": "neptune", "pluto": "pluto", "sun": "sun"}


def _ephem(name, **options):
    return REG.get("ephemerides", name)(**options)


def test_jpl_de_against_the_de421_tables_of_jplephem_legacy_reader():
    """The jpl-de plugin (SPK file of skyfield-data, segments packed into p, compiled series)
    against jplephem.ephem reading the de421 package's numpy tables: 1 m, 1 mm/s."""
    de421 = pytest.importorskip("de421")
    from jplephem import Ephemeris

    legacy = Ephemeris(de421)
    jpl = _ephem("jpl-de", frame="icrf")
    rng = np.random.default_rng(13)
    times = np.sort(rng.uniform(T1950, T2050, 60))
    days = times / 86400.0  # the second part of a two-part JD keeps the time to microseconds
    for body, name in LEGACY.items():
        if body == "sun":
            continue
        ref = np.array([legacy.position(name, 2451545.0, d) - legacy.position("sun", 2451545.0, d)
                        for d in days])[:, :, 0] * 1000.0
        got = jpl.state(body, "sun", times)
        assert np.max(np.linalg.norm(got[:, :3] - ref, axis=1)) < 1.0, body  # m
        # velocity: the legacy reader's compute() (one-part JD, km/day) at whole days
        jd = 2451545.0 + np.round(days)
        vref = np.array([legacy.compute(name, d)[3:] - legacy.compute("sun", d)[3:] for d in jd])[:, :, 0]
        got = jpl.state(body, "sun", (jd - 2451545.0) * 86400.0)[:, 3:]
        assert np.max(np.linalg.norm(got - vref * 1000.0 / 86400.0, axis=1)) < 1e-6, body  # m/s
    # the Moon about the Earth: the legacy 'moon' table is geocentric
    ref = np.array([legacy.position("moon", 2451545.0, d)[:, 0] for d in days]) * 1000.0
    got = jpl.state("moon", "earth", times)[:, :3]
    assert np.max(np.linalg.norm(got - ref, axis=1)) < 1.0


# the largest heliocentric position difference of nbody-table1 (Meeus's mean elements of date,
# turned to the J2000 ecliptic) from DE421, 1950-2050, sampled every 18 days, as measured with
# this test (m; rounded up to 2 figures): what NBODY's kind of ephemeris is worth
MAX_DIFFERENCE = {"mercury": 6.3e6, "venus": 1.6e7, "earth-moon": 2.2e7, "mars": 1.6e8, "jupiter": 3.0e9,
                  "saturn": 1.4e10, "uranus": 5.2e10, "neptune": 5.2e10, "pluto": 1.4e9}


def test_nbody_table1_against_de421_1950_to_2050():
    table = _ephem("nbody-table1", frame="ecliptic")
    jpl = _ephem("jpl-de", frame="ecliptic")
    times = np.linspace(T1950, T2050, 2030)
    measured = {}
    for body, limit in MAX_DIFFERENCE.items():
        d = np.linalg.norm(table.state(body, "sun", times)[:, :3] - jpl.state(body, "sun", times)[:, :3], axis=1)
        measured[body] = d.max()
        assert d.max() < limit, (body, d.max())
    # the mean elements are no worse than a tenth of a per cent of the distance for the inner planets
    assert measured["earth-moon"] < 1e-3 * 1.496e11


def test_frames_against_erfa():
    """Ecliptic precession (Lieske) against erfa's IAU 2006 ecliptic matrices: 0.2 arcsec at
    1950 and 2050; the ICRF-to-ecliptic rotation to the 0.03 arcsec frame bias."""
    v = np.array([0.3, 0.8, 0.5]) / np.linalg.norm([0.3, 0.8, 0.5])
    for t in (T1950, T2050):
        jd = 2451545.0 + t / 86400.0
        M = erfa.ecm06(jd, 0.0) @ erfa.ecm06(2451545.0, 0.0).T  # J2000 ecliptic -> ecliptic of date
        x = np.array(K._convert(v[0], v[1], v[2], t, K.FRAME_ECLIPTIC, K.FRAME_OF_DATE))
        assert np.linalg.norm(x - M @ v) * 206264.8 < 0.2
        back = np.array(K._convert(x[0], x[1], x[2], t, K.FRAME_OF_DATE, K.FRAME_ECLIPTIC))
        assert np.linalg.norm(back - v) < 1e-15
        y = np.array(K._convert(v[0], v[1], v[2], t, K.FRAME_ICRF, K.FRAME_ECLIPTIC))
        assert np.linalg.norm(y - erfa.ecm06(2451545.0, 0.0) @ v) * 206264.8 < 0.03
    # the same body in two frames: one rotation apart
    icrf = _ephem("jpl-de", frame="icrf").state("mars", "earth", 4.0e8)
    ecl = _ephem("jpl-de", frame="ecliptic").state("mars", "earth", 4.0e8)
    assert np.linalg.norm(icrf[:3]) == pytest.approx(np.linalg.norm(ecl[:3]), rel=1e-14)


def test_states_between_any_two_bodies():
    jpl = _ephem("jpl-de")
    t = epochs.parse("2031-06-01")
    em = jpl.state("earth", "mars", t)
    me = jpl.state("mars", "earth", t)
    assert np.allclose(em, -me, rtol=0, atol=1e-6)
    sun_e = jpl.state("sun", "earth", t)
    e_sun = jpl.state("earth", "sun", t)
    assert np.allclose(sun_e, -e_sun, atol=1e-6)
    # the velocity is the derivative of the position (central differences of 60 s)
    h = 60.0
    dv = (jpl.state("jupiter", "earth", t + h)[:3] - jpl.state("jupiter", "earth", t - h)[:3]) / (2 * h)
    assert np.allclose(dv, jpl.state("jupiter", "earth", t)[3:], atol=1e-4)
    table = _ephem("nbody-table1")
    dv = (table.state("mars", "sun", t + h)[:3] - table.state("mars", "sun", t - h)[:3]) / (2 * h)
    assert np.allclose(dv, table.state("mars", "sun", t)[3:], rtol=1e-4)  # m/s (the equinox precesses)


def test_a_time_a_rounding_error_before_a_record_boundary():
    """1973-06-11 12h TDB is the start of a 4-day DE421 Moon record; a time 1e-7 s before it
    (an epoch converted from a calendar date) once fell outside the packed window and got NaN.
    The state there equals the states either side within what the Moon moves in 2e-6 s."""
    jpl = _ephem("jpl-de")
    t = -838123200.0
    for body, center in (("moon", "earth"), ("earth", "sun"), ("sun", "earth")):
        before = jpl.state(body, center, t - 1e-7)
        assert np.all(np.isfinite(before))
        assert np.allclose(before[:3], jpl.state(body, center, t + 1e-6)[:3], rtol=0, atol=0.1)  # m


def test_bad_bodies_frames_and_times():
    from workbench.ephemerides import EphemerisError

    with pytest.raises(EphemerisError, match="bodies: sun, mercury"):
        _ephem("nbody-table1").state("moon", "earth", 0.0)
    with pytest.raises(EphemerisError, match="does not cover"):
        _ephem("jpl-de").state("mars", "sun", epochs.parse("2100-01-01"))
    with pytest.raises(EphemerisError, match="no kernel file"):
        _ephem("jpl-de", kernel="/nonexistent/de999.bsp").state("mars", "sun", 0.0)
