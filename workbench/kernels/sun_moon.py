"""MAESTRO's analytic Sun and Moon (SOL, LUNA; NASA CR-132910 l. 7816-7869, 4188-4318),
compiled: geocentric positions in the mean ecliptic and equinox of date from the mean
elements of the Explanatory Supplement to the Ephemeris (the manual's ref. 1), turned to the
ecliptic of J2000 by :func:`workbench.kernels.ephemeris` precession.

Times are TDB seconds past J2000 (ET of the manual), positions m, velocities m/s.

* Sun (SOL): mean anomaly G, eq. (1), and longitude of perigee GAM, eq. (2), in degrees
  with d the days since 1900 Jan 0.5 (JD 2415020.0) and D = d / 10^4 (the manual says
  "Julian centuries"; its D^2 coefficients -1.12e-5 and 3.39e-5 are the Supplement's T^2
  coefficients -1.50e-4 and 4.53e-4 divided by 3.6525^2, so D is days / 10^4, as in
  OBLTY); Kepler's equation by the series eq. (3) (printed "3 sin^3 G", read 3 sin 3G); the
  ellipse eq. (4) turned by GAM. The manual does not print a and e: they are the
  Supplement's a = 1.00000023 AU and e = 0.01675104 - 4.180e-5 T - 1.26e-7 T^2 (T Julian
  centuries from 1900).
* Moon (LUNA): mean longitude, perigee and node, eq. (1), C Julian centuries from 1965
  Jan 0.5 (JD 2438761.0, where the printed constants equal the Supplement's 1900 elements);
  the eccentric anomaly by the series eq. (3) (the e^2/2 term read (e^2/2) sin 2AM), the
  ellipse eq. (4), the rotation eq. (5). ``corrected`` rates (the default) use the
  Supplement's 8399.7091 rad/cy for lambda and -33.757 rad/cy for the node (printed
  8399.0912 and +33.757099, misprints: the node regresses), the Sun's longitude rate
  628.331958 rad/cy (printed 6.28331958, per year) and its perigee at 1965 (the printed
  4.9082294 rad is the 1900 value); ``printed`` takes the numbers as printed.
* The perturbed Moon (JMN = 2): the Sun's mean longitude and perigee eq. (6); inclination,
  node and semimajor axis eq. (7); the true anomaly with the equation of the centre,
  evection, variation, annual and parallactic terms eq. (8); r = a (1 - e^2)/(1 + e cos u).
* The osculating Moon (JMN = 4): a conic from elements at an epoch, eq. (9).

Velocities are the time derivatives of the positions (a fourth-order central difference of
the position formulas over +-2h, h = 1000 s: truncation below 2e-9 m/s; the rounding of
t + h, 2.4e-7 s at 40 years from J2000, makes it 3e-7 m/s for the Moon and 1e-5 m/s for the
Sun), so that they include the motion of the elements and of the equinox; the manual's
eq. (4) velocity is the Kepler ellipse's alone.
"""

import math

from .jit import njit

SUN = 1
MOON_MEAN = 2
MOON_PERTURBED = 3
MOON_OSCULATING = 4

_DEG = math.pi / 180.0
_AU = 1.495978707e11  # m (IAU 2012)
SUN_A = 1.00000023 * _AU  # m, Explanatory Supplement (1961) p. 98
MOON_A = 384750.8998e3  # m, l. 4262
MOON_E = 0.054900489  # l. 4248
MOON_I = 0.08980414  # rad to the ecliptic, l. 4262
JD_J2000 = 2451545.0
JD_1900 = 2415020.0  # 1900 Jan 0.5 ET
JD_1965 = 2438761.0  # 1965 Jan 0.5 ET

#: (lambda, gamma, Omega) of the Moon and (lambda_s, gamma_s) of the Sun: (c0, c1, c2), rad,
#: rad per Julian century, rad per century^2 from 1965 Jan 0.5; row 0 corrected, row 1 printed
MOON_LAMBDA = ((4.3853720, 8399.7091, -1.97746e-5), (4.3853720, 8399.0912, -1.97746e-5))
MOON_PERIGEE = ((1.730894, 71.017994, -3.6267e-5), (1.730894, 71.017994, -3.6267e-5))
MOON_NODE = ((1.4312588, -33.757099, 3.6263e-5), (1.4312588, 33.757099, 3.6263e-5))
_D65 = JD_1965 - JD_1900  # days
_T65 = _D65 / 36525.0
# the Sun's perigee at 1965 from the Supplement's 281.220844 + 4.70684e-5 d + 4.53e-4 T^2 + 3e-6 T^3 deg
SUN_PERIGEE_1965 = (281.220844 + 4.70684e-5 * _D65 + 4.53e-4 * _T65 ** 2 + 3e-6 * _T65 ** 3) * _DEG  # 4.9277362 rad
SUN_LAMBDA = ((4.8860536, 628.331958, 5.2796e-6), (4.8860536, 6.28331958, 5.2796e-6))
SUN_PERIGEE = ((SUN_PERIGEE_1965, 0.030005264, 7.90246e-6), (4.9082294, 0.030005264, 7.90246e-6))


