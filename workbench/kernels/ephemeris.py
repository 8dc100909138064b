"""Compiled ephemerides: states of the solar-system bodies from data packed into ``p``.

An ephemeris plugin packs, for the bodies a flight needs and the time window it spans, one
flat block of floats (the *ephemeris block*, at offset ``e`` of ``p``); the kernels here
evaluate it without leaving compiled code, so the right-hand side, its events and its
quantities read the planets at every evaluation. Times are TDB seconds past J2000,
positions m, velocities m/s.

Block layout::

    [e + 0]  model: MODEL_CHEBYSHEV or MODEL_ELEMENTS
    [e + 1]  number of bodies nb
    [e + 2]  the frame the states are given in (FRAME_*)
    [e + 3]  the native frame of the data (FRAME_*)
    [e + 4 + k]  offset (from e) of body k's data, k = 0 .. nb-1

Chebyshev data (a JPL DE kernel's type-2 segments, read by jplephem): a body is a chain of
segments summed with signs (Earth = SSB->EMB + EMB->Earth), each
``[sign, t_first, interval, n_records, n_coefficients, coefficients...]`` with the
coefficients of record r, component c, degree j at ``r * 3 n + c n + j`` (m). The velocity
is the derivative of the series (m/s).

Mean-element data (NBODY's analytic ephemeris, TN D-7543 l. 160-185, ref. 8): the cubic
polynomials in T (Julian centuries of TDB from J2000) of the mean longitude L, semimajor
axis a, eccentricity e, inclination i, node Omega and longitude of perihelion varpi, in the
mean ecliptic and equinox of date, and the Sun's GM; an elliptic orbit about the Sun
(Kepler's equation by Newton's method). A body with a = 0 is the Sun.

MAESTRO's analytic Sun and Moon (:mod:`workbench.kernels.sun_moon`): geocentric, native
frame the ecliptic of J2000; a body is ``[kind, printed]`` (kind 0 the Earth, else a
sun_moon kind; printed 1 takes LUNA's rates as printed) and, for the osculating Moon,
``[mu, a, e, i, Omega, omega, M0, t0]`` (J2000 ecliptic, m, rad, s).

Frames: FRAME_ICRF (the DE kernels' frame), FRAME_ECLIPTIC (the mean ecliptic and equinox
of J2000: ICRF rotated about x by the obliquity 84381.448 arcsec, IAU 1976) and
FRAME_OF_DATE (the mean ecliptic and equinox of date, NBODY's; from the J2000 ecliptic by
the ecliptic precession angles of Lieske et al. 1977 as given by J. Meeus, *Astronomical
Algorithms*, eq. (21.5)).
"""

import math

from . import sun_moon as SM
from .jit import njit  # deferred: compiled when the first flight needs it

MODEL_CHEBYSHEV = 1
MODEL_ELEMENTS = 2
MODEL_SUN_MOON = 3
FRAME_ICRF = 0
FRAME_ECLIPTIC = 1
FRAME_OF_DATE = 2
HEADER = 4
OBLIQUITY_J2000 = 84381.448 / 206264.80624709636  # rad (IAU 1976)
_ARCSEC = math.pi / (180.0 * 3600.0)
_DEG = math.pi / 180.0
JULIAN_CENTURY = 36525.0 * 86400.0  # s
ELEMENT_WORDS = 4 * 6 + 1  # six cubic polynomials and GM of the Sun


@njit(cache=True, error_model="numpy")
def _chebyshev_series(p, k, n, s):
    """sum c_j T_j(s) and its derivative in s (the three-term recurrences)."""
    tm2, tm1 = 1.0, s
    dm2, dm1 = 0.0, 1.0
    pos = p[k] + (p[k + 1] * s if n > 1 else 0.0)
    vel = p[k + 1] if n > 1 else 0.0
    for j in range(2, n):
        tj = 2.0 * s * tm1 - tm2
        dj = 2.0 * tm1 + 2.0 * s * dm1 - dm2
        pos += p[k + j] * tj
        vel += p[k + j] * dj
        tm2, tm1 = tm1, tj
        dm2, dm1 = dm1, dj
    return pos, vel


@njit(cache=True, error_model="numpy")
def _chebyshev_link(p, b, t):
    """(x, y, z, vx, vy, vz) of one Chebyshev segment at t (NaN outside the packed window)."""
    sign, t0, h, nrec, n = p[b], p[b + 1], p[b + 2], int(p[b + 3]), int(p[b + 4])
    u = (t - t0) / h
    if not (u == u):
        u = -1.0
    r = int(math.floor(u))
    if r == nrec and u - nrec < 1e-9:  # the window's last instant belongs to the last record
        r = nrec - 1
    if r < 0 or r >= nrec:
        nan = math.nan
        return nan, nan, nan, nan, nan, nan
    s = 2.0 * (u - r) - 1.0
    base = b + 5 + r * 3 * n
    x, vx = _chebyshev_series(p, base, n, s)
    y, vy = _chebyshev_series(p, base + n, n, s)
    z, vz = _chebyshev_series(p, base + 2 * n, n, s)
    f = sign * 2.0 / h
    return sign * x, sign * y, sign * z, f * vx, f * vy, f * vz


