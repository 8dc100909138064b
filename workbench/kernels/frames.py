"""MAESTRO's reference frames, compiled (CR-132910 l. 5300-5890; inventory sec. 4.5).

Every matrix here takes a vector's components in one frame to another: v_B = M v_A. The
integration frame is the Earth mean equator and equinox of 1950.0 (EME1950). Rotations
are passive: ``rot1(a)``, ``rot3(a)`` are the printed [[1,0,0],[0,c,s],[0,-s,c]] and
[[c,s,0],[-s,c,0],[0,0,1]] (the frame turns by +a).

Time arguments: ``d`` days and ``T`` Julian centuries since 1950.0 (B1950.0, JD
2433282.4235: the epoch of the printed fundamental arguments, e.g. the Sun's mean
longitude 280.08121009 deg), except the Greenwich hour angle, whose origin is printed as
MJD 33282.5 = 1950 Jan 1 0h (l. 5343).

* precession (M50MDT, NUTATE eqs. (1)-(2)): A = R3(-z) R2(theta) R3(-zeta0), with
  theta's T^3 term -0.0416" (the printed +0.0416" of M50MDT/M50LEQ is a misprint: only
  the minus sign reproduces the printed expansion, inventory sec. 4.5);
* nutation (NUTAIT eqs. (4)-(6)): the linearized matrix N of delta L (the nutation in
  longitude) and delta epsilon, 13 + 22 terms; the Moon terms take Gamma' (the NUTATE
  printing mixes Gamma and Gamma');
* Greenwich hour angle (M50EPM, NUTATE eq. (8)) and the Earth's true equator and prime
  meridian C = R3(GHA) N A;
* obliquity (OBLTY): 23.452294 - 3.562e-3 t - 1.23e-7 t^2 + 1.03e-8 t^3 deg with t in
  units of 10^4 days since 1900.0 (JD 2415020.0; the text's "Julian centuries" does not
  fit the coefficients, inventory sec. 4.5);
* the Moon (NUTATE eqs. (10)-(13), M50LEQ): M = R1(eps') R3(Omega + 180 deg) R1(eps_bar)
  from the Earth's mean equator of date to the Moon's true equator and descending node
  with the physical librations delta eps', delta Omega, then R3(tau'), tau' = L' - Omega
  with delta L', to the prime meridian: SELNEQ = R3(tau') M A;
* Mars and Jupiter (M50JPM): R3(PHE) R1(90 deg - DEC) R3(RA + 90 deg) A with the printed
  linear models of RA, DEC, PHE (per Julian year of 365.25 days, per second).
"""

import math

import numpy as np
from .jit import njit  # deferred: compiled when the first flight needs it

DEG = math.pi / 180.0
ARCSEC = DEG / 3600.0
B1950_JD = 2433282.4235  # the epoch "1950.0" of the printed series
GHA_EPOCH_MJD = 33282.5  # the GHA's origin, MJD = JD - 2400000 (l. 5343)
NEWCOMB_1900_JD = 2415020.0  # OBLTY's 1900.0


@njit(cache=True)
def rot1(a):
    c, s = math.cos(a), math.sin(a)
    m = np.zeros((3, 3))
    m[0, 0] = 1.0
    m[1, 1], m[1, 2], m[2, 1], m[2, 2] = c, s, -s, c
    return m


@njit(cache=True)
def rot2(a):
    c, s = math.cos(a), math.sin(a)
    m = np.zeros((3, 3))
    m[1, 1] = 1.0
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, -s, s, c
    return m


@njit(cache=True)
def rot3(a):
    c, s = math.cos(a), math.sin(a)
    m = np.zeros((3, 3))
    m[2, 2] = 1.0
    m[0, 0], m[0, 1], m[1, 0], m[1, 1] = c, s, -s, c
    return m


@njit(cache=True)
def precession_angles(T):
    """zeta0, z, theta (rad) at T Julian centuries since 1950.0 (NUTATE eq. (1))."""
    zeta0 = (2304.997 * T + 0.302 * T * T + 0.0179 * T ** 3) * ARCSEC
    z = (2304.997 * T + 1.093 * T * T + 0.0192 * T ** 3) * ARCSEC
    theta = (2004.298 * T - 0.426 * T * T - 0.0416 * T ** 3) * ARCSEC
    return zeta0, z, theta


