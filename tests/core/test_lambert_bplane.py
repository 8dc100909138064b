"""Lambert's problem and the B-plane against published cases, an independent method and
their definitions.

Published cases: Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed.,
Example 7-5 (printed to 1e-6 km/s), and Curtis, *Orbital Mechanics for Engineering
Students*, Example 5.2 (printed to 1e-4 km/s). Independent checks: every conic is flown
from r1 with v1 by scipy's DOP853 at rtol 1e-12 and must reach r2; the zero-revolution
solution is compared with a universal-variable solver written here (Curtis's Algorithm
5.2, Stumpff functions, the variable z found by bisection: another method on another
variable).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from workbench.bplane import bplane
from workbench.lambert import lambert

MU_EARTH_KM = 398600.4418  # km^3/s^2 (Vallado)
MU_SUN = 1.32712440018e20  # m^3/s^2
AU = 1.495978707e11  # m


def fly(mu, r, v, t):
    """Two-body flight by DOP853 at rtol 1e-12 (the independent reference)."""
    def f(_, y):
        rr = y[:3]
        return np.concatenate([y[3:], -mu * rr / np.linalg.norm(rr) ** 3])
    sol = solve_ivp(f, (0.0, t), np.concatenate([r, v]), method="DOP853", rtol=1e-12, atol=1e-12 * np.linalg.norm(r))
    return sol.y[:3, -1], sol.y[3:, -1]


def test_vallado_example_7_5():
    r1 = np.array([15945.34, 0.0, 0.0]) * 1e3
    r2 = np.array([12214.83899, 10249.46731, 0.0]) * 1e3
    (v1, v2), = lambert(MU_EARTH_KM * 1e9, r1, r2, 76.0 * 60.0)
    assert np.allclose(v1, np.array([2.058913, 2.915965, 0.0]) * 1e3, atol=2e-3)  # m/s: printed to 1e-6 km/s
    assert np.allclose(v2, np.array([-3.451565, 0.910315, 0.0]) * 1e3, atol=2e-3)


def test_curtis_example_5_2():
    r1 = np.array([5000.0, 10000.0, 2100.0]) * 1e3
    r2 = np.array([-14600.0, 2500.0, 7000.0]) * 1e3
    (v1, v2), = lambert(398600.0e9, r1, r2, 3600.0)
    assert np.allclose(v1, np.array([-5.9925, 1.9254, 3.2456]) * 1e3, atol=0.1)  # m/s: printed to 1e-4 km/s
    assert np.allclose(v2, np.array([-3.3125, -4.1966, -0.38529]) * 1e3, atol=0.1)


def _stumpff(z):
    if z > 1e-8:
        s = math.sqrt(z)
        return (1 - math.cos(s)) / z, (s - math.sin(s)) / s**3
    if z < -1e-8:
        s = math.sqrt(-z)
        return (math.cosh(s) - 1) / -z, (math.sinh(s) - s) / s**3
    return 0.5, 1.0 / 6.0


def universal_lambert(mu, r1, r2, tof, prograde=True):
    """Curtis, Algorithm 5.2 (zero revolutions), z by bracketing and Brent's method."""
    r1n, r2n = np.linalg.norm(r1), np.linalg.norm(r2)
    cross = np.cross(r1, r2)
    dtheta = math.acos(np.clip(r1 @ r2 / (r1n * r2n), -1, 1))
    if (cross[2] < 0) == prograde:
        dtheta = 2 * math.pi - dtheta
    A = math.sin(dtheta) * math.sqrt(r1n * r2n / (1 - math.cos(dtheta)))

    def y(z):
        C, S = _stumpff(z)
        return r1n + r2n + A * (z * S - 1) / math.sqrt(C)

    def F(z):  # increasing in z; y(z) < 0 lies below the root (the time there is 0)
        C, S = _stumpff(z)
        yz = y(z)
        if yz <= 0:
            return -math.sqrt(mu) * tof
        return (yz / C) ** 1.5 * S + A * math.sqrt(yz) - math.sqrt(mu) * tof

    lo = -1.0
    while F(lo) > 0:
        lo *= 2
    hi = 4 * math.pi**2 * (1 - 1e-6)  # the time grows without bound toward 4 pi^2
    z = brentq(F, lo, hi, xtol=1e-14, rtol=1e-15, maxiter=500)
    yz = y(z)
    f, g, gdot = 1 - yz / r1n, A * math.sqrt(yz / mu), 1 - yz / r2n
    return (r2 - f * r1) / g, (gdot * r2 - r1) / g


