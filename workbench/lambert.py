"""Lambert's problem: the conics from r1 to r2 in a given time, every revolution count.

::

    from workbench.lambert import lambert
    for v1, v2 in lambert(mu, r1, r2, tof, prograde=True, revolutions=2):
        ...   # m/s at r1 and at r2; the zero-revolution conic first

The method is Izzo's (D. Izzo, "Revisiting Lambert's problem", Celestial Mechanics and
Dynamical Astronomy 121, 2015, 1-15): one non-dimensional variable x on every conic
(x < 1 ellipses, x = 1 the parabola, x > 1 hyperbolas), with lambda^2 = 1 - c/s fixing the
geometry (c the chord, s the semi-perimeter), the non-dimensional time
T = sqrt(2 mu / s^3) tof, and T(x) solved by Householder's third-order iteration from
Izzo's starting values. An ellipse with N complete revolutions exists for T above the
minimum T_min(N) (found by Halley's method on dT/dx = 0), and then twice: the "left"
branch (x < x_min, the longer semi-major axis) and the "right" one.

MAESTRO solves the single-revolution problem by Schmidt and Bjorkman's method on the flight
path angle (BCONIC, CR-132910 l. 2001-2191); both give the same conic, and this one also
gives the multi-revolution ellipses and needs no bracketing of the angle.

The transfer is prograde (angular momentum along +z of the frame of r1, r2) or retrograde;
when r1 and r2 are collinear the plane is not defined and a ValueError says so.
SI in and out: m, s, m^3/s^2, m/s.
"""

from __future__ import annotations

import math

import numpy as np

_HOUSEHOLDER_TOL = 1e-13  # on x, well below the 1e-11 relative time error it implies
_MAX_ITER = 35


