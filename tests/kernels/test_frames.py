"""MAESTRO's time systems and frames (workbench.frames) against pyerfa's IAU 1976/1980
models, exact rotation products and the IAU/WGCCRE rotation models.

The measured differences are written next to each tolerance; they are the models'
(Newcomb's precession constants, Holdridge's abridged nutation series), not rounding.
"""

import math

import erfa
import numpy as np
import pytest

from workbench import frames as F
from workbench.kernels import frames as K
from workbench.kernels.frames import rot1, rot3

AS = F.ARCSEC
DATES = [2433282.5, 2436934.5, 2440000.0, 2441317.5, 2444000.0, 2447892.5, 2451545.0]  # 1950 .. 2000


def _angle(R):
    """The rotation angle of R (rad)."""
    return math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0)))


def test_mjd_and_calendar():
    """MJD = JD - 2400000 (l. 1445): 1950 Jan 1 0h is 33282.5 (l. 5343); JD 2440000.0 is
    1968 May 23 12h; calendar and MJD are inverse (erfa.cal2jd/jd2cal) to 1e-6 s."""
    assert F.mjd_from_calendar(1950, 1, 1) == 33282.5
    assert F.calendar(40000.0) == (1968, 5, 23, 12, 0, 0.0)
    for m in (33282.5, 40000.0, 41317.625, 51544.987654):
        y, mo, d, h, mi, s = F.calendar(m)
        assert abs(F.mjd_from_calendar(y, mo, d, h, mi, s) - m) * 86400 < 1e-6
    assert F.julian_date(F.mjd(2440000.25)) == 2440000.25
    assert F.mjd_from_tdb_seconds(0.0) == 51545.0


def test_et_minus_ut():
    """ETC = 38.66 + 0.0025921 (JD - 2440000) s (l. 816): 38.66 s at JD 2440000.0. It is
    TT - UTC of the 1968-1971 UTC (its drift of 0.002592 s/day): against erfa's TAI - UTC
    + 32.184 s it is within 1.3 ms on 1969-1971 Jan 1 (measured 1.26, 1.22, 1.19 ms); the
    leap seconds from 1972 leave it 0.109 s low on 1972 Jan 1 and 1.16-1.32 s low in
    1973-1976."""
    assert F.et_minus_ut(40000.0) == pytest.approx(38.66, abs=1e-12)
    assert F.et_minus_ut(40000.0, etc=41.0) == 41.0
    for y in (1969, 1970, 1971):
        m = F.mjd_from_calendar(y, 1, 1)
        assert abs(erfa.dat(y, 1, 1, 0.0) + 32.184 - F.et_minus_ut(m)) < 1.3e-3
    for y in (1973, 1974, 1975, 1976):
        m = F.mjd_from_calendar(y, 1, 1)
        assert 1.1 < erfa.dat(y, 1, 1, 0.0) + 32.184 - F.et_minus_ut(m) < 1.35


def test_precession_expansion_and_sign_of_theta3():
    """The printed power series (M50MDT) against the exact product R3(-z) R2(theta) R3(-zeta0):
    5.7e-9 at T = 0.5 (inventory sec. 4.5: the T^3 term of theta is -0.0416")."""
    for jd in DATES:
        m = F.mjd(jd)
        assert np.abs(F.precession(m) - F.precession_expanded(m)).max() < 6e-9
    T = 0.5
    zeta0, z, theta = K.precession_angles(T)
    flipped = K.rot3(-z) @ K.rot2(theta + 2 * 0.0416 * T ** 3 * AS) @ K.rot3(-zeta0)
    assert np.abs(flipped - K.precession_expanded(T)).max() > 4e-8  # the misprinted +0.0416": 5.2e-8


def test_precession_against_iau1976():
    """EME1950 -> mean of date against erfa's IAU 1976 precession, pmat76(date) pmat76(B1950)^T.
    Newcomb's constants (2304.997"/cy) versus Lieske's: a rotation growing 1.134" per
    century from B1950 (measured 0.113" in 1960, 0.209" in 1968, 0.567" in 2000)."""
    b1950 = erfa.pmat76(K.B1950_JD, 0.0)
    for jd in DATES:
        P = F.precession(F.mjd(jd))
        Pe = erfa.pmat76(jd, 0.0) @ b1950.T
        assert _angle(P @ Pe.T) / AS < 1.14 * abs(jd - K.B1950_JD) / 36525 + 0.001