def _geometries():
    rng = np.random.default_rng(7)
    for _ in range(12):
        r1 = rng.normal(size=3) * AU
        r2 = rng.normal(size=3) * AU * rng.uniform(0.5, 2.0)
        tof = rng.uniform(60.0, 900.0) * 86400.0
        yield r1, r2, tof


@pytest.mark.parametrize("prograde", [True, False])
def test_zero_revolution_against_an_independent_method_and_a_flight(prograde):
    for r1, r2, tof in _geometries():
        (v1, v2), = lambert(MU_SUN, r1, r2, tof, prograde=prograde)[:1]
        u1, u2 = universal_lambert(MU_SUN, r1, r2, tof, prograde=prograde)
        # the two methods agree to 2e-10 m/s (measured): far inside what the flight can show
        assert np.linalg.norm(v1 - u1) < 1e-7 and np.linalg.norm(v2 - u2) < 1e-7  # m/s
        rf, vf = fly(MU_SUN, r1, v1, tof)
        # DOP853 at rtol 1e-12 misses by up to 6.4 km (1.3e-8) on a retrograde pass near the
        # Sun, with the universal-variable solution too: its error, not Lambert's
        assert np.linalg.norm(rf - r2) < 5e-8 * np.linalg.norm(r2)  # m
        assert np.linalg.norm(vf - v2) < 5e-8 * np.linalg.norm(v2)  # m/s
        h = np.cross(r1, v1)
        assert (h[2] > 0) == prograde


def test_hyperbolic_and_near_parabolic_transfers_reach_r2():
    # short times force hyperbolas; T near the parabola's exercises Battin's series
    r1 = np.array([AU, 0.0, 0.0])
    r2 = np.array([0.3 * AU, 1.4 * AU, 0.1 * AU])
    for days in (5.0, 20.0, 40.0, 80.0, 300.0):
        (v1, v2), = lambert(MU_SUN, r1, r2, days * 86400.0)[:1]
        energy = v1 @ v1 / 2 - MU_SUN / AU
        rf, vf = fly(MU_SUN, r1, v1, days * 86400.0)
        assert np.linalg.norm(rf - r2) < 1e-8 * AU, days
        assert np.linalg.norm(vf - v2) < 1e-9 * np.linalg.norm(v2) + 1e-6, days
        if days <= 20.0:
            assert energy > 0  # hyperbolic
    # the parabola from the two-body time of Euler's equation: T1 = 2/3 (1 - lambda^3)
    c = np.linalg.norm(r2 - r1)
    s = (AU + np.linalg.norm(r2) + c) / 2
    lam = math.sqrt(1 - c / s)
    t_parabola = 2 / 3 * (1 - lam**3) / math.sqrt(2 * MU_SUN / s**3)
    for k in (0.995, 1.0, 1.005):
        (v1, _), = lambert(MU_SUN, r1, r2, k * t_parabola)[:1]
        energy = v1 @ v1 / 2 - MU_SUN / AU
        assert abs(energy) < 0.02 * MU_SUN / AU  # m^2/s^2: within 2 % of the circular energy of the parabola's
        rf, _ = fly(MU_SUN, r1, v1, k * t_parabola)
        assert np.linalg.norm(rf - r2) < 1e-8 * AU


def test_multi_revolution_ellipses():
    r1 = np.array([AU, 0.0, 0.0])
    r2 = np.array([-0.2 * AU, 1.1 * AU, 0.05 * AU])
    tof = 3.3 * 365.25 * 86400.0
    sols = lambert(MU_SUN, r1, r2, tof, revolutions=5)
    # T / pi bounds the revolutions; here 1, 2 and 3 complete revolutions fit (two branches each)
    assert len(sols) % 2 == 1 and len(sols) >= 5
    periods = []
    for v1, v2 in sols:
        rf, vf = fly(MU_SUN, r1, v1, tof)
        assert np.linalg.norm(rf - r2) < 2e-8 * AU
        assert np.linalg.norm(vf - v2) < 1e-8 * np.linalg.norm(v2)  # DOP853's error over 3.3 years
        a = 1 / (2 / AU - v1 @ v1 / MU_SUN)
        periods.append(2 * math.pi * math.sqrt(a**3 / MU_SUN))
    # N revolutions: the flight time exceeds N periods (and falls short of N + 1)
    for n in range(1, (len(sols) - 1) // 2 + 1):
        for period in periods[2 * n - 1:2 * n + 1]:
            assert n * period < tof < (n + 1) * period
    assert len(lambert(MU_SUN, r1, r2, tof, revolutions=0)) == 1


def test_bad_lambert_input_is_refused():
    with pytest.raises(ValueError, match="collinear"):
        lambert(MU_SUN, [AU, 0, 0], [2 * AU, 0, 0], 1e7)
    with pytest.raises(ValueError, match="time of flight"):
        lambert(MU_SUN, [AU, 0, 0], [0, AU, 0], -1.0)


# -- B-plane ------------------------------------------------------------------------------
def _rotation(inc, raan, argp):
    def rz(a):
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])

    def rx(a):
        return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    return rz(raan) @ rx(inc) @ rz(argp)


