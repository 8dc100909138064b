"""Patched-conic pre-targeting (MAESTRO's JET) on a lunar transfer with the DE421 Moon:
the arrival hyperbola against a two-body flight of it, and the JET correction against
precise targeting of the integrated Earth-Moon flight (scipy's DOP853, the Moon from the
jpl-de plugin), as the manual describes its use (l. 3995-4000: a first guess that spares
the precise scheme its nonlinear measures)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

from workbench import guidance as gd
from workbench import pretarget as pt
from workbench.bplane import bplane
from workbench.lambert import lambert
from workbench.registry import default_registry

MU_E, MU_M = 3.986004418e14, 4.9028e12
R_SOI = 6.6e7  # m, the Moon's sphere of influence
R_P, INC = 2.838e6, math.radians(116.5)  # the RAE-B approach (PSID, l. 1175)


def _two_body(mu, r, v, t):
    def f(_, y):
        return np.concatenate([y[3:], -mu * y[:3] / np.linalg.norm(y[:3]) ** 3])
    sol = solve_ivp(f, (0, t), np.concatenate([r, v]), method="DOP853", rtol=1e-12, atol=1e-6)
    return sol.y[:3, -1], sol.y[3:, -1]


def test_arrival_hyperbola_reaches_its_closest_approach():
    V = np.array([-800.0, 300.0, 150.0])  # m/s at the sphere
    arr = pt.arrival(V, R_P, INC, R_SOI, MU_M)
    assert arr.inclination_reached
    S = V / np.linalg.norm(V)
    bh = arr.B / np.linalg.norm(arr.B)
    alpha = math.acos(1 / arr.eccentricity)
    p = np.linalg.norm(arr.B) ** 2 * arr.c3 / MU_M  # b^2 / |a|
    f = math.acos((p / R_SOI - 1) / arr.eccentricity)
    Ph, Qh = S * math.cos(alpha) + bh * math.sin(alpha), S * math.sin(alpha) - bh * math.cos(alpha)
    r = R_SOI * (math.cos(f) * Ph - math.sin(f) * Qh)
    assert np.linalg.norm(r - arr.P) < 1e-3  # m: the entry point is on that conic at -f
    v = math.sqrt(MU_M / p) * (math.sin(f) * Ph + (arr.eccentricity + math.cos(f)) * Qh)
    rp, vp = _two_body(MU_M, r, v, arr.tau)
    assert abs(np.linalg.norm(rp) - R_P) < 1.0  # m: closest approach after tau
    assert abs(rp @ vp) < 1e-3 * np.linalg.norm(rp) * np.linalg.norm(vp)
    h = np.cross(r, v)
    assert abs(math.acos(h[2] / np.linalg.norm(h)) - INC) < 1e-9
    b = bplane(MU_M, r, v)
    assert np.allclose(b.s, S, atol=1e-12) and np.allclose(b.b, arr.B, atol=1e-3)


class Transfer:
    """A translunar coast from a 300 km parking orbit toward the Moon of 2030-02-08."""

    def __init__(self):
        eph = default_registry().get("ephemerides", "jpl-de")(frame="icrf")
        self.t0 = 9.5e8  # s TDB past J2000 (2030-02-08)
        ts = np.arange(self.t0 - 86400, self.t0 + 8 * 86400, 600.0)
        xs = eph.state("moon", "earth", ts)
        self.moon = CubicHermiteSpline(ts, xs[:, :3], xs[:, 3:])  # 10-min knots: better than 1 m
        self.t_f = self.t0 + 3.2 * 86400
        xm = self.state(self.t_f)
        u = -xm[:3] / np.linalg.norm(xm[:3])
        r_leo = 6.678e6 * u + np.array([0, 0, 1e5])
        (v_leo, _), = lambert(MU_E, r_leo, xm[:3] + 2e7 * np.cross([0, 0, 1], u), 3.2 * 86400)[:1]
        sol = solve_ivp(self._rhs, (self.t0, self.t0 + 43200), np.concatenate([r_leo, v_leo]), args=(False,),
                        method="DOP853", rtol=1e-11, atol=1e-3)
        self.t1, self.r1, self.v1 = self.t0 + 43200, sol.y[:3, -1], sol.y[3:, -1]

    def state(self, t):
        return np.concatenate([self.moon(t), self.moon(t, 1)])

    def _rhs(self, t, y, moon_on=True):
        r = y[:3]
        a = -MU_E * r / np.dot(r, r) ** 1.5
        if moon_on:
            m = self.moon(t)
            d = r - m
            a = a - MU_M * d / np.dot(d, d) ** 1.5 - MU_M * m / np.dot(m, m) ** 1.5
        return np.concatenate([y[3:], a])

    def fly(self, dv):
        """(r_p, inclination, time) of closest approach of the Earth-Moon flight after ``dv``."""
        def ca(t, y):
            return (y[:3] - self.moon(t)) @ (y[3:] - self.moon(t, 1))
        ca.terminal, ca.direction = True, 1
        sol = solve_ivp(self._rhs, (self.t1, self.t1 + 5 * 86400), np.concatenate([self.r1, self.v1 + dv]),
                        method="DOP853", rtol=1e-11, atol=1e-3, events=ca)
        y, tc = sol.y_events[0][0], sol.t_events[0][0]
        d, w = y[:3] - self.moon(tc), y[3:] - self.moon(tc, 1)
        h = np.cross(d, w)
        return np.linalg.norm(d), math.acos(h[2] / np.linalg.norm(h)), tc

    def psi(self, dv):
        rp, inc, tc = self.fly(dv)
        return np.array([R_P - rp, (INC - inc) * 1e7, self.t_f - tc])  # m, 1e-7 rad ~ 0.3 m at r_p, s


@pytest.fixture(scope="module")
def transfer():
    return Transfer()


def test_jet_first_guess_against_precise_targeting(transfer):
    """Measured: the patched conics flown arrive at 2478 km, 4096 s (1.48 %) early; the 1.015
    stretch of the flight time (l. 4155) brings JET within 2.55 m/s of the precise 146.90 m/s
    (19.37 m/s without it); precise targeting from JET takes 3 trials, from zero 7 (to the
    other branch, the miss vector below the equator: JET's ``above=False`` finds that one,
    141.33 m/s, within 3.13 m/s)."""
    tr = transfer
    plain = pt.jet(MU_E, tr.r1, tr.v1, tr.t1, tr.t_f, tr.state, MU_M, R_SOI, R_P, INC)
    assert plain.iterations < 40 and abs(plain.history[-1] - plain.history[-2]) < 1e-3  # converged
    rp, inc, tc = tr.fly(plain.dv)
    assert abs(rp - R_P) < 5e5 and abs(inc - INC) < math.radians(6.0)
    assert 0 < tr.t_f - tc < 0.02 * (tr.t_f - tr.t0)  # the conics arrive early, as l. 4155 says
    tol = [1000.0, 100.0, 1.0]  # m; 1e-5 rad; s
    cold = gd.target(tr.psi, np.zeros(3), tol, "fixed-time-of-arrival", limit=50.0, trials=30)
    assert cold.converged
    for above in (True, False):
        guess = pt.jet(MU_E, tr.r1, tr.v1, tr.t1, tr.t_f, tr.state, MU_M, R_SOI, R_P, INC, launch=tr.t0,
                       time_factor=1.015, above=above)
        precise = gd.target(tr.psi, guess.dv, tol, "fixed-time-of-arrival", limit=50.0)
        assert precise.converged and precise.trials < cold.trials
        assert np.linalg.norm(guess.dv - precise.dv) < 5.0  # m/s
        if above:
            assert np.linalg.norm(plain.dv - precise.dv) < 25.0
        else:  # the branch the cold start found
            assert np.linalg.norm(precise.dv - cold.dv) < 0.01