def test_nutation_against_iau1980():
    """NUTAIT's abridged series (13 + 22 terms) against erfa.nut80 (106 terms): measured
    |d psi| <= 0.131", |d eps| <= 0.050" on 2001 dates over 1950-2000; the linearized matrix
    against erfa.numat(obl80, dpsi, deps) within 0.125" (measured 0.120")."""
    worst = [0.0, 0.0]
    for jd in DATES + list(np.linspace(2433282.5, 2451545.0, 2001)):
        m = F.mjd(jd)
        dpsi, deps = F.nutation_angles(m)
        ep, ee = erfa.nut80(jd, 0.0)
        worst = [max(worst[0], abs(dpsi - ep) / AS), max(worst[1], abs(deps - ee) / AS)]
        N = F.nutation(m)
        Ne = erfa.numat(erfa.obl80(jd, 0.0), ep, ee)
        assert np.abs(N - Ne).max() / AS < 0.125
    assert worst[0] < 0.14 and worst[1] < 0.055, worst


def test_greenwich_hour_angle_against_gst():
    """M50EPM's GHA (mean GHA + delta L cos eps) against erfa.gst94 (GMST82 + the equation
    of the equinoxes) at the same UT: -0.00015 deg in 1950, -0.00022 deg in 1968-1972,
    -0.00036 deg in 2000."""
    for jd in DATES + [2440000.3, 2441317.75]:
        m = F.mjd(jd)
        gha = F.greenwich_hour_angle(m)
        g = erfa.gst94(jd, 0.0)
        diff = math.degrees((gha - g + math.pi) % (2 * math.pi) - math.pi)
        limit = 0.0003 if jd < 2443000 else 0.0004
        assert abs(diff) < limit, (jd, diff)
        # and the mean part against GMST82 alone (the nutation in RA left out on both sides)
        dl, de = F.nutation_angles(m + F.et_minus_ut(m) / 86400)
        mean = gha - dl * math.cos(F.mean_obliquity(m))
        assert abs(math.degrees((mean - erfa.gmst82(jd, 0.0) + math.pi) % (2 * math.pi) - math.pi)) < limit


def test_earth_fixed_is_the_product():
    """C = R3(GHA) N A (M50EPM); orthogonal to 6e-9, the second order of NUTAIT's linearized
    nutation matrix (delta L^2 ~ 5e-9; measured 5.2e-9)."""
    m = 41317.3
    C = F.earth_fixed(m)
    d = F.days_since_1950(m + F.et_minus_ut(m) / 86400)
    assert np.allclose(C, rot3(F.greenwich_hour_angle(m)) @ K.nutation(d) @ K.precession(d / 36525), atol=1e-15)
    assert np.abs(C @ C.T - np.eye(3)).max() < 6e-9


def test_obliquity_against_obl80():
    """OBLTY (t = days/1e4 since 1900.0) against erfa.obl80: 4.5e-6 deg in 1950, 8.5e-6 deg
    in 2000 (0.03"); NUTAIT's mean obliquity within 8e-5 deg (0.29")."""
    for jd in DATES:
        m = F.mjd(jd)
        assert abs(math.degrees(F.obliquity(m) - erfa.obl80(jd, 0.0))) < 1e-5
        assert abs(math.degrees(F.mean_obliquity(m) - erfa.obl80(jd, 0.0))) < 9e-5
    assert math.degrees(F.obliquity(F.mjd(2433282.4235))) == pytest.approx(23.4458, abs=1e-4)  # inventory 8 B7
    E = F.ecliptic_to_equator(40000.0)
    assert np.allclose(E @ np.array([0, 0, 1.0]), [0, -math.sin(F.obliquity(40000.0)), math.cos(F.obliquity(40000.0))])