@njit(cache=True, error_model="numpy")
def _poly(p, k, T):
    return p[k] + T * (p[k + 1] + T * (p[k + 2] + T * p[k + 3]))


@njit(cache=True, error_model="numpy")
def elements_of_date(p, b, t):
    """(a m, e, i, Omega, omega, M) rad, of a mean-element body at t (mean ecliptic and
    equinox of date; Meeus's polynomials give L, a, e, i, Omega, varpi in degrees and AU)."""
    T = t / JULIAN_CENTURY
    L = _poly(p, b, T) * _DEG
    a = _poly(p, b + 4, T)
    e = _poly(p, b + 8, T)
    inc = _poly(p, b + 12, T) * _DEG
    node = _poly(p, b + 16, T) * _DEG
    varpi = _poly(p, b + 20, T) * _DEG
    return a, e, inc, node, varpi - node, L - varpi


@njit(cache=True, error_model="numpy")
def kepler_state(mu, a, e, inc, node, argp, M):
    """Position and velocity of an elliptic orbit from its elements (the inverse of eqs.
    (119); the eccentric anomaly from Kepler's equation (113a) by Newton's method)."""
    M = M - 2.0 * math.pi * math.floor(M / (2.0 * math.pi) + 0.5)
    E = M + e * math.sin(M)
    for _ in range(30):
        dE = (E - e * math.sin(E) - M) / (1.0 - e * math.cos(E))
        E -= dE
        if abs(dE) < 1e-15:
            break
    cE, sE = math.cos(E), math.sin(E)
    q = math.sqrt(1.0 - e * e)
    xo, yo = a * (cE - e), a * q * sE
    n = math.sqrt(mu / (a * a * a))
    rdot = n * a / (1.0 - e * cE)
    vxo, vyo = -rdot * sE, rdot * q * cE
    cn, sn, cw, sw, ci, si = math.cos(node), math.sin(node), math.cos(argp), math.sin(argp), math.cos(inc), math.sin(inc)
    p11, p12 = cn * cw - sn * sw * ci, -cn * sw - sn * cw * ci
    p21, p22 = sn * cw + cn * sw * ci, -sn * sw + cn * cw * ci
    p31, p32 = sw * si, cw * si
    return (p11 * xo + p12 * yo, p21 * xo + p22 * yo, p31 * xo + p32 * yo,
            p11 * vxo + p12 * vyo, p21 * vxo + p22 * vyo, p31 * vxo + p32 * vyo)


@njit(cache=True, error_model="numpy")
def _elements_body(p, b, t):
    a = _poly(p, b + 4, t / JULIAN_CENTURY)
    if a == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    a, e, inc, node, argp, M = elements_of_date(p, b, t)
    return kepler_state(p[b + 24], a * 1.495978730e11, e, inc, node, argp, M)


@njit(cache=True, error_model="numpy")
def _sun_moon_position(kind, t, printed):
    x, y, z = SM.of_date_position(kind, t, printed)
    return _convert(x, y, z, t, FRAME_OF_DATE, FRAME_ECLIPTIC)


@njit(cache=True, error_model="numpy")
def _sun_moon_body(p, b, t):
    """State of an analytic Sun or Moon about the Earth, J2000 ecliptic; the velocity by the
    fourth-order central difference (f(-2h) - 8 f(-h) + 8 f(h) - f(2h)) / 12h."""
    kind = int(p[b])
    if kind == 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if kind == SM.MOON_OSCULATING:
        mu, a = p[b + 2], p[b + 3]
        M = p[b + 8] + math.sqrt(mu / (a * a * a)) * (t - p[b + 9])
        return kepler_state(mu, a, p[b + 4], p[b + 5], p[b + 6], p[b + 7], M)
    printed = p[b + 1] != 0.0
    h = 1000.0
    x, y, z = _sun_moon_position(kind, t, printed)
    a1, a2, a3 = _sun_moon_position(kind, t - 2.0 * h, printed)
    b1, b2, b3 = _sun_moon_position(kind, t - h, printed)
    c1, c2, c3 = _sun_moon_position(kind, t + h, printed)
    d1, d2, d3 = _sun_moon_position(kind, t + 2.0 * h, printed)
    f = 1.0 / (12.0 * h)
    return (x, y, z, (a1 - 8.0 * b1 + 8.0 * c1 - d1) * f, (a2 - 8.0 * b2 + 8.0 * c2 - d2) * f,
            (a3 - 8.0 * b3 + 8.0 * c3 - d3) * f)


@njit(cache=True, error_model="numpy")
def _native(p, e, k, t):
    """State of body k in the data's own frame and origin (SSB for DE, the Sun for the
    mean elements, the Earth for the analytic Sun and Moon)."""
    b = e + int(p[e + HEADER + k])
    if int(p[e]) == MODEL_ELEMENTS:
        return _elements_body(p, b, t)
    if int(p[e]) == MODEL_SUN_MOON:
        return _sun_moon_body(p, b, t)
    nl = int(p[b])
    b += 1
    x = y = z = vx = vy = vz = 0.0
    for _ in range(nl):
        s = _chebyshev_link(p, b, t)
        x += s[0]
        y += s[1]
        z += s[2]
        vx += s[3]
        vy += s[4]
        vz += s[5]
        b += 5 + int(p[b + 3]) * 3 * int(p[b + 4])
    return x, y, z, vx, vy, vz


