"""Post-injection trim (MAESTRO mode 7): the optimal two-impulse 180-degree transfer (TRIM2,
TWOPIT) and the Hohmann strategy (TRIM), against the manual's rule of thumb (l. 8553), the
coplanar Hohmann transfer, a direct numerical minimization of the two impulses, and a flight
of the transfer by scipy's DOP853."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize

from workbench import trim
from workbench.astro import state_from_elements

MU_MOON = 4.9028e12  # m^3/s^2 (4902.8 km^3/s^2, MAESTRO's lunar constant)
R_D = 2.838e6  # m: the RAE-B mission's 2838 km orbit


def test_rule_of_thumb_22_94_m_s_per_degree():
    """l. 8553: a plane change on the 2838 km circle costs sqrt(mu / r_d) di = 22.94 m/s per
    degree; both strategies give it for a one-degree change of a circular orbit."""
    inc = math.radians(30.0)
    t = trim.two_impulse(MU_MOON, R_D, 0.0, inc, 0.3, 0.0, R_D, inc + math.radians(1.0))
    h = trim.hohmann(MU_MOON, R_D, 0.0, inc, 0.0, R_D, inc + math.radians(1.0))
    assert abs(t.total - 22.94) < 0.005  # m/s (exact: 2 v sin(0.5 deg) = 22.9378)
    assert abs(h.total - 22.94) < 0.005
    assert abs(h.dv1) < 1e-9 and abs(h.dv2) < 1e-9


def test_coplanar_limit_is_the_hohmann_transfer():
    """No plane change: from a 1900 x 5000 km ellipse to the 2838 km circle, the best 180-degree
    transfer starts at apoapsis and is the Hohmann transfer."""
    r_p, r_a = 1.9e6, 5.0e6
    e = (r_a - r_p) / (r_a + r_p)
    p = r_p * (1 + e)
    inc = math.radians(40.0)
    t = trim.two_impulse(MU_MOON, p, e, inc, 0.7, 1.2, R_D, inc)
    h = trim.hohmann(MU_MOON, p, e, inc, 1.2, R_D, inc)
    assert abs(t.total - h.total) < 1e-6  # m/s
    assert abs(abs(t.true_anomaly) - math.pi) < 1e-4  # rad: at apoapsis
    assert h.dv_plane == 0.0


def _flight_to_opposite(r1, v, rhat):
    """Fly the transfer conic from r1 until it is opposite r-hat (DOP853, rtol 1e-12)."""
    h = np.cross(r1, v)
    side = np.cross(h / np.linalg.norm(h), rhat)

    def f(_, y):
        return np.concatenate([y[3:], -MU_MOON * y[:3] / np.linalg.norm(y[:3]) ** 3])

    def opposite(_, y):
        return y[:3] @ side
    opposite.terminal, opposite.direction = True, -1
    sol = solve_ivp(f, (0, 1e6), np.concatenate([r1, v]), method="DOP853", rtol=1e-12, atol=1e-6,
                    events=opposite)
    return sol.y_events[0][0][:3], sol.y_events[0][0][3:]


@pytest.fixture(scope="module")
def inclined():
    """A 2000 x 4000 km orbit at 25 deg to the 2838 km circle at 35 deg (10 deg of plane change)."""
    r_p, r_a = 2.0e6, 4.0e6
    e = (r_a - r_p) / (r_a + r_p)
    return dict(p=r_p * (1 + e), e=e, inc=math.radians(25.0), raan=0.4, argp=0.9, inc_d=math.radians(35.0))


def test_the_transfer_flies_to_the_circular_orbit(inclined):
    o = inclined
    t = trim.two_impulse(MU_MOON, o["p"], o["e"], o["inc"], o["raan"], o["argp"], R_D, o["inc_d"])
    r2, v2 = _flight_to_opposite(t.r1, t.v1 + t.dv1, t.r1 / np.linalg.norm(t.r1))
    assert np.linalg.norm(r2 - t.r2) < 1.0  # m
    assert np.linalg.norm(v2 + t.dv2 - t.v2_final) < 1e-5  # m/s
    hf = np.cross(t.r2, t.v2_final)
    assert abs(np.linalg.norm(t.r2) - R_D) < 1e-6
    assert abs(np.linalg.norm(t.v2_final) - math.sqrt(MU_MOON / R_D)) < 1e-9  # circular
    assert abs(math.acos(hf[2] / np.linalg.norm(hf)) - o["inc_d"]) < 1e-9  # rad
    h = trim.hohmann(MU_MOON, o["p"], o["e"], o["inc"], o["argp"], R_D, o["inc_d"])
    assert t.total < h.total  # sharing the plane change between the impulses pays: 322.49 against 399.39 m/s


def test_sun_optimum_against_a_direct_minimization(inclined):
    """The same two-impulse 180-degree problem minimized directly: the impulses as vectors from
    (true anomaly, transfer-plane angle, radial speed), Nelder-Mead from 24 starts."""
    o = inclined
    t = trim.two_impulse(MU_MOON, o["p"], o["e"], o["inc"], o["raan"], o["argp"], R_D, o["inc_d"])

    def total(x, which):
        nu, w, v_rt = x
        r1, v1 = state_from_elements(MU_MOON, (o["p"], o["e"], o["inc"], o["raan"], o["argp"], nu))
        rn = np.linalg.norm(r1)
        rhat = r1 / rn
        h = np.cross(r1, v1)
        h /= np.linalg.norm(h)
        that = np.cross(h, rhat)
        sig = trim.final_planes(rhat, h, o["inc_d"])
        if len(sig) <= which:
            return 1e9
        p_t = 2 * rn * R_D / (rn + R_D)
        h_t = math.cos(w) * h - math.sin(w) * that
        h_d = math.cos(sig[which]) * h - math.sin(sig[which]) * that
        vt1 = v_rt * rhat + math.sqrt(MU_MOON * p_t) / rn * np.cross(h_t, rhat)
        vt2 = v_rt * rhat + math.sqrt(MU_MOON * p_t) / R_D * np.cross(h_t, -rhat)
        vf = math.sqrt(MU_MOON / R_D) * np.cross(h_d, -rhat)
        return np.linalg.norm(vt1 - v1) + np.linalg.norm(vf - vt2)

    rng = np.random.default_rng(3)
    best = math.inf
    for _ in range(12):
        x0 = [rng.uniform(-math.pi, math.pi), rng.uniform(-0.5, 0.5), rng.uniform(-100, 100)]
        for which in (0, 1):
            res = minimize(total, x0, args=(which,), method="Nelder-Mead",
                           options={"xatol": 1e-10, "fatol": 1e-10, "maxiter": 4000})
            best = min(best, res.fun)
    # measured: 322.489229076 m/s both ways (they differ in the 13th digit)
    assert t.total <= best + 1e-6  # m/s: Sun's optimum is not beaten
    assert best <= t.total + 1e-6  # and the direct search finds the same optimum


def test_steep_orbit_to_a_low_inclination_and_bad_input():
    """From 80 deg to 10 deg only the points within 10 deg of latitude of the equator lie in a
    10-degree plane (the final plane holds r-hat): the optimum is found among them."""
    t = trim.two_impulse(MU_MOON, R_D, 0.0, math.radians(80.0), 0.0, 0.0, R_D, math.radians(10.0))
    latitude = math.asin(t.r1[2] / np.linalg.norm(t.r1))
    assert abs(latitude) <= math.radians(10.0) + 1e-9
    assert abs(t.total - 2 * math.sqrt(MU_MOON / R_D) * math.sin(math.radians(35.0))) < 1e-3  # at the node
    with pytest.raises(ValueError, match="ellipse"):
        trim.two_impulse(MU_MOON, R_D, 1.2, 0.1, 0.0, 0.0, R_D, 0.2)