def _iau_moon(jd):
    """ICRF -> the Moon's mean-Earth/polar-axis frame, IAU WGCCRE 2009 (Archinal et al. 2011)."""
    d = jd - 2451545.0
    T = d / 36525.0
    E = [0.0, 125.045 - 0.0529921 * d, 250.089 - 0.1059842 * d, 260.008 + 13.0120009 * d,
         176.625 + 13.3407154 * d, 357.529 + 0.9856003 * d, 311.589 + 26.4057084 * d,
         134.963 + 13.0649930 * d, 276.617 + 0.3287146 * d, 34.226 + 1.7484877 * d,
         15.134 - 0.1589763 * d, 119.743 + 0.0036096 * d, 239.961 + 0.1643573 * d, 25.053 + 12.9590088 * d]
    s = [math.sin(math.radians(x)) for x in E]
    c = [math.cos(math.radians(x)) for x in E]
    a0 = (269.9949 + 0.0031 * T - 3.8787 * s[1] - 0.1204 * s[2] + 0.0700 * s[3] - 0.0172 * s[4]
          + 0.0072 * s[6] - 0.0052 * s[10] + 0.0043 * s[13])
    d0 = (66.5392 + 0.0130 * T + 1.5419 * c[1] + 0.0239 * c[2] - 0.0278 * c[3] + 0.0068 * c[4]
          - 0.0029 * c[6] + 0.0009 * c[7] + 0.0008 * c[10] - 0.0009 * c[13])
    W = (38.3213 + 13.17635815 * d - 1.4e-12 * d * d + 3.5610 * s[1] + 0.1208 * s[2] - 0.0642 * s[3]
         + 0.0158 * s[4] + 0.0252 * s[5] - 0.0066 * s[6] - 0.0047 * s[7] - 0.0046 * s[8] + 0.0028 * s[9]
         + 0.0052 * s[10] + 0.0040 * s[11] + 0.0019 * s[12] - 0.0044 * s[13])
    return rot3(math.radians(W)) @ rot1(math.radians(90 - d0)) @ rot3(math.radians(90 + a0))


def test_moon_frame_against_iau():
    """M50LEQ's lunar true equator and prime meridian (Cassini's laws, eps' = 1.535 deg, the
    physical librations) against the IAU rotation model: the pole within 0.013 deg
    (measured 0.0066-0.0130 deg, 1968-2009); the prime meridian is 1.00 +- 0.02 deg east of
    the IAU's (measured 0.986-1.009 deg; the Holdridge model's tau' = L' - Omega puts the mean
    Earth direction at longitude 0, the IAU model at about +1 deg); the spin rate of
    NUTATE eq. (17), with its periodic terms, within 0.0011 deg/day of the IAU's mean
    13.17635815 deg/day (measured 0.00107 deg/day at most, 1950-2009)."""
    for jd in (2440000.0, 2440007.3, 2441000.0, 2444000.0, 2451545.0, 2455000.0):
        M = F.moon_fixed(F.mjd(jd))
        I = _iau_moon(jd) @ F.EME1950_TO_ICRF
        pole = math.degrees(math.acos(min(1.0, float(M[2] @ I[2]))))
        assert pole < 0.015, pole
        R = M @ I.T
        assert abs(math.degrees(math.atan2(R[0, 1], R[0, 0])) - 1.0) < 0.025
        assert np.abs(M @ M.T - np.eye(3)).max() < 1e-15
        assert math.degrees(F.moon_rate(F.mjd(jd))) * 86400 == pytest.approx(13.17635815, abs=1.1e-3)


def test_moon_frame_is_the_printed_product():
    """SELNEQ = R3(tau') R1(eps') R3(Omega + 180 deg) R1(eps_bar) A, the matrices of NUTATE
    eqs. (10)-(13) (the x axis of M: the descending node of the Moon's equator)."""
    m = 40123.4
    d = F.days_since_1950(m)
    epsm, node, tau = K.moon_angles(d)
    eps = math.radians(K.fundamental_arguments(d)[5])
    node_matrix = np.array([[-math.cos(node), -math.sin(node), 0], [math.sin(node), -math.cos(node), 0], [0, 0, 1]])
    want = rot3(tau) @ rot1(epsm) @ node_matrix @ rot1(eps) @ K.precession(d / 36525)
    assert np.allclose(F.moon_fixed(m), want, atol=1e-15)


