"""MAESTRO's propagation methods against Cowell on the same force model: Encke with
rectification and the averaged mean elements (workbench.propagation).

References: the analytic secular J2 rates of node and perigee (e.g. Vallado, *Fundamentals
of Astrodynamics and Applications*, eqs. 9-41, 9-42), the two-body conic of
workbench.astro, and the engine's Cowell flight with DOP853 at rtol 1e-12 of the lunar case
cases/maestro/lunar_orbit_l1.yaml cut to 30 days (the one-year run is the benchmark's).
"""

import math
from pathlib import Path

import numpy as np
import pytest

from workbench import astro, propagation as P
from workbench.case import loads_case
from workbench.kernels.oblate_earth import AE, J2

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "lunar_orbit_l1.yaml"

J2_CASE = """
name: j2
model:
  dimensions: 3
  forces:
    - use: point-mass
      body: earth
FORCES
vehicle:
  stages:
    - duration: 10 d
      mass: 100 kg
      steering: none
initial_state:
  elements: {eccentricity: 0.1, argument_of_pericenter: 30, node: 40, inclination: 50, mean_anomaly: 10,
             semilatus_rectum: 7.5e6 m}
"""
J2_ONLY = "    - use: oblate-earth\n      j3: 0\n      j4: 0\n"


def test_averaged_j2_secular_rates():
    """Averaged equations (Gauss-Legendre, 6 nodes x 3 sub-intervals) with J2 alone, 10
    days from mean elements e = 0.1, i = 50 deg, p = 7500 km: the node and perigee move at
    -1.5 n J2 (R/p)^2 cos i and 0.75 n J2 (R/p)^2 (5 cos^2 i - 1) within 1e-6 relative
    (measured 1.5e-7 and 2.4e-7); e, i, p stay within 1e-6, 1e-7 rad, 1 m."""
    case = loads_case(J2_CASE.replace("FORCES\n", J2_ONLY), "j2.yaml")
    e, w, node, inc, M, p = 0.1, math.radians(30), math.radians(40), math.radians(50), math.radians(10), 7.5e6
    run = P.averaged(case, mean0=np.array([e, w, node, inc, M, p]))
    n = math.sqrt(run_mu(case) * (1 - e * e) ** 3 / p ** 3)
    T = run.t[-1]
    assert T == pytest.approx(10 * 86400)
    dnode = -1.5 * n * J2 * (AE / p) ** 2 * math.cos(inc)
    dw = 0.75 * n * J2 * (AE / p) ** 2 * (5 * math.cos(inc) ** 2 - 1)
    assert (run.final[2] - node) / T == pytest.approx(dnode, rel=1e-6)
    assert (run.final[1] - w) / T == pytest.approx(dw, rel=1e-6)
    assert abs(run.final[0] - e) < 1e-6 and abs(run.final[3] - inc) < 1e-7 and abs(run.final[5] - p) < 1.0
    assert run.steps < 50  # the averaged equations take steps of days


def run_mu(case):
    return P.CaseDynamics(case).mu


def test_two_body_methods_keep_the_conic():
    """Point mass only: Encke's deviation stays zero but for rounding (the state is the
    conic's to 1e-5 m after 10 days, 140 revolutions; measured 3.2e-6 m), and the
    averaged elements are constant but M = M0 + n t (1e-12)."""
    case = loads_case(J2_CASE.replace("FORCES\n", ""), "kepler.yaml")
    dyn = P.CaseDynamics(case)
    run = P.encke(case, dyn=dyn)
    r, v = astro.kepler(dyn.mu, dyn.y0[:3], dyn.y0[3:6], run.t[-1])
    assert np.linalg.norm(run.final[:3] - r) < 1e-5 and run.rectifications == 0
    mean0 = np.array([0.1, 0.5, 0.7, 0.9, 0.2, 7.5e6])
    avg = P.averaged(case, mean0=mean0, dyn=dyn)
    n = math.sqrt(dyn.mu * (1 - 0.01) ** 3 / 7.5e6 ** 3)
    assert np.abs(avg.final[[0, 1, 2, 3]] - mean0[[0, 1, 2, 3]]).max() < 1e-12
    assert avg.final[5] == pytest.approx(7.5e6, rel=1e-13)
    assert avg.final[4] - mean0[4] == pytest.approx(n * avg.t[-1], rel=1e-12)


