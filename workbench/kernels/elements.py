"""Orbit elements: NBODY's coordinate transformations (TN D-7543 eqs. (113)-(125)) and the
Gauss-type element rates (eqs. (109)-(112)), compiled.

Elements, in NBODY's order (Table II, ORBELS): eccentricity e, argument of pericenter
omega, longitude of the ascending node Omega, inclination i, mean anomaly M, semilatus
rectum p (rad, m). Ellipses (e < 1) and hyperbolas (e > 1): for a hyperbola the mean
anomaly is M = e sinh F - F (eq. (113b) with F counted along the motion) and grows at the
mean motion n = sqrt(mu |1 - e^2|^3 / p^3) (eq. (111)). The formulas are singular at e = 0
(omega, M), i = 0 (Omega, omega), e = 1 and near a hyperbola's asymptotes; the
orbit-element formulation integrates rectangular coordinates there (l. 1024).

The rates (eq. (109)) from the radial, circumferential and normal components R, C, N of the
perturbing acceleration (eq. (112)), with h = sqrt(mu p), u = omega + nu (eq. (110)),
r = p / (1 + e cos nu) (eq. (116)):

* p' = 2 r sqrt(p/mu) C                                                   (109f)
* e' = sqrt(p/mu) [sin nu R + (1/e) (p/r - r (1 - e^2)/p) C]               (109a)
* omega' = sqrt(p/mu) [(sin nu/e)(1 + r/p) C - (cos nu/e) R - (r/p) sin u cot i N]  (109b)
* Omega' = r sin u N / (sqrt(p mu) sin i)                                  (109c)
* i' = r cos u N / sqrt(p mu)                                              (109d)
* M' = n + s sqrt(p |1 - e^2| / mu) [(cos nu/e - 2 r/p) R - (sin nu/e)(1 + r/p) C]  (109e)

with s = +1 for an ellipse and s = -1 for a hyperbola (the sign that keeps (109e) the
derivative of the M of (113b); the test of this module checks every rate against the
derivative of the elements along the Cartesian flow).
"""

import math

from .jit import njit  # deferred: compiled when the first flight needs it

TWO_PI = 2.0 * math.pi


@njit(cache=True, error_model="numpy")
def from_cartesian(x, y, z, vx, vy, vz, mu):
    """(e, omega, Omega, i, M, p) of a state, eqs. (119)-(125) (quadrant-safe arctangents)."""
    hx, hy, hz = y * vz - z * vy, z * vx - x * vz, x * vy - y * vx  # (120)
    h2 = hx * hx + hy * hy + hz * hz  # (121)
    h = math.sqrt(h2)
    p = h2 / mu  # (119a)
    r = math.sqrt(x * x + y * y + z * z)  # (125)
    v2 = vx * vx + vy * vy + vz * vz
    e = math.sqrt(max(0.0, 1.0 + p * (v2 / mu - 2.0 / r)))  # (119e)
    inc = math.atan2(math.sqrt(hx * hx + hy * hy), hz)  # (119b)
    node = math.atan2(hx, -hy)  # (119c)
    rv = x * vx + y * vy + z * vz
    nu = math.atan2(h * rv, mu * (p - r))  # (124)
    cn, sn, ci, si = math.cos(node), math.sin(node), math.cos(inc), math.sin(inc)
    u = math.atan2(z * si + (y * cn - x * sn) * ci, x * cn + y * sn)  # (119d): u = omega + nu
    omega = u - nu
    if e < 1.0:
        E = math.atan2(math.sqrt(1.0 - e * e) * math.sin(nu), e + math.cos(nu))  # (122), (123)
        M = E - e * math.sin(E)  # (119f)
    else:
        sF = math.sqrt(e * e - 1.0) * math.sin(nu) / (1.0 + e * math.cos(nu))
        F = math.asinh(sF)
        M = e * sF - F  # (113b)
    return e, omega, node, inc, M, p