def test_mars_and_jupiter_frames():
    """M50JPM: at the models' epochs the pole has the printed RA/DEC on the Earth's mean
    equator of date and the prime meridian the printed PHE from the node; orthogonal.
    Mars's pole against the IAU 2009 model (317.68143 - 0.1061 T, 52.88650 - 0.0609 T,
    ICRF): 0.216 deg in 1905, 0.212 deg in 2000."""
    for fixed, pole, mer in ((F.mars_fixed, K.MARS_POLE, K.MARS_MERIDIAN),
                             (F.jupiter_fixed, K.JUPITER_POLE, K.JUPITER_MERIDIAN)):
        t0 = pole[4]
        A = F.precession(t0)
        B = fixed(t0)
        z_mod = A @ B[2]  # the pole on the mean equator of date
        assert math.atan2(z_mod[1], z_mod[0]) % (2 * math.pi) == pytest.approx(pole[0], abs=1e-12)
        assert math.asin(z_mod[2]) == pytest.approx(pole[2], abs=1e-12)
        assert np.abs(B @ B.T - np.eye(3)).max() < 1e-15
        # PHE: from the node of the planet's equator on the Earth's equator (K x pole) to x_body
        Bt = fixed(mer[1])
        zp = F.precession(mer[1]) @ Bt[2]
        xp = F.precession(mer[1]) @ Bt[0]
        node = np.cross([0, 0, 1.0], zp)
        node /= np.linalg.norm(node)
        phe = math.atan2(float(np.cross(node, xp) @ zp), float(node @ xp))
        assert phe % (2 * math.pi) == pytest.approx(mer[0], abs=1e-9)
    for jd, limit in ((2416846.024, 0.22), (2451545.0, 0.22)):
        T = (jd - 2451545.0) / 36525
        a0, d0 = math.radians(317.68143 - 0.1061 * T), math.radians(52.88650 - 0.0609 * T)
        iau = np.array([math.cos(d0) * math.cos(a0), math.cos(d0) * math.sin(a0), math.sin(d0)])
        z = F.EME1950_TO_ICRF @ F.mars_fixed(F.mjd(jd))[2]
        assert math.degrees(math.acos(float(z @ iau))) < limit


def test_icrf_and_j2000():
    """EME1950 -> J2000 is JPL's B1950 (SPICE chgirf): the IAU 1976 precession from B1950 to
    J2000, pmat76(B1950)^T, to 3e-11 rad (the B1950 epoch JD 2433282.4235 here rounded by
    0.04 s; measured 2.5e-11); with Fricke's 0.525" equinox offset it is the FK4
    matrix published for the DE ephemerides (Standish 1982; first row 0.9999256794956877,
    -0.0111814832204662, -0.0048590038153592) to 1e-12; the frame bias to the ICRF is
    erfa.bp00's 23 mas."""
    P = erfa.pmat76(K.B1950_JD, 0.0).T
    assert np.abs(F.EME1950_TO_J2000 - P).max() < 3e-11
    fk4 = F.EME1950_TO_J2000 @ rot3(0.525 * AS).T
    assert np.allclose(fk4[0], [0.9999256794956877, -0.0111814832204662, -0.0048590038153592], atol=1e-12)
    assert _angle(F.J2000_TO_ICRF) / AS == pytest.approx(0.0234, abs=0.002)
    assert np.abs(F.EME1950_TO_ICRF @ F.ICRF_TO_EME1950 - np.eye(3)).max() < 1e-15


def test_body_fixed_dispatch():
    assert np.allclose(F.body_fixed("moon", 41000.0), F.moon_fixed(41000.0))
    m = 41000.0
    assert np.allclose(F.body_fixed("earth", m), F.earth_fixed(m - F.et_minus_ut(m) / 86400))
    with pytest.raises(ValueError, match="earth, moon, mars, jupiter"):
        F.body_fixed("venus", m)