@njit(cache=True)
def precession(T):
    """EME1950 -> Earth mean equator and equinox of date (M50MDT), the exact product."""
    zeta0, z, theta = precession_angles(T)
    return rot3(-z) @ rot2(theta) @ rot3(-zeta0)


@njit(cache=True)
def precession_expanded(T):
    """The printed expansion of the same matrix in powers of T (M50MDT, l. 5552-5562)."""
    a = np.empty((3, 3))
    T2, T3 = T * T, T ** 3
    a[0, 0] = 1.0 - 0.00029697 * T2 - 0.13e-6 * T3
    a[0, 1] = -0.02234988 * T - 0.676e-5 * T2 + 0.221e-5 * T3
    a[1, 0] = -a[0, 1]
    a[0, 2] = -0.00971711 * T + 0.207e-5 * T2 + 0.96e-6 * T3
    a[2, 0] = -a[0, 2]
    a[1, 1] = 1.0 - 0.00024976 * T2 - 0.15e-6 * T3
    a[1, 2] = -0.00010859 * T2 - 0.3e-7 * T3
    a[2, 1] = a[1, 2]
    a[2, 2] = 1.0 - 0.00004721 * T2 + 0.2e-7 * T3
    return a


@njit(cache=True)
def fundamental_arguments(d):
    """L', L, Gamma', Omega, Gamma (deg) and the mean obliquity eps_bar (deg) at d days
    since 1950.0 (NUTAIT eq. (6); Gamma''s T rate -0.010334 as NUTATE prints it)."""
    T = d / 36525.0
    Lp = 64.37545167 + 13.1763965268 * d - 0.001131575 * T - 0.00113015 * T * T + 0.019e-4 * T ** 3
    L = 280.08121009 + 0.9856473354 * d + 0.000303 * T + 0.000303 * T * T
    Gp = 208.8439877 + 0.1114040803 * d - 0.010334 * T - 0.010343 * T * T - 0.12e-4 * T ** 3
    Om = 12.1127902 - 0.0529539222 * d + 0.0020795 * T + 0.002081 * T * T + 0.02e-4 * T ** 3
    G = 282.08053028 + 0.470684e-4 * d + 0.00045525 * T + 0.0004575 * T * T + 0.03e-4 * T ** 3
    eps = 23.4457587 - 0.01309404 * T - 0.0088e-4 * T * T + 0.0050e-4 * T ** 3
    return Lp, L, Gp, Om, G, eps


@njit(cache=True)
def nutation_angles(d):
    """delta L (nutation in longitude) and delta epsilon (nutation in obliquity), rad, at d
    days since 1950.0: NUTAIT's series eq. (5) (coefficients in 1e-4 deg)."""
    Lp, L, Gp, Om, G, eps = fundamental_arguments(d)
    T = d / 36525.0
    Lp, L, Gp, Om, G = Lp * DEG, L * DEG, Gp * DEG, Om * DEG, G * DEG
    de = (25.5844 * math.cos(Om) + 0.2456 * math.cos(2 * Lp) - 0.2511 * math.cos(2 * Om)
          + 0.0508 * math.cos(2 * Lp - Om) + 1.5336 * math.cos(2 * L) + 0.0369 * math.cos(3 * Lp - Gp)
          + 0.0666 * math.cos(3 * L - G) - 0.0139 * math.cos(Lp + Gp) - 0.0258 * math.cos(L + G)
          - 0.0086 * math.cos(Lp - Gp + Om) - 0.0183 * math.cos(2 * L - Om) + 0.0083 * math.cos(Lp - Gp - Om)
          - 0.0067 * math.cos(2 * Gp - Om) + 0.0061 * math.cos(3 * Lp + Gp - 2 * L)
          + 0.0064 * math.cos(3 * Lp - Gp - Om))
    dl = (-(47.8927 + 0.0482 * T) * math.sin(Om) - 0.5658 * math.sin(2 * Lp) + 0.5800 * math.sin(2 * Om)
          - 0.0950 * math.sin(2 * Lp - Om) - 3.5361 * math.sin(2 * L) - 0.0725 * math.sin(3 * Lp - Gp)
          - 0.1378 * math.sin(3 * L - G) + 0.0317 * math.sin(Lp + Gp) + 0.0594 * math.sin(L + G)
          + 0.0161 * math.sin(Lp - Gp + Om) + 0.0344 * math.sin(2 * L - Om) + 0.0158 * math.sin(Lp - Gp - Om)
          + 0.0125 * math.sin(2 * Gp - Om) - 0.0144 * math.sin(3 * Lp + Gp - 2 * L)
          + 0.3500 * math.sin(L - G) - 0.0122 * math.sin(3 * Lp - Gp - Om)
          + 0.0125 * math.sin(2 * L - 2 * Gp) + 0.1875 * math.sin(Lp - Gp)
          + 0.0078 * math.sin(2 * Lp - 2 * Gp) + 0.0414 * math.sin(Lp + Gp - 2 * L)
          + 0.0167 * math.sin(2 * Lp - 2 * L) - 0.0089 * math.sin(4 * Lp - 2 * L))
    return dl * 1e-4 * DEG, de * 1e-4 * DEG