@njit(cache=True, error_model="numpy")
def _q(c, x):
    return c[0] + x * (c[1] + x * c[2])


@njit(cache=True, error_model="numpy")
def _kepler_series(M, e):
    """Eccentric anomaly by the series of SOL/LUNA eq. (3), rad (error O(e^4))."""
    return (M + e * math.sin(M) + 0.5 * e * e * math.sin(2.0 * M)
            + e * e * e / 8.0 * (3.0 * math.sin(3.0 * M) - math.sin(M)))


@njit(cache=True, error_model="numpy")
def sun_of_date(t):
    """Geocentric Sun in the mean ecliptic and equinox of date at t (SOL eqs. (1)-(4)), m."""
    d = t / 86400.0 + (JD_J2000 - JD_1900)
    D = d / 1.0e4
    T = d / 36525.0
    G = (358.47584 + 0.985600267 * d - 1.12e-5 * D * D - 7e-8 * D * D * D) * _DEG
    gam = (281.22083 + 4.70684e-5 * d + 3.39e-5 * D * D + 7e-8 * D * D * D) * _DEG
    e = 0.01675104 - 4.180e-5 * T - 1.26e-7 * T * T
    E = _kepler_series(G, e)
    xp, yp = SUN_A * (math.cos(E) - e), SUN_A * math.sqrt(1.0 - e * e) * math.sin(E)
    c, s = math.cos(gam), math.sin(gam)
    return c * xp - s * yp, s * xp + c * yp, 0.0


@njit(cache=True, error_model="numpy")
def _orbit_to_ecliptic(x, y, argp, inc, node):
    """LUNA eq. (5): orbit-plane (x to perigee, y along the motion) to the ecliptic."""
    cw, sw, ci, si, cn, sn = math.cos(argp), math.sin(argp), math.cos(inc), math.sin(inc), math.cos(node), math.sin(node)
    return ((cw * cn - ci * sn * sw) * x + (-sw * cn - ci * sn * cw) * y,
            (cw * sn + ci * cn * sw) * x + (-sw * sn + ci * cn * cw) * y,
            si * sw * x + si * cw * y)


@njit(cache=True, error_model="numpy")
def moon_mean_elements(t, printed):
    """(lambda, gamma, Omega, lambda_s, gamma_s) of date at t, rad (LUNA eqs. (1), (6))."""
    C = (t / 86400.0 + (JD_J2000 - JD_1965)) / 36525.0
    r = 1 if printed else 0
    return (_q(MOON_LAMBDA[r], C), _q(MOON_PERIGEE[r], C), _q(MOON_NODE[r], C),
            _q(SUN_LAMBDA[r], C), _q(SUN_PERIGEE[r], C))


@njit(cache=True, error_model="numpy")
def moon_of_date(t, perturbed, printed):
    """Geocentric Moon in the mean ecliptic and equinox of date at t, m: mean elements
    (LUNA eqs. (1)-(5)) or with the solar perturbations (eqs. (6)-(8))."""
    lam, gam, node, lam_s, gam_s = moon_mean_elements(t, printed)
    am = lam - gam
    a, e, inc = MOON_A, MOON_E, MOON_I
    if perturbed:
        inc = MOON_I + 0.002515665 * math.cos(2.0 * lam_s - 2.0 * node)
        node = node + 0.02805487 * math.sin(2.0 * lam_s - 2.0 * node)
        a = MOON_A * (1.0 + 0.0090714046 * math.cos(2.0 * lam - 2.0 * lam_s))
        u = (am + 0.10975961 * math.sin(am) + 0.0037634149 * math.sin(2.0 * am)
             + 0.00017926303 * math.sin(3.0 * am) - 0.00054493 * math.sin(lam - lam_s)
             + 0.022238412 * math.sin(2.0 * lam - 2.0 * lam_s - am) + 0.011493967 * math.sin(2.0 * lam - 2.0 * lam_s)
             - 0.00324292 * math.sin(lam_s - gam_s))
        r = a * (1.0 - e * e) / (1.0 + e * math.cos(u))
        x, y = r * math.cos(u), r * math.sin(u)
    else:
        E = _kepler_series(am, e)
        x, y = a * (math.cos(E) - e), a * math.sqrt(1.0 - e * e) * math.sin(E)
    return _orbit_to_ecliptic(x, y, gam - node, inc, node)


@njit(cache=True, error_model="numpy")
def of_date_position(kind, t, printed):
    if kind == SUN:
        return sun_of_date(t)
    return moon_of_date(t, kind == MOON_PERTURBED, printed)
