"""Orbit elements: the transformations of eqs. (113)-(125) both ways and the Gauss rates of
eqs. (109)-(112) against the derivative of the elements along the Cartesian flow."""

import numpy as np
import pytest

from workbench.constants import mu_of
from workbench.kernels import elements as E

MU = mu_of("sun")


def _state(speed_factor, seed):
    rng = np.random.default_rng(seed)
    r = 1.5e11 * (1 + 0.3 * rng.random())
    vc = np.sqrt(MU / r) * speed_factor
    u = rng.normal(size=3)
    u /= np.linalg.norm(u)
    w = np.cross(u, rng.normal(size=3))
    w /= np.linalg.norm(w)
    return np.r_[r * u, vc * (0.3 * u + w)]


@pytest.mark.parametrize("factor", [0.7, 1.05, 1.6])  # ellipse, near circle, hyperbola
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_round_trip(factor, seed):
    s = _state(factor, seed)
    el = E.from_cartesian(*s, MU)
    back = np.array(E.to_cartesian(*el, MU))
    assert np.abs(back[:3] - s[:3]).max() < 1e-12 * np.linalg.norm(s[:3]) * 10  # m
    assert np.abs(back[3:] - s[3:]).max() < 1e-11 * np.linalg.norm(s[3:])


def test_a_known_orbit():
    """r_p = p/(1+e) at M = 0 along the line of the node rotated by omega (eqs. (115), (116))."""
    e, w, node, inc, p = 0.2, 0.3, 1.1, 0.4, 1.2e11
    x, y, z, vx, vy, vz = E.to_cartesian(e, w, node, inc, 0.0, p, MU)
    assert np.hypot(np.hypot(x, y), z) == pytest.approx(p / (1 + e), rel=1e-15)
    assert np.sqrt(vx * vx + vy * vy + vz * vz) == pytest.approx(np.sqrt(MU / p) * (1 + e), rel=1e-14)


@pytest.mark.parametrize("factor", [0.8, 1.1, 1.7])
def test_gauss_rates_against_the_cartesian_flow(factor):
    """The perturbation part of eq. (109): (elements(Phi_h(y)) - elements(Phi_-h(y)))/2h along
    an RK4 flow with a constant perturbing acceleration, 1e-6 of each rate."""
    s = _state(factor, 7)
    a = np.array([2e-4, -3e-4, 1e-4])

    def flow(y, h, a):
        def f(y):
            return np.r_[y[3:], -MU * y[:3] / np.linalg.norm(y[:3]) ** 3 + a]
        k1 = f(y); k2 = f(y + h / 2 * k1); k3 = f(y + h / 2 * k2); k4 = f(y + h * k3)  # noqa: E702
        return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    def derivative(a, h=10.0):
        return (np.array(E.from_cartesian(*flow(s, h, a), MU)) - np.array(E.from_cartesian(*flow(s, -h, a), MU))) / (2 * h)

    el = E.from_cartesian(*s, MU)
    got = np.array(E.rates(*el, s[0], s[1], s[2], *a, MU)) - np.array(E.rates(*el, s[0], s[1], s[2], 0, 0, 0, MU))
    want = derivative(a) - derivative(np.zeros(3))
    assert np.allclose(got, want, rtol=1e-6, atol=0)
    # and the unperturbed mean anomaly runs at the mean motion of eq. (111)
    n = np.sqrt(MU * abs(1 - el[0] ** 2) ** 3 / el[5] ** 3)
    assert derivative(np.zeros(3))[4] == pytest.approx(n, rel=1e-8)


def test_margin_sees_each_trouble():
    s = _state(1.0, 4)
    el = list(E.from_cartesian(*s, MU))
    for change, key in (({0: 1e-4}, "e = 0"), ({3: 1e-4}, "i = 0"), ({0: 1.001}, "e = 1")):
        bad = list(el)
        for k, v in change.items():
            bad[k] = v
        c = E.to_cartesian(*bad, MU)
        assert E.margin(*c, MU, 1e-3, 1e-3, 0.01, 0.1) < 0, key
    assert E.margin(*E.to_cartesian(0.3, 0.2, 0.4, 0.5, 0.1, 1e11, MU), MU, 1e-3, 1e-3, 0.01, 0.1) > 0
    # a hyperbola far out along its asymptote
    far = E.to_cartesian(1.5, 0.2, 0.4, 0.5, 40.0, 1e11, MU)
    assert E.margin(*far, MU, 1e-3, 1e-3, 0.01, 0.1) < 0