@njit(cache=True)
def nutation(d):
    """Earth mean -> true equator and equinox of date (NUTAIT eq. (4), linearized)."""
    dl, de = nutation_angles(d)
    eps = fundamental_arguments(d)[5] * DEG
    ce, se = math.cos(eps), math.sin(eps)
    n = np.eye(3)
    n[0, 1], n[0, 2] = -dl * ce, -dl * se
    n[1, 0], n[1, 2] = dl * ce, -de
    n[2, 0], n[2, 1] = dl * se, de
    return n


@njit(cache=True)
def greenwich_hour_angle(mjd_ut, d_nut):
    """GHA (rad) at UT modified Julian date ``mjd_ut`` (JD - 2400000), with the nutation in
    right ascension delta L cos eps at ``d_nut`` days since 1950.0 (M50EPM, NUTATE eq. (8))."""
    x = mjd_ut - GHA_EPOCH_MJD
    dd = math.floor(x)
    t = (x - dd) * 86400.0
    omega = 0.00417807417 / (1.0 + 5.21e-13 * dd)  # deg/s
    gmha = 100.07554260 + 0.9856473460 * dd + 2.9015e-13 * dd * dd + omega * t
    dl, de = nutation_angles(d_nut)
    eps = fundamental_arguments(d_nut)[5] * DEG
    return (gmha % 360.0) * DEG + dl * math.cos(eps)


@njit(cache=True)
def obliquity(d1900):
    """OBLTY's obliquity of the ecliptic (rad) at ``d1900`` days since 1900.0."""
    t = d1900 * 1e-4
    return (1.03e-8 * t ** 3 - 1.23e-7 * t * t - 3.562e-3 * t + 23.452294) * DEG


@njit(cache=True)
def earth_fixed(mjd_ut, d):
    """EME1950 -> Earth true equator and prime meridian, C = R3(GHA) N A (M50EPM)."""
    return rot3(greenwich_hour_angle(mjd_ut, d)) @ nutation(d) @ precession(d / 36525.0)


@njit(cache=True)
def moon_angles(d):
    """eps' (the Moon's equator on the ecliptic), Omega (the node of the Moon's orbit) and
    tau' (node -> prime meridian), rad, with the physical librations (NUTATE sec. 2.4-2.5)."""
    Lp, L, Gp, Om, G, eps = fundamental_arguments(d)
    Lp, L, Gp, Om, G = Lp * DEG, L * DEG, Gp * DEG, Om * DEG, G * DEG
    eps_bar = 1.535 * DEG
    deps = (-0.0297222 * math.cos(Lp - Gp) + 0.0102777 * math.cos(Lp + Gp - 2 * Om)
            - 0.00305555 * math.cos(2 * Lp - 2 * Om)) * DEG
    dom = (-0.0302777 * math.sin(Lp - Gp) + 0.0102777 * math.sin(Lp + Gp - 2 * Om)
           - 0.0030555 * math.sin(2 * Lp - 2 * Om)) * DEG / math.sin(eps_bar)
    dlp = (-0.003333 * math.sin(Lp - Gp) + 0.0163888 * math.sin(L - G) + 0.005 * math.sin(2 * Gp - 2 * Om)) * DEG
    node = Om + dom
    return eps_bar + deps, node, (Lp + dlp) - node


