"""workbench.astro: Kepler's problem on every conic and the element sets both ways.

References: an independent integration of the two-body problem with scipy's DOP853 at
rtol 1e-12 (so the comparisons hold to about 1e-9 of the orbit's size), the conservation
of energy and angular momentum, composition of propagations, and the round trip through
the elements including MAESTRO's singular cases (ORBIT, CR-132910 l. 5950-6040).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from workbench import astro

MU = 3.986004418e14  # m^3/s^2, Earth
R0 = 7.0e6


def _twobody(mu, r0, v0, dt):
    def f(t, s):
        r = s[:3]
        return np.concatenate([s[3:], -mu * r / np.linalg.norm(r) ** 3])
    sol = solve_ivp(f, (0.0, dt), np.concatenate([r0, v0]), method="DOP853", rtol=1e-12, atol=1e-6)
    return sol.y[:3, -1], sol.y[3:, -1]


# name, r0 (m), v0 (m/s), dt (s): an ellipse, a parabola, hyperbolas, near-parabolic and
# circular orbits, backwards in time
_V = math.sqrt(MU / R0)
CASES = [
    ("ellipse", [R0, 1.0e6, -2.0e5], [-800.0, 0.9 * _V, 2500.0], 20000.0),
    ("ellipse-back", [R0, 1.0e6, -2.0e5], [-800.0, 0.9 * _V, 2500.0], -15000.0),
    ("circular", [R0, 0.0, 0.0], [0.0, _V * math.cos(0.3), _V * math.sin(0.3)], 9000.0),
    ("parabola", [R0, 0.0, 0.0], [0.0, math.sqrt(2.0) * _V, 0.0], 30000.0),
    ("near-parabolic", [R0, 0.0, 0.0], [0.0, 0.99999 * math.sqrt(2.0) * _V, 10.0], 40000.0),
    ("hyperbola", [R0, -2.0e6, 3.0e5], [1200.0, 1.6 * _V, -400.0], 50000.0),
    ("hyperbola-back", [R0, -2.0e6, 3.0e5], [1200.0, 1.6 * _V, -400.0], -6000.0),
    ("radial-ish", [R0, 0.0, 0.0], [8000.0, 300.0, 0.0], 3000.0),
]


@pytest.mark.parametrize("name,r0,v0,dt", CASES, ids=[c[0] for c in CASES])
def test_kepler_against_integration(name, r0, v0, dt):
    r0, v0 = np.array(r0), np.array(v0)
    r, v = astro.kepler(MU, r0, v0, dt)
    ri, vi = _twobody(MU, r0, v0, dt)
    scale = np.linalg.norm(ri)
    # DOP853 at rtol 1e-12: measured 2.1e-5 to 4.0e-5 m on the ellipses (7e6 m), 1.2e-3 m on
    # the parabola at 1.1e8 m, 3.0e-4 m on the hyperbola at 3.4e8 m (all <= 1.3e-11 relative);
    # velocities 5e-9 to 5e-8 m/s
    assert np.linalg.norm(r - ri) < 1e-9 * scale, np.linalg.norm(r - ri)
    assert np.linalg.norm(v - vi) < 1e-9 * np.linalg.norm(vi)
    # energy and angular momentum conserved to rounding: 1e-12 relative
    e0, e1 = astro.energy(MU, r0, v0), astro.energy(MU, r, v)
    assert abs(e1 - e0) <= 1e-11 * MU / R0
    h0, h1 = astro.angular_momentum(r0, v0), astro.angular_momentum(r, v)
    assert np.linalg.norm(h1 - h0) <= 1e-12 * np.linalg.norm(h0)


@pytest.mark.parametrize("name,r0,v0,dt", CASES, ids=[c[0] for c in CASES])
def test_kepler_composes(name, r0, v0, dt):
    """kepler(dt1) then kepler(dt2) is kepler(dt1 + dt2), and back to the start: 1e-6 m plus
    the rounding of the far state, 2e-14 of its distance (the hyperbola, out to 3.4e8 m and
    back: measured 3.1e-6 m, 3.9e-9 m/s)."""
    r0, v0 = np.array(r0), np.array(v0)
    r1, v1 = astro.kepler(MU, r0, v0, 0.4 * dt)
    r2, v2 = astro.kepler(MU, r1, v1, 0.6 * dt)
    r, v = astro.kepler(MU, r0, v0, dt)
    assert np.linalg.norm(r2 - r) < 1e-6 and np.linalg.norm(v2 - v) < 1e-9
    rb, vb = astro.kepler(MU, r, v, -dt)
    assert np.linalg.norm(rb - r0) < 1e-6 + 2e-14 * np.linalg.norm(r)
    assert np.linalg.norm(vb - v0) < 1e-9 + 1e-12 * np.linalg.norm(v0)


def test_kepler_many_revolutions_and_arrays():
    """1000 revolutions of an ellipse come back to the start (1e-4 m: the period's rounding),
    and an array of times gives the same states as one call each."""
    r0, v0 = np.array([R0, 0.0, 1.0e5]), np.array([0.0, 1.1 * _V, 300.0])
    el = astro.elements(MU, r0, v0)
    P = astro.period(MU, el)
    r, v = astro.kepler(MU, r0, v0, 1000 * P)
    assert np.linalg.norm(r - r0) < 1e-4 * 1000 and np.linalg.norm(v - v0) < 1e-7 * 1000
    ts = np.array([[0.0, 100.0], [-5000.0, 3.3e4]])
    rs, vs = astro.kepler(MU, r0, v0, ts)
    assert rs.shape == (2, 2, 3)
    for idx in np.ndindex(ts.shape):
        r1, v1 = astro.kepler(MU, r0, v0, ts[idx])
        assert np.array_equal(rs[idx], r1) and np.array_equal(vs[idx], v1)


ELEMENT_CASES = [
    # p (m), e, inc, raan, argp, nu
    (8.0e6, 0.1, 0.5, 1.0, 2.0, 0.7),
    (8.0e6, 0.7, 2.5, 4.0, 0.3, 3.0),  # retrograde
    (8.0e6, 0.0, 0.5, 1.0, 0.0, 2.2),  # circular: argp = 0, nu = argument of latitude
    (8.0e6, 0.2, 0.0, 0.0, 1.2, 0.4),  # equatorial: raan = 0, argp = longitude of pericentre
    (8.0e6, 0.2, math.pi, 0.0, 1.2, 0.4),  # equatorial retrograde
    (8.0e6, 0.0, 0.0, 0.0, 0.0, 5.0),  # circular equatorial: nu = true longitude
    (1.4e7, 1.0, 0.8, 3.0, 1.0, 1.5),  # parabola
    (1.4e7, 1.0, 0.8, 3.0, 1.0, -2.0),  # parabola, before pericentre
    (9.0e6, 2.5, 1.2, 0.2, 5.0, 1.0),  # hyperbola
    (9.0e6, 2.5, 1.2, 0.2, 5.0, -1.1),  # hyperbola, incoming
]


def _angle_diff(a, b):
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


@pytest.mark.parametrize("el", ELEMENT_CASES)
def test_elements_round_trip(el):
    r, v = astro.state_from_elements(MU, el)
    out = astro.elements(MU, r, v)
    assert out.p == pytest.approx(el[0], rel=1e-12)
    assert abs(out.e - el[1]) < 1e-12
    assert abs(out.inc - el[2]) < 1e-12 or (el[2] == 0.0 and out.inc < 1e-12)
    for got, want in zip(out[3:], el[3:]):
        assert _angle_diff(got, want) < 1e-11, (out, el)
    r2, v2 = astro.state_from_elements(MU, out)
    assert np.linalg.norm(r2 - r) < 1e-8 * np.linalg.norm(r)
    assert np.linalg.norm(v2 - v) < 1e-8 * np.linalg.norm(v)
    # energy: -mu (1 - e^2)/(2 p), the vis-viva integral
    assert astro.energy(MU, r, v) == pytest.approx(-MU * (1 - el[1] ** 2) / (2 * el[0]), rel=1e-11, abs=1e-4)


def test_elements_against_nbody_transformation():
    """The NBODY transformation of workbench.kernels.elements (eqs. (115)-(118), another
    derivation) gives the same state, to 1e-6 m."""
    from workbench.kernels import elements as nb

    e, w, node, inc, p = 0.3, 0.4, 1.1, 0.6, 9.0e6
    M = 2.0
    nu = astro.true_from_mean(e, M)
    r, v = astro.state_from_elements(MU, (p, e, inc, node, w, nu))
    s = np.array(nb.to_cartesian(e, w, node, inc, M, p, MU))
    assert np.linalg.norm(s[:3] - r) < 1e-6 and np.linalg.norm(s[3:] - v) < 1e-9


@pytest.mark.parametrize("e", [0.0, 0.3, 0.95, 1.0, 1.5, 4.0])
def test_anomalies_round_trip(e):
    lim = 0.95 * math.acos(-1.0 / e) if e > 1 else 3.0  # inside a hyperbola's asymptotes
    for nu in np.linspace(-lim, lim, 13):
        M = astro.mean_from_true(e, nu)
        assert _angle_diff(astro.true_from_mean(e, M), nu) < 1e-11


def test_mean_anomaly_advances_at_the_mean_motion():
    """Kepler's third law through kepler(): M(t) - M(0) = n t on an ellipse and a hyperbola,
    and Barker's equation sqrt(mu/p^3) t on a parabola (1e-10 rad)."""
    for el in [(8.0e6, 0.4, 0.3, 0.2, 0.1, 0.5), (9.0e6, 1.8, 0.3, 0.2, 0.1, -0.5), (9.0e6, 1.0, 0.3, 0.2, 0.1, -0.5)]:
        r0, v0 = astro.state_from_elements(MU, el)
        dt = 3000.0
        r, v = astro.kepler(MU, r0, v0, dt)
        e1 = astro.elements(MU, r, v)
        e0 = astro.Elements(*el)
        p, e = el[0], el[1]
        # Barker on the parabola: d(D + D^3/3)/dt = 2 sqrt(mu/p^3)
        n = math.sqrt(MU * abs(1 - e * e) ** 3 / p ** 3) if e != 1 else 2.0 * math.sqrt(MU / p ** 3)
        # the propagated parabola's e is 1 to rounding: its M is Barker's, not Kepler's
        dM = astro.mean_from_true(e, e1.nu) - astro.mean_from_true(e, e0.nu)
        assert dM == pytest.approx(n * dt, abs=1e-10)


def test_bad_input_messages():
    with pytest.raises(ValueError, match="beyond the asymptote"):
        astro.state_from_elements(MU, (9.0e6, 2.0, 0.0, 0.0, 0.0, 2.5))
    with pytest.raises(ValueError, match="r0: expected a 3-vector"):
        astro.kepler(MU, [1.0, 2.0], [0.0, 0.0, 1.0], 1.0)
    with pytest.raises(ValueError, match="parabola"):
        astro.Elements.from_a(1.0, 1.0, 0, 0, 0, 0)
    assert astro.Elements.from_a(1.0e7, 0.5, 0, 0, 0, 0).a == pytest.approx(1.0e7)
