"""workbench.tracking (VISIB, DOPLER, VIEW, SUNMIN) against independent computations:
ERFA's IAU 2006/2000A celestial-to-terrestrial matrix and its hour-angle-to-alt-az
transformation (pyerfa), finite differences of the range, ray-sphere intersection,
numerical integration of the lit disk, the textbook phase law and brute-force sampling of
the reorientation arc."""

from __future__ import annotations

import math

import erfa
import numpy as np
import pytest
from scipy.optimize import brentq

from workbench import tracking as T
from workbench.astro import Elements, kepler, state_from_elements
from workbench.frames import et_minus_ut, mjd_from_tdb_seconds
from workbench.sun_angles import sun_min

MU_EARTH = 3.986004418e14  # m^3/s^2 (any value: the orbit only has to be the same for both sides)
T0 = -838158420.0  # 1973-06-10T14:13:00 TDB, s past J2000 (the RAE-B cases' epoch)


def erfa_look(t, r_icrf, st):
    """(elevation, azimuth) of the geocentric ICRF position ``r_icrf`` from the station, by
    ERFA alone: c2t06a (IAU 2006/2000A, no polar motion) at UT = TDB - (ET - UT) and TT ~ TDB,
    the site by s2p, the topocentric direction by c2s, and hd2ae with the geocentric
    latitude (the station's up is its geocentric radius)."""
    mjd = mjd_from_tdb_seconds(t)
    ut = mjd - et_minus_ut(mjd) / 86400.0
    c2t = erfa.c2t06a(2400000.0, mjd, 2400000.0, ut, 0.0, 0.0)
    s = c2t @ np.asarray(r_icrf, float) - erfa.s2p(st.longitude, st.latitude, st.radius)
    lon, dec = erfa.c2s(s)
    az, el = erfa.hd2ae(st.longitude - lon, dec, st.latitude)
    return float(el), float(az)


def heo():
    """A 7000 x 60 000 km orbit at 28.5 deg (the ICRF equator), two-body."""
    rp, ra = 7.0e6, 6.0e7
    e = (ra - rp) / (ra + rp)
    return state_from_elements(MU_EARTH, Elements(rp * (1 + e), e, math.radians(28.5), 1.0, 2.0, 0.3))


def test_look_angles_agree_with_erfa():
    """MAESTRO's 1950 precession, nutation and hour angle against IAU 2006/2000A: 0.76" here."""
    r0, v0 = heo()
    rng = np.random.default_rng(1)
    worst_el = worst_az = 0.0
    for k in range(200):
        t = T0 + rng.uniform(0.0, 2 * 86400.0)
        r = kepler(MU_EARTH, r0, v0, t - T0)[0]
        st = T.MANUAL_STATIONS[k % 8]
        view = T.station_view(t, r, None, [st])[0]
        el, az = erfa_look(t, r, st)
        worst_el = max(worst_el, abs(view.elevation - el))
        worst_az = max(worst_az, abs(math.remainder(view.azimuth - az, 2 * math.pi)) * math.cos(el))
    assert worst_el < 5e-6 and worst_az < 5e-6  # rad, 1": the two precession-nutation models differ by ~1"


def test_visibility_windows_agree_with_erfa_within_one_second():
    """Rise and set times on the same orbit and the same time scales, found from ERFA's
    elevations by Brent's method: the largest difference is 0.35 s (Santiago, a slow set)."""
    r0, v0 = heo()

    def pos(t):
        return kepler(MU_EARTH, r0, v0, t - T0)[0]

    times = T0 + np.arange(0.0, 2 * 86400.0 + 1.0, 60.0)
    sky = T.Sky(times, pos)
    edges = 0
    for st in T.MANUAL_STATIONS:
        mine = [x for w in T.station_windows(sky, st) for x in (w.start, w.end) if x not in (times[0], times[-1])]
        el = np.array([erfa_look(t, pos(t), st)[0] for t in times])
        ref = [brentq(lambda t: erfa_look(t, pos(t), st)[0], times[k - 1], times[k], xtol=1e-4)
               for k in range(1, len(times)) if (el[k - 1] > 0) != (el[k] > 0)]
        assert len(mine) == len(ref)
        assert np.max(np.abs(np.subtract(mine, ref))) < 1.0
        edges += len(ref)
    assert edges >= 20