@njit(cache=True)
def moon_fixed(d):
    """EME1950 -> the Moon's true equator and prime meridian, SELNEQ = R3(tau') M A (M50LEQ)."""
    epsm, node, tau = moon_angles(d)
    eps = fundamental_arguments(d)[5] * DEG
    m = rot1(epsm) @ rot3(node + math.pi) @ rot1(eps)
    return rot3(tau) @ m @ precession(d / 36525.0)


@njit(cache=True)
def moon_rate(d):
    """The Moon's spin rate omega' (rad/s), NUTATE eq. (17) (nine figures)."""
    Lp, L, Gp, Om, G, eps = fundamental_arguments(d)
    Lp, L, Gp, Om, G = Lp * DEG, L * DEG, Gp * DEG, Om * DEG, G * DEG
    deps = (-0.0297222 * math.cos(Lp - Gp) + 0.0102777 * math.cos(Lp + Gp - 2 * Om)
            - 0.00305555 * math.cos(2 * Lp - 2 * Om)) * DEG
    return (0.266171146e-5 - 0.13499e-9 * math.cos(Lp - Gp) + 0.5695e-10 * math.cos(L - G)
            - 0.645e-11 * math.cos(Lp + Gp - 2 * Om) + 0.380e-11 * math.cos(2 * Lp - 2 * Om)
            + 0.579e-11 * math.cos(2 * Gp - 2 * Om)
            + deps * (0.139e-8 * math.cos(Lp - Gp) - 0.485e-9 * math.cos(Lp + Gp - 2 * Om)
                      + 0.285e-9 * math.cos(2 * Lp - 2 * Om)))


# M50JPM's linear models (l. 5423-5439): (RA0, rate, DEC0, rate, t0 of RA/DEC as MJD) in rad
# and rad/Julian year; (PHE0 rad, t0 MJD, rate rad/s)
MARS_POLE = (317.3 * DEG, 6.751e-3 * DEG, 52.7 * DEG, 3.46e-3 * DEG, 16846.024)
MARS_MERIDIAN = (344.41 * DEG, 18322.0, 0.70882e-4)
JUPITER_POLE = (4.6775435, 0.102917e-3, 1.126778, 0.29089e-5, 18673.0)
JUPITER_MERIDIAN = (344.41 * DEG, 18322.0, 0.175849e-3)  # the manual copies Mars's PHE0


@njit(cache=True)
def planet_fixed(mjd, ra0, ra_rate, dec0, dec_rate, t0, phe0, t0_phe, phe_rate):
    """EME1950 -> a planet's true equator and prime meridian (M50JPM) at MJD ``mjd``:
    R3(PHE) R1(90 deg - DEC) R3(RA + 90 deg) A, RA/DEC of the pole on the Earth's mean
    equator of date."""
    yr = (mjd - t0) / 365.25
    ra = ra0 + ra_rate * yr
    dec = dec0 + dec_rate * yr
    phe = phe0 + phe_rate * (mjd - t0_phe) * 86400.0
    d = mjd + 2400000.0 - B1950_JD
    return rot3(phe) @ rot1(0.5 * math.pi - dec) @ rot3(ra + 0.5 * math.pi) @ precession(d / 36525.0)


BODY_FRAMES = {"inertial": 0, "moon": 1, "mars": 2, "jupiter": 3, "earth": 4}


@njit(cache=True)
def body_matrix(code, mjd_tdb):
    """EME1950 -> a body's true equator and prime meridian at the TDB MJD, by the codes of
    ``BODY_FRAMES`` (0: the identity; 4, the Earth, at UT = ET - ETC's default formula)."""
    d = mjd_tdb + 2400000.0 - B1950_JD
    if code == 1:
        return moon_fixed(d)
    if code == 2:
        a, b = MARS_POLE, MARS_MERIDIAN
        return planet_fixed(mjd_tdb, a[0], a[1], a[2], a[3], a[4], b[0], b[1], b[2])
    if code == 3:
        a, b = JUPITER_POLE, JUPITER_MERIDIAN
        return planet_fixed(mjd_tdb, a[0], a[1], a[2], a[3], a[4], b[0], b[1], b[2])
    if code == 4:
        ut = mjd_tdb - (38.66 + 0.0025921 * (mjd_tdb - 40000.0)) / 86400.0
        return earth_fixed(ut, d)
    return np.eye(3)