def _conic_state(mu, a, e, inc, raan, argp, nu):
    p = a * (1 - e * e)
    rot = _rotation(inc, raan, argp)
    r = p / (1 + e * math.cos(nu)) * np.array([math.cos(nu), math.sin(nu), 0.0])
    v = math.sqrt(mu / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0])
    return rot @ r, rot @ v, rot


MU_MOON = 4.9028e12  # m^3/s^2


@pytest.mark.parametrize("inc_deg", [0.0, 30.0, 89.0, 150.0])
def test_bplane_of_a_hyperbola_built_from_its_elements(inc_deg):
    a, e = -2.5e6, 1.8  # m: v_inf = sqrt(mu / |a|) = 1.4 km/s
    inc, raan, argp = math.radians(inc_deg), 0.7, 1.1
    nu_inf = math.acos(-1 / e)
    r, v, rot = _conic_state(MU_MOON, a, e, inc, raan, argp, -0.8 * nu_inf)  # approaching
    b = bplane(MU_MOON, r, v)
    b_semi_minor = abs(a) * math.sqrt(e * e - 1)
    assert b.hyperbolic and abs(b.eccentricity - e) < 1e-12
    assert abs(b.b_mag - b_semi_minor) < 1e-6  # m
    assert abs(b.periapsis - abs(a) * (e - 1)) < 1e-6
    assert abs(b.c3 - MU_MOON / abs(a)) < 1e-6  # m^2/s^2
    assert abs(b.b @ b.s) < 1e-6 and abs(b.s @ b.t) < 1e-12
    # by definition B points from the centre to the asymptote: far back on the approach leg
    # (true anomaly a hair past -nu_inf) the state's offset from the S line tends to B
    far, _, _ = _conic_state(MU_MOON, a, e, inc, raan, argp, -nu_inf + 1e-7)
    offset = far - (far @ b.s) * b.s
    assert np.linalg.norm(offset - b.b) < 1e-4 * b_semi_minor
    # B.T = b cos(i) / |S x k| (B = b S x h-hat and S . h = 0)
    s_k = math.sqrt(1 - b.s[2] ** 2)
    assert abs(b.b_t - b_semi_minor * math.cos(inc) / s_k) < 1e-6 * b_semi_minor
    if inc_deg == 0.0:
        assert abs(b.b_r) < 1e-6 and b.b_t > 0  # prograde equatorial: B along +T


def test_bplane_departure_and_ellipse():
    a, e = -2.5e6, 1.8
    nu_inf = math.acos(-1 / e)
    r, v, _ = _conic_state(MU_MOON, a, e, 0.4, 0.2, 0.3, 0.5 * nu_inf)  # leaving
    b = bplane(MU_MOON, r, v)
    far, _, _ = _conic_state(MU_MOON, a, e, 0.4, 0.2, 0.3, nu_inf - 1e-7)
    assert far @ b.s > 0  # S is the outgoing asymptote's direction
    assert np.linalg.norm(far - (far @ b.s) * b.s - b.b) < 1e-4 * b.b_mag
    # elliptic (BVE): S along the periapsis, B = p Q
    r, v, rot = _conic_state(MU_MOON, 3.0e6, 0.3, 0.4, 0.2, 0.3, 1.0)
    b = bplane(MU_MOON, r, v)
    assert not b.hyperbolic
    assert np.allclose(b.s, rot @ np.array([1.0, 0, 0]), atol=1e-12)
    assert abs(b.b_mag - 3.0e6 * (1 - 0.09)) < 1e-6


def test_bplane_refuses_undefined_geometry():
    with pytest.raises(ValueError, match="rectilinear"):
        bplane(MU_MOON, [1e7, 0, 0], [-2000.0, 0, 0])
    r, v, _ = _conic_state(MU_MOON, -2.5e6, 1.8, math.pi / 2, 0.0, 0.0, -1.0)
    # an asymptote along the pole: only when S is exactly along k; use that S as the pole
    s = bplane(MU_MOON, r, v).s
    with pytest.raises(ValueError, match="pole"):
        bplane(MU_MOON, r, v, pole=s)