def test_range_rate_is_the_derivative_of_the_range():
    """DOPLER's RDOT (Earth-fixed axes, the station moved by the hour angle's rate only)
    against a fourth-order central difference (h = 10 s) of the range computed with the full
    time-dependent rotation: within 2e-4 m/s (measured 7.6e-5: the pole's precession and
    nutation, which DOBS leaves out, move a station by ~5e-5 m/s)."""
    r0, v0 = heo()
    rng = np.random.default_rng(2)
    h, worst = 10.0, 0.0
    for _ in range(30):
        t = T0 + rng.uniform(0.0, 2 * 86400.0)
        r, v = kepler(MU_EARTH, r0, v0, t - T0)
        for st, view in zip(T.MANUAL_STATIONS, T.station_view(t, r, v)):
            def rng_(tt, st=st):
                return np.linalg.norm(T.to_earth_fixed(tt) @ kepler(MU_EARTH, r0, v0, tt - T0)[0]
                                      - T.station_position(st))
            fd = (-rng_(t + 2 * h) + 8 * rng_(t + h) - 8 * rng_(t - h) + rng_(t - 2 * h)) / (12 * h)
            worst = max(worst, abs(fd - view.range_rate))
    assert worst < 2e-4


def test_doppler_shift_is_the_first_order_one_way_shift():
    """-f RDOT / c equals the relativistic radial shift f (sqrt((1 - b) / (1 + b)) - 1) to
    within f b^2 (b = RDOT / c), both carriers of Table I."""
    for f in T.CARRIERS:
        for rdot in (-11e3, -1.0, 0.0, 250.0, 3.0e3):
            b = rdot / T.C_LIGHT
            exact = f * math.expm1(0.5 * (math.log1p(-b) - math.log1p(b)))  # without cancellation
            assert abs(T.doppler_shift(rdot, f) - exact) <= f * b * b + 1e-12


def test_station_frame_and_bins():
    for st in T.MANUAL_STATIONS:
        m = T.station_rotation(st)
        assert np.allclose(m @ m.T, np.eye(3), atol=1e-15)
        assert np.allclose(m[2] * st.radius, T.station_position(st), atol=1e-6)  # z up along XOBS
        assert np.cross(m[0], m[1]) @ m[2] == pytest.approx(1.0)  # north, west, up: right-handed
    # VISIB's KEL (l. 9224-9228): 0 below the horizon, 1 for 0-10 deg, 2 for 10-20 deg, ...
    assert [T.elevation_bin(math.radians(e)) for e in (-5.0, 0.0, 5.0, 10.0, 19.9, 89.9)] == [0, 0, 1, 2, 2, 9]


def test_lunar_occultation_edges_match_ray_sphere_intersection():
    """A spacecraft in a 2838 km circular polar orbit of the DE421 Moon: the windows' Moon
    edges are where the line of sight's ray-sphere discriminant changes sign (the segment
    test's edges within 2 ms), and VISIB's printed test R.S >= s sqrt(r^2 - r_m^2) agrees
    1 s on either side."""
    from workbench.registry import default_registry

    eph = default_registry().get("ephemerides", "jpl-de")(frame="icrf")
    mu_moon = 4.902800066e12
    r0, v0 = state_from_elements(mu_moon, Elements(2.838e6, 0.0, math.radians(90.0), 0.4, 0.0, 0.0))

    def moon(t):
        return eph.state("moon", "earth", np.array([t - 1.0, t, t + 1.0]))[1]

    def pos(t):
        return moon(t)[:3] + kepler(mu_moon, r0, v0, t - T0)[0]

    times = T0 + np.arange(0.0, 86400.0, 60.0)
    sky = T.Sky(times, pos, occulting=lambda t: [("moon", moon(t)[:3], T.R_MOON)])

    def hidden(t, st, maestro=False):
        r, (rb,) = sky.at(t)
        s = r - T.station_position(st)
        R = r - rb
        if maestro:  # VISIB (l. 9237)
            return R @ s >= np.linalg.norm(s) * math.sqrt(R @ R - T.R_MOON ** 2)
        d = s / np.linalg.norm(s)  # the ray from the spacecraft back to the station: |R - x d| = r_m
        b = R @ d
        return b * b - (R @ R - T.R_MOON ** 2) >= 0.0 and b > 0.0

    edges = 0
    for st in T.MANUAL_STATIONS:
        for w in T.station_windows(sky, st):
            for t, cause, inside in ((w.start, w.start_cause, -1.0), (w.end, w.end_cause, 1.0)):
                if cause != "moon":
                    continue
                edges += 1
                for maestro in (False, True):
                    assert not hidden(t - inside * 1.0, st, maestro)  # visible inside the window
                    assert hidden(t + inside * 1.0, st, maestro)  # hidden just outside
                lo, hi = sorted((t - inside * 0.002, t + inside * 0.002))
                assert hidden(hi if inside > 0 else lo, st) and not hidden(lo if inside > 0 else hi, st)
        occ = T.occultations(sky, st, "moon")
        assert all(hidden(0.5 * (w.start + w.end), st) for w in occ)
    assert edges >= 10