@njit(cache=True, error_model="numpy")
def true_anomaly(e, M):
    """nu from M: Kepler's equation (113a) or (113b) by Newton's method, then (114)."""
    if e < 1.0:
        Mr = M - TWO_PI * math.floor(M / TWO_PI + 0.5)
        E = Mr + e * math.sin(Mr) if e < 0.8 else math.pi * (1.0 if Mr >= 0.0 else -1.0)
        for _ in range(50):
            d = (E - e * math.sin(E) - Mr) / (1.0 - e * math.cos(E))
            E -= d
            if abs(d) < 1e-15:
                break
        return 2.0 * math.atan2(math.sqrt(1.0 + e) * math.sin(0.5 * E), math.sqrt(1.0 - e) * math.cos(0.5 * E)) \
            + (M - Mr)
    F = math.asinh(M / e)
    for _ in range(80):
        d = (e * math.sinh(F) - F - M) / (e * math.cosh(F) - 1.0)
        F -= d
        if abs(d) < 1e-15 * max(1.0, abs(F)):
            break
    return 2.0 * math.atan2(math.sqrt(e + 1.0) * math.sinh(0.5 * F), math.sqrt(e - 1.0) * math.cosh(0.5 * F))


@njit(cache=True, error_model="numpy")
def to_cartesian(e, omega, node, inc, M, p, mu):
    """Position and velocity from the elements, eqs. (115)-(118)."""
    nu = true_anomaly(e, M)
    u = omega + nu  # (110)
    r = p / (1.0 + e * math.cos(nu))  # (116)
    cn, sn, ci, si, cu, su = math.cos(node), math.sin(node), math.cos(inc), math.sin(inc), math.cos(u), math.sin(u)
    x = r * (cn * cu - sn * su * ci)  # (115a)
    y = r * (sn * cu + cn * su * ci)  # (115b)
    z = r * su * si  # (115c)
    k = math.sqrt(mu / p)
    N = e * math.cos(omega) + cu  # (117)
    Q = e * math.sin(omega) + su  # (118)
    return x, y, z, -k * (N * ci * sn + Q * cn), k * (N * ci * cn - Q * sn), k * N * si  # (115d-f)


@njit(cache=True, error_model="numpy")
def rates(e, omega, node, inc, M, p, x, y, z, ax, ay, az, mu):
    """(e', omega', Omega', i', M', p') from the perturbing acceleration, eqs. (109)-(112)."""
    nu = true_anomaly(e, M)
    u = omega + nu
    r = math.sqrt(x * x + y * y + z * z)
    cu, su, cn, sn, ci, si = math.cos(u), math.sin(u), math.cos(node), math.sin(node), math.cos(inc), math.sin(inc)
    R = ax * (cu * cn - su * sn * ci) + ay * (cu * sn + su * cn * ci) + az * su * si  # (112a)
    C = ax * (-su * cn - cu * sn * ci) + ay * (-su * sn + cu * cn * ci) + az * cu * si  # (112b)
    N = ax * sn * si - ay * cn * si + az * ci  # (112c)
    q = math.sqrt(p / mu)
    snu, cnu = math.sin(nu), math.cos(nu)
    one = abs(1.0 - e * e)
    de = q * (snu * R + (p / r - r * (1.0 - e * e) / p) * C / e)
    dw = q * ((snu / e) * (1.0 + r / p) * C - (cnu / e) * R - (r / p) * su * ci / si * N)
    dnode = r * su * N / (math.sqrt(p * mu) * si)
    di = r * cu * N / math.sqrt(p * mu)
    n = math.sqrt(mu * one * one * one / (p * p * p))  # (111)
    s = 1.0 if e < 1.0 else -1.0
    dM = n + s * math.sqrt(p * one / mu) * ((cnu / e - 2.0 * r / p) * R - (snu / e) * (1.0 + r / p) * C)
    dp = 2.0 * r * q * C
    return de, dw, dnode, di, dM, dp


@njit(cache=True, error_model="numpy")
def margin(x, y, z, vx, vy, vz, mu, e_min, i_min, e_tol, asymptote):
    """How far a state is from the element equations' troubles (l. 1024): the smallest of
    e - e_min, sin i - sin i_min, |e - 1| - e_tol and, on a hyperbola, the angle between
    the true anomaly and the asymptote's less ``asymptote`` (rad). Negative: integrate
    rectangular coordinates."""
    e, omega, node, inc, M, p = from_cartesian(x, y, z, vx, vy, vz, mu)
    g = min(e - e_min, math.sin(inc) - math.sin(i_min), abs(e - 1.0) - e_tol)
    if e > 1.0:
        nu = true_anomaly(e, M)
        g = min(g, math.acos(-1.0 / e) - abs(nu) - asymptote)
    return g