@njit(cache=True, error_model="numpy")
def precession_angles(t):
    """Lieske's ecliptic precession from J2000 to the date t (s TDB past J2000): the
    inclination eta and node Pi of the ecliptic of date on the J2000 ecliptic and the
    general precession in longitude p, rad (Meeus eq. (21.5) with T = 0)."""
    c = t / JULIAN_CENTURY
    eta = (47.0029 - 0.03302 * c + 0.000060 * c * c) * c * _ARCSEC
    node = 174.876384 * _DEG + (-869.8089 + 0.03536 * c) * c * _ARCSEC
    pa = (5029.0966 + 1.11113 * c - 0.000006 * c * c) * c * _ARCSEC
    return eta, node, pa


@njit(cache=True, error_model="numpy")
def _rot3(a, x, y):
    """Coordinates after turning the frame by a about z."""
    c, s = math.cos(a), math.sin(a)
    return c * x + s * y, -s * x + c * y


@njit(cache=True, error_model="numpy")
def _rot1(a, y, z):
    c, s = math.cos(a), math.sin(a)
    return c * y + s * z, -s * y + c * z


@njit(cache=True, error_model="numpy")
def _convert(x, y, z, t, src, dst):
    """A vector from frame src to frame dst at t."""
    if src == dst:
        return x, y, z
    if src == FRAME_ICRF:  # ICRF -> J2000 ecliptic
        y, z = _rot1(OBLIQUITY_J2000, y, z)
        src = FRAME_ECLIPTIC
    if src == FRAME_OF_DATE:  # of date -> J2000 ecliptic: R3(-Pi) R1(-eta) R3(p + Pi)
        eta, node, pa = precession_angles(t)
        x, y = _rot3(pa + node, x, y)
        y, z = _rot1(-eta, y, z)
        x, y = _rot3(-node, x, y)
    if dst == FRAME_ECLIPTIC:
        return x, y, z
    if dst == FRAME_ICRF:
        y, z = _rot1(-OBLIQUITY_J2000, y, z)
        return x, y, z
    eta, node, pa = precession_angles(t)  # J2000 ecliptic -> of date: R3(-(p + Pi)) R1(eta) R3(Pi)
    x, y = _rot3(node, x, y)
    y, z = _rot1(eta, y, z)
    x, y = _rot3(-(pa + node), x, y)
    return x, y, z


@njit(cache=True, error_model="numpy")
def relative_state(p, e, kb, kc, t):
    """State of body kb about body kc at t (s TDB past J2000), in the block's frame; kc < 0:
    about the data's origin. Positions and velocities are turned by the same rotation (the
    velocities are inertial: the mean-element orbits move with the mean motion of a, not
    with the precessing equinox)."""
    b = _native(p, e, kb, t)
    x, y, z, vx, vy, vz = b[0], b[1], b[2], b[3], b[4], b[5]
    if kc >= 0:
        c = _native(p, e, kc, t)
        x, y, z, vx, vy, vz = x - c[0], y - c[1], z - c[2], vx - c[3], vy - c[4], vz - c[5]
    src, dst = int(p[e + 3]), int(p[e + 2])
    x, y, z = _convert(x, y, z, t, src, dst)
    vx, vy, vz = _convert(vx, vy, vz, t, src, dst)
    return x, y, z, vx, vy, vz


@njit(cache=True, error_model="numpy")
def _native_position(p, e, k, t):
    """Position of body k in the data's own frame and origin: the analytic Sun and Moon
    without the four evaluations of their velocity's difference."""
    if int(p[e]) == MODEL_SUN_MOON:
        b = e + int(p[e + HEADER + k])
        kind = int(p[b])
        if kind == 0:
            return 0.0, 0.0, 0.0
        if kind != SM.MOON_OSCULATING:
            return _sun_moon_position(kind, t, p[b + 1] != 0.0)
    s = _native(p, e, k, t)
    return s[0], s[1], s[2]


@njit(cache=True, error_model="numpy")
def relative_position(p, e, kb, kc, t):
    """Position of body kb about body kc (kc < 0: the data's origin) at t, the block's frame."""
    x, y, z = _native_position(p, e, kb, t)
    if kc >= 0:
        c = _native_position(p, e, kc, t)
        x, y, z = x - c[0], y - c[1], z - c[2]
    return _convert(x, y, z, t, int(p[e + 3]), int(p[e + 2]))


@njit(cache=True, error_model="numpy")
def states(p, e, kb, kc, times, out):
    """relative_state at each of ``times`` into the rows of ``out`` (the Python side's
    entry: the command line, departure states and arrival targets use the same code)."""
    for i in range(times.shape[0]):
        s = relative_state(p, e, kb, kc, times[i])
        for j in range(6):
            out[i, j] = s[j]