def test_views_of_a_state_about_the_moon():
    """views() for the modes: a state about the Moon (DE421) gives the views of the same state
    about the Earth, the elevations agree with ERFA to 1", and a station is not visible
    where the Moon hides the spacecraft."""
    from workbench.registry import default_registry

    eph = default_registry().get("ephemerides", "jpl-de")(frame="icrf")
    moon = T.earth_centred(eph, "moon", T0)
    behind = -moon[:3] / np.linalg.norm(moon[:3]) * -2.0e6  # 2000 km beyond the Moon's centre
    about_moon = T.views(T0, behind, np.array([0.0, 1500.0, 0.0]), eph, "moon")
    about_earth = T.views(T0, moon[:3] + behind, moon[3:] + [0.0, 1500.0, 0.0], eph)
    for a, b, st in zip(about_moon, about_earth, T.MANUAL_STATIONS):
        assert a["elevation"] == pytest.approx(b["elevation"], abs=1e-12)
        assert a["range_rate"] == pytest.approx(b["range_rate"], abs=1e-9)
        assert a["elevation"] == pytest.approx(erfa_look(T0, moon[:3] + behind, st)[0], abs=5e-6)
        up = a["elevation"] > 0.0
        assert a["occulted_by"] == ("moon" if up else "") or not up
        assert not a["visible"]
    assert any(a["elevation"] > 0.0 for a in about_moon)
    with pytest.raises(ValueError, match="needs the ephemeris"):
        T.views(T0, behind, None, None, "moon")


def test_occultation_margin_differs_from_visib_only_beyond_the_station():
    """A spacecraft 1e8 m beyond the Earth opposite the Moon: VISIB's cone test calls it
    hidden (the Moon is behind the station), the segment test does not."""
    st = T.Station("x", 0.0, 0.0)
    xobs = T.station_position(st)
    moon = np.array([-3.84e8, 0.0, 0.0])
    sc = np.array([1.0e8, 0.0, 0.0])
    s, R = sc - xobs, sc - moon
    assert R @ s >= np.linalg.norm(s) * math.sqrt(R @ R - T.R_MOON ** 2)  # VISIB: "occulted"
    assert T.occultation_margin(sc, xobs, moon, T.R_MOON) > 0.0
    behind = np.array([-4.0e8, 0.0, 0.0])  # beyond the Moon: hidden by both
    assert T.occultation_margin(behind, xobs, moon, T.R_MOON) < 0.0


def lit_numeric(x, y, radius, alpha, rows=1500):
    """The lit fraction of VIEW's disk by direct integration: rows in z across the disk of
    radius r_c, the lit length of each row from the sign changes of the lighting condition
    of the front surface point (bisected by Brent's method)."""
    r = np.linalg.norm(x)
    xh, sh = -x / r, -y / np.linalg.norm(y)
    zh = np.cross(xh, sh)
    zh = zh / np.linalg.norm(zh) if np.linalg.norm(zh) > 1e-14 else np.array([0.0, 0.0, 1.0])
    yh = np.cross(zh, xh)
    ct, st = sh @ xh, sh @ yh
    xs = radius * math.sin(alpha)
    rc = math.sqrt(radius ** 2 - (radius ** 2 / r) ** 2)
    total = 0.0
    for z in (np.arange(rows) + 0.5) / rows * 2 * rc - rc:
        w = math.sqrt(rc * rc - z * z)

        def f(yy):
            return math.sqrt(max(radius ** 2 - yy * yy - z * z, 0.0)) * ct + yy * st + xs

        ys = np.linspace(-w, w, 101)
        fv = [f(v) for v in ys]
        start = -w if fv[0] >= 0 else None
        for k in range(1, len(ys)):
            if (fv[k - 1] >= 0) != (fv[k] >= 0):
                c = brentq(f, ys[k - 1], ys[k], xtol=1e-9 * radius)
                if fv[k] >= 0:
                    start = c
                else:
                    total += c - start
                    start = None
        if start is not None:
            total += w - start
    return total * (2 * rc / rows) / (math.pi * rc * rc)