def lambert(mu: float, r1, r2, tof: float, prograde: bool = True, revolutions: int = 0,
            low_path: bool | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """Every conic from ``r1`` to ``r2`` in ``tof`` seconds with up to ``revolutions``
    complete revolutions: a list of (v1, v2), m/s.

    The zero-revolution solution comes first, then for each N = 1 .. the largest feasible
    count (never more than ``revolutions``) the left and then the right branch. ``low_path``
    is accepted for symmetry with other libraries and ignored (both branches are returned).
    Raises ValueError for a non-positive time or gravitational parameter, or r1 and r2
    collinear (no plane)."""
    r1 = np.asarray(r1, dtype=float)
    r2 = np.asarray(r2, dtype=float)
    if not (tof > 0.0 and math.isfinite(tof)):
        raise ValueError(f"lambert: the time of flight must be positive and finite (got {tof!r} s)")
    if not (mu > 0.0 and math.isfinite(mu)):
        raise ValueError(f"lambert: mu must be positive and finite (got {mu!r} m^3/s^2)")
    if revolutions < 0:
        raise ValueError(f"lambert: revolutions must be 0 or more (got {revolutions})")
    r1n, r2n = float(np.linalg.norm(r1)), float(np.linalg.norm(r2))
    c = float(np.linalg.norm(r2 - r1))
    s = 0.5 * (r1n + r2n + c)
    ir1, ir2 = r1 / r1n, r2 / r2n
    ih = np.cross(ir1, ir2)
    hn = float(np.linalg.norm(ih))
    if hn < 1e-12:
        raise ValueError("lambert: r1 and r2 are collinear, so the transfer plane is not defined")
    ih = ih / hn
    lam = math.sqrt(max(0.0, 1.0 - c / s))
    # the transfer angle is below pi when the motion is along +z: the short way
    if ih[2] < 0.0:
        lam = -lam
        it1, it2 = np.cross(ir1, ih), np.cross(ir2, ih)
    else:
        it1, it2 = np.cross(ih, ir1), np.cross(ih, ir2)
    if not prograde:
        lam = -lam
        it1, it2 = -it1, -it2
    T = math.sqrt(2.0 * mu / s**3) * tof
    xs = _solve_x(lam, T, revolutions)

    gamma = math.sqrt(mu * s / 2.0)
    rho = (r1n - r2n) / c
    sigma = math.sqrt(max(0.0, 1.0 - rho * rho))
    out = []
    for x in xs:
        y = math.sqrt(1.0 - lam * lam + lam * lam * x * x)
        vr1 = gamma * ((lam * y - x) - rho * (lam * y + x)) / r1n
        vr2 = -gamma * ((lam * y - x) + rho * (lam * y + x)) / r2n
        vt = gamma * sigma * (y + lam * x)
        out.append((vr1 * ir1 + vt / r1n * it1, vr2 * ir2 + vt / r2n * it2))
    return out


# -- the non-dimensional time of flight T(x) and its derivatives --------------------------
def _hypergeometric(z: float) -> float:
    """2F1(3, 1; 5/2; z), the series of Battin's form near the parabola."""
    total, term, j = 1.0, 1.0, 0
    while abs(term) > 1e-14 and j < 200:
        term *= (3.0 + j) * (1.0 + j) / (2.5 + j) * z / (j + 1.0)
        total += term
        j += 1
    return total


def time_of_flight(x: float, lam: float, n: int) -> float:
    """T(x) for N = ``n`` revolutions: Battin's series within 0.01 of the parabola,
    Lagrange's form of the anomalies between 0.01 and 0.2, Lancaster's elsewhere
    (Izzo 2015, eqs. (18)-(20))."""
    dist = abs(x - 1.0)
    if 0.01 <= dist < 0.2:
        a = 1.0 / (1.0 - x * x)
        if a > 0.0:  # ellipse
            alpha = 2.0 * math.acos(x)
            beta = 2.0 * math.asin(math.sqrt(lam * lam / a))
            if lam < 0.0:
                beta = -beta
            return a * math.sqrt(a) * ((alpha - math.sin(alpha)) - (beta - math.sin(beta)) + 2.0 * math.pi * n) / 2.0
        alpha = 2.0 * math.acosh(x)
        beta = 2.0 * math.asinh(math.sqrt(-lam * lam / a))
        if lam < 0.0:
            beta = -beta
        return -a * math.sqrt(-a) * ((beta - math.sinh(beta)) - (alpha - math.sinh(alpha))) / 2.0
    E = x * x - 1.0
    rho = abs(E)
    z = math.sqrt(1.0 + lam * lam * E)
    if dist < 0.01:  # Battin's series: the parabola, where the other forms lose digits
        eta = z - lam * x
        s1 = 0.5 * (1.0 - lam - x * eta)
        q = 4.0 / 3.0 * _hypergeometric(s1)
        return (eta**3 * q + 4.0 * lam * eta) / 2.0 + (n * math.pi / rho**1.5 if n else 0.0)
    y = math.sqrt(rho)
    g = x * z - lam * E
    if E < 0.0:
        d = n * math.pi + math.acos(max(-1.0, min(1.0, g)))
    else:
        f = y * (z - lam * x)
        d = math.log(f + g)
    return (x - lam * z - d / y) / E


def _derivatives(x: float, T: float, lam: float) -> tuple[float, float, float]:
    """dT/dx, d2T/dx2, d3T/dx3 at x (Izzo 2015, eq. (22)); singular at x = 1."""
    l2 = lam * lam
    l3 = l2 * lam
    umx2 = 1.0 - x * x
    y = math.sqrt(1.0 - l2 * umx2)
    dT = (3.0 * T * x - 2.0 + 2.0 * l3 * x / y) / umx2
    ddT = (3.0 * T + 5.0 * x * dT + 2.0 * (1.0 - l2) * l3 / y**3) / umx2
    dddT = (7.0 * x * ddT + 8.0 * dT - 6.0 * (1.0 - l2) * l2 * l3 * x / y**5) / umx2
    return dT, ddT, dddT


def _householder(T: float, x0: float, lam: float, n: int) -> float:
    x = x0
    for _ in range(_MAX_ITER):
        if abs(1.0 - x * x) < 1e-14:  # the derivatives' 1/(1 - x^2): step off the exact parabola
            x -= 1e-9
        t = time_of_flight(x, lam, n)
        dT, ddT, dddT = _derivatives(x, t, lam)
        delta = t - T
        dT2 = dT * dT
        step = delta * (dT2 - delta * ddT / 2.0) / (dT * (dT2 - delta * ddT) + dddT * delta * delta / 6.0)
        x_new = x - step
        if abs(x_new - x) < _HOUSEHOLDER_TOL:
            return x_new
        x = x_new
    return x


def _minimum_time(lam: float, n: int) -> tuple[float, float]:
    """(x, T) of the least time of flight with ``n`` >= 1 revolutions (Halley on dT/dx = 0)."""
    x = 0.0
    t = time_of_flight(x, lam, n)
    for _ in range(_MAX_ITER):
        dT, ddT, dddT = _derivatives(x, t, lam)
        if dT == 0.0:
            break
        x_new = x - 2.0 * dT * ddT / (2.0 * ddT * ddT - dT * dddT)
        if abs(x_new - x) < _HOUSEHOLDER_TOL:
            x = x_new
            break
        x = x_new
        t = time_of_flight(x, lam, n)
    return x, time_of_flight(x, lam, n)


def _solve_x(lam: float, T: float, revolutions: int) -> list[float]:
    """The roots x of T(x) = T: zero revolutions first, then both branches of each feasible N."""
    T00 = math.acos(lam) + lam * math.sqrt(1.0 - lam * lam)  # T at x = 0, no revolution
    T1 = 2.0 / 3.0 * (1.0 - lam**3)  # T at the parabola x = 1
    if T >= T00:
        x0 = (T00 / T) ** (2.0 / 3.0) - 1.0
    elif T <= T1:
        x0 = 5.0 / 2.0 * T1 / T * (T1 - T) / (1.0 - lam**5) + 1.0
    else:
        x0 = (T00 / T) ** (math.log(2.0) / math.log(T00 / T1)) - 1.0
    xs = [_householder(T, x0, lam, 0)]
    n_max = min(revolutions, int(T / math.pi))
    if n_max >= 1 and T < T00 + n_max * math.pi:
        _, t_min = _minimum_time(lam, n_max)
        if t_min > T:
            n_max -= 1
    for n in range(1, n_max + 1):
        q = ((n * math.pi + math.pi) / (8.0 * T)) ** (2.0 / 3.0)
        xs.append(_householder(T, (q - 1.0) / (q + 1.0), lam, n))  # left branch
        q = (8.0 * T / (n * math.pi)) ** (2.0 / 3.0)
        xs.append(_householder(T, (q - 1.0) / (q + 1.0), lam, n))  # right branch
    return xs