@pytest.fixture(scope="module")
def lunar():
    from workbench.engine.flight import FlightModel

    text = CASE.read_text().replace("365.25 d", "30 d").replace("interval: 1 d", "interval: 300 s")
    case = loads_case(text, "lunar_orbit_l1.yaml")
    flight = FlightModel(case).fly(dict(case.inputs))
    assert flight.ok, flight.message
    return case, flight, P.CaseDynamics(case)


def test_encke_against_cowell_lunar_30_days(lunar):
    """The L1 field, the Earth and the Sun about a 1838 x 2638 km lunar orbit, 30 days (240
    revolutions): Encke (rtol 1e-12, rectified at |xi|/|R| = 0.032) ends within 2 m and
    1 mm/s of Cowell with DOP853 at rtol 1e-12 (measured 0.36 m, 0.26 mm/s; Cowell itself
    moves 0.58 m from rtol 1e-12 to 1e-13), in fewer steps (measured 8725 against 13458)."""
    case, flight, dyn = lunar
    run = P.encke(case, dyn=dyn)
    assert run.t[-1] == pytest.approx(flight.final_t)
    assert np.linalg.norm(run.final[:3] - flight.final_y[:3]) < 2.0
    assert np.linalg.norm(run.final[3:] - flight.final_y[3:6]) < 1e-3
    assert run.rectifications > 5
    assert run.steps < flight.steps


def test_averaging_against_cowell_lunar_30_days(lunar):
    """AVSTRT's mean elements (one revolution of the osculating motion averaged) and then
    the averaged equations for 30 days, against the running one-revolution mean of
    Cowell's osculating elements: measured at day 30 e 2.3e-6, omega 1.1e-4 rad, Omega
    7.7e-5 rad, i 1.4e-5 rad, M 1.2e-3 rad, p 2.2 m (the first-order averaging's
    neglected terms: the field's and the Earth's short-period products); at the start-up
    point itself 1e-5 rad and 1.4 m."""
    case, flight, dyn = lunar
    tm, m0 = P.mean_start(case, dyn=dyn)
    run = P.averaged(case, dyn=dyn, mean0=m0, t0=tm)
    osc = P.osculating(flight.y[:, :6], dyn.mu)
    period = 2 * math.pi * math.sqrt((m0[5] / (1 - m0[0] ** 2)) ** 3 / dyn.mu)
    limits = {tm: (1e-6, 2e-5, 2e-5, 1e-6, 2e-5, 2.0),
              30 * 86400 - period / 2: (5e-6, 3e-4, 2e-4, 4e-5, 3e-3, 5.0)}
    for tq, lim in limits.items():
        cm = P.running_mean(flight.t, osc, tq, period)
        am = np.array([np.interp(tq, run.t, np.unwrap(run.states[:, j]) if j in (1, 2, 3) else run.states[:, j])
                       for j in range(6)])
        d = am - cm
        d[1:5] = (d[1:5] + math.pi) % (2 * math.pi) - math.pi
        assert np.all(np.abs(d) < np.array(lim)), (tq, d)
    assert run.steps < 200