@pytest.mark.parametrize("distance,theta,alpha", [
    (4.0e8, 30.0, 0.0), (4.0e8, 120.0, 0.0), (1.0e7, 60.0, 0.0), (1.0e7, 150.0, 0.01), (8.0e6, 100.0, 0.3),
    (2.0e7, 10.0, 0.05), (3.0e7, 179.0, 0.3), (3.0e7, 170.0, 0.3)])
def test_view_against_direct_integration(distance, theta, alpha):
    """VIEW's closed form against integrating the same disk: within 2e-5 of the disk (the
    integration's own error is ~5e-6); the last two are the ring seen from behind the
    planet when the terminator's cone (alpha) is wider than the visible cap."""
    th = math.radians(theta)
    x = -distance * np.array([1.0, 0.0, 0.0])
    y = -1.5e11 * np.array([math.cos(th), math.sin(th), 0.0])
    assert T.lit_fraction(x, y, 6.378e6, alpha) == pytest.approx(lit_numeric(x, y, 6.378e6, alpha), abs=2e-5)


def test_view_phase_law_far_away():
    """A distant observer and a point Sun: the lit fraction of the disk is (1 + cos i) / 2
    (Meeus, Astronomical Algorithms, eq. 48.1; i the phase angle)."""
    for deg in (0.0, 1.0, 45.0, 90.0, 135.0, 179.0, 180.0):
        th = math.radians(deg)
        x = -1e16 * np.array([1.0, 0.0, 0.0])
        y = -1.5e11 * np.array([math.cos(th), math.sin(th), 0.0])
        assert T.lit_fraction(x, y, 1.7374e6, alpha=0.0) == pytest.approx((1 + math.cos(th)) / 2, abs=1e-9)


def test_sunmin_against_brute_force():
    """SUNMIN against the least angle over 20 001 points of the great-circle arc from X to
    Y, refined by a bounded scalar minimization between the neighbours of the least sample
    (angles by atan2, exact near 0): within 1e-9 rad."""
    from scipy.optimize import minimize_scalar

    rng = np.random.default_rng(3)
    inside = 0
    for _ in range(60):
        x, y, z = rng.normal(size=(3, 3))
        xh, yh, zh = x / np.linalg.norm(x), y / np.linalg.norm(y), z / np.linalg.norm(z)
        ang = math.acos(np.clip(xh @ yh, -1, 1))
        perp = yh - (yh @ xh) * xh
        perp /= np.linalg.norm(perp)

        def angle(lam):
            a = np.cos(lam)[..., None] * xh + np.sin(lam)[..., None] * perp
            return np.arctan2(np.linalg.norm(np.cross(a, zh), axis=-1), a @ zh)

        lam = np.linspace(0.0, ang, 20001)
        k = int(np.argmin(angle(lam)))
        lo, hi = lam[max(k - 1, 0)], lam[min(k + 1, len(lam) - 1)]
        brute = min(float(angle(lam[k])), minimize_scalar(lambda v: float(angle(np.array(v))), bounds=(lo, hi),
                                                          method="bounded", options={"xatol": 1e-13}).fun)
        got = sun_min(x, y, z)
        assert got == pytest.approx(brute, abs=1e-9)
        inside += 0 < k < len(lam) - 1
    assert inside >= 5  # both branches (the perpendicular foot inside the arc, and an end) are exercised


def test_earth_rate_across_midnight_and_the_ecliptic_frame():
    """The hour angle's rate is the same just before, at and after 0h UT (MAESTRO's series
    steps by 0.14" there), and equals 360.9856 deg per day to 1e-6; a state given in the
    J2000 ecliptic (DE421's Moon in both frames) is seen as in the ICRF to 1e-6 m."""
    from workbench.registry import default_registry

    midnight = (41844.5 + et_minus_ut(41844.5) / 86400.0 - 51545.0) * 86400.0  # 1973-06-12 0h UT
    rates = [T.earth_rate(midnight + dt) for dt in (-15.0, -5.0, 0.0, 5.0, 15.0)]
    assert max(rates) - min(rates) < 1e-14  # rad/s
    assert rates[0] == pytest.approx(math.radians(360.98564734) / 86400.0, rel=1e-6)
    reg = default_registry()
    icrf, ecl = (reg.get("ephemerides", "jpl-de")(frame=f).state("moon", "earth", T0 + 1.0) for f in ("icrf", "ecliptic"))
    assert np.allclose(T.to_earth_fixed(T0, "ecliptic") @ ecl[:3], T.to_earth_fixed(T0) @ icrf[:3], atol=1e-6)
    with pytest.raises(ValueError, match="takes states in icrf, ecliptic"):
        T.to_earth_fixed(T0, "of-date")