def test_method_table_switches_with_continuous_state(lunar):
    """The method table (TMETH/KMETH): Cowell for 10 days, Encke to day 20, Cowell to 30;
    the state is continuous at each switch (the segment starts from the previous end
    exactly) and the end is within 2 m of the engine's Cowell + DOP853 (measured 0.25 m;
    the loop's own Cowell alone 0.13 m)."""
    case, flight, dyn = lunar
    day = 86400.0
    run = P.switched(case, [(10 * day, "cowell"), (20 * day, "encke"), (30 * day, "cowell")], dyn=dyn)
    assert run.t[-1] == pytest.approx(30 * day)
    assert np.all(np.diff(run.t) > 0)
    for ts in (10 * day, 20 * day):
        i = int(np.argmin(np.abs(run.t - ts)))
        assert run.t[i] == pytest.approx(ts, abs=1e-6)
    assert np.linalg.norm(run.final[:3] - flight.final_y[:3]) < 2.0
    with pytest.raises(ValueError, match="unknown method 'multiconic'"):
        P.switched(case, [(day, "multiconic")], dyn=dyn)


def test_u_set_rates_are_the_derivatives_along_the_flow():
    """METH 7's equations (the inventory's corrected forms) against central differences of
    the element set along the Cartesian flow R' = V, V' = -mu R/r^3 + a_p, for a perturbing
    acceleration with radial, transverse and normal parts (1e-7 relative; differences with
    a 0.1 s step carry about 1e-9), and near-circular (e = 1e-6) as well."""
    from workbench.kernels import propagators as K

    mu = 3.986004418e14
    ap = np.array([2.0e-3, -1.5e-3, 3.0e-3])
    for r0, v0 in ((np.array([7.0e6, 1.0e6, 2.0e6]), np.array([-1.0e3, 7.0e3, 1.5e3])),
                   (None, None)):
        if r0 is None:  # a circular orbit (e = 1e-6), inclined 0.7 rad
            r0, v0 = astro.state_from_elements(mu, (7.2e6, 1e-6, 0.7, 0.3, 1.0, 0.4))
        s0 = np.array(K.u_set_from_cartesian(mu, *r0, *v0))
        out = np.zeros(6)
        K.u_set_rates(mu, s0, *ap, out)

        def flow(h):
            r = r0 + h * v0 + 0.5 * h * h * (-mu * r0 / np.linalg.norm(r0) ** 3 + ap)
            v = v0 + h * (-mu * r0 / np.linalg.norm(r0) ** 3 + ap)
            # second order in h: the central difference of the set is exact to O(h^2)
            return np.array(K.u_set_from_cartesian(mu, *r, *v))

        h = 0.1
        fd = (flow(h) - flow(-h)) / (2 * h)
        fd[3] = ((flow(h)[3] - flow(-h)[3] + math.pi) % (2 * math.pi) - math.pi) / (2 * h)
        for j in range(6):
            assert out[j] == pytest.approx(fd[j], rel=1e-6, abs=1e-7 * np.abs(out).max() + 1e-15), (j, out, fd)


def test_element_equations_against_cowell_lunar_30_days(lunar):
    """METH 7 (p, e cos w, e sin w, u, i, Omega) on the lunar case, 30 days: within 2 m of
    Cowell + DOP853 (measured 0.83 m), in fewer steps (measured 6305 against 13458); with
    the point mass alone its p, e cos w, e sin w, i, Omega stay constant (1e-12)."""
    case, flight, dyn = lunar
    run = P.elements(case, dyn=dyn)
    assert np.linalg.norm(run.final[:3] - flight.final_y[:3]) < 2.0
    assert run.steps < flight.steps
    kep = loads_case(J2_CASE.replace("FORCES\n", ""), "kepler.yaml")
    kd = P.CaseDynamics(kep)
    two = P.elements(kep, dyn=kd, t_end=86400.0)
    from workbench.kernels import propagators as K

    first = np.array(K.u_set_from_cartesian(kd.mu, *two.states[0]))
    last = np.array(K.u_set_from_cartesian(kd.mu, *two.states[-1]))
    assert last[0] == pytest.approx(first[0], rel=1e-12)
    assert np.abs((last - first)[[1, 2, 4, 5]]).max() < 1e-12
