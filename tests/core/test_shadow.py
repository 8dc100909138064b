"""Shadows (MAESTRO's SHADOW and SHORB2): the quartic's crossings on a conic against brute
force along the conic (the region of 20 000 points, each change bisected to 1e-13 rad), and
the visible fraction of the Sun against the cones it must agree with."""

import math

import numpy as np
import pytest

from workbench import shadow as sh

R_EARTH, R_MOON = 6.378137e6, 1.7374e6
AU = 1.495978707e11


def _frame(inc, raan, argp):
    def rz(a):
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])

    def rx(a):
        return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    m = rz(raan) @ rx(inc) @ rz(argp)
    return m[:, 0], m[:, 1]


def brute_force(p, e, P, Q, r_sun, radius, n=20000):
    """Every change of region along the conic, bisected."""
    def at(nu):
        r = p / (1 + e * math.cos(nu)) * (math.cos(nu) * P + math.sin(nu) * Q)
        return sh.region(r, r_sun, radius)
    rank = {sh.SUNLIT: 0, sh.PENUMBRA: 1, sh.UMBRA: 2}
    nus = np.linspace(-math.pi, math.pi, n + 1)
    states = [at(nu) for nu in nus]
    out = []
    for k in range(n):
        a, b = states[k], states[k + 1]
        if a == b:
            continue
        lo, hi = nus[k], nus[k + 1]
        while hi - lo > 1e-13:
            mid = 0.5 * (lo + hi)
            if at(mid) == a:
                lo = mid
            else:
                hi = mid
        deeper = rank[b] > rank[a]
        kind = sh.UMBRA if sh.UMBRA in (a, b) else sh.PENUMBRA
        out.append((0.5 * (lo + hi), kind, deeper))
    return out


CASES = {
    "leo-sun-in-plane": (R_EARTH + 4.0e5, 0.0, 0.9, 0.0, 0.0, np.array([AU, 0, 0]), R_EARTH),
    "leo-sun-high": (R_EARTH + 4.0e5, 0.001, 0.9, 0.3, 0.5, np.array([AU * 0.6, 0, AU * 0.8]), R_EARTH),
    "gto": (2 * 6.6e6 * 42164e3 / (6.6e6 + 42164e3), (42164e3 - 6.6e6) / (42164e3 + 6.6e6), 0.4, 1.0, 2.0,
            np.array([0.3, -0.9, 0.2]) * AU, R_EARTH),
    "lunar-2838km": (2.838e6 * (1 - 0.05**2), 0.05, 1.2, 0.2, -0.7, None, R_MOON),
    "hyperbola": (9.0e6, 1.4, 0.3, 0.0, 0.0, np.array([-AU, -0.1 * AU, 0.02 * AU]), R_EARTH),
}


@pytest.mark.parametrize("name", list(CASES))
def test_quartic_crossings_equal_brute_force(name):
    p, e, inc, raan, argp, r_sun, radius = CASES[name]
    P, Q = _frame(inc, raan, argp)
    if r_sun is None:  # the Sun 30 deg from the line of apsides, 5 deg above the plane
        W = np.cross(P, Q)
        r_sun = -AU * (math.cos(0.087) * (math.cos(0.52) * P + math.sin(0.52) * Q) + math.sin(0.087) * W)
    quartic = sh.orbit_shadow(p, e, P, Q, r_sun, radius)
    brute = brute_force(p, e, P, Q, r_sun, radius)
    if e >= 1.0:  # the brute force also walks beyond the asymptotes; keep the real branch
        lim = math.acos(-1 / e)
        brute = [b for b in brute if abs(b[0]) < lim]
    assert len(quartic) == len(brute) > 0, (quartic, brute)
    for c, (nu, kind, deeper) in zip(quartic, brute):
        assert abs(math.remainder(c.true_anomaly - nu, 2 * math.pi)) < 1e-12  # rad (measured: 3.6e-14 at most)
        assert c.kind == kind
        assert c.entry == deeper


def test_no_shadow_when_the_orbit_passes_above_the_cone():
    # a polar LEO with the Sun along its normal: always sunlit (the dawn-dusk orbit)
    P, Q = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    assert sh.orbit_shadow(R_EARTH + 7e5, 0.0, P, Q, np.array([0, 0, AU]), R_EARTH) == []


def test_umbra_duration_against_the_cylinder():
    """Sun in the plane of a circular 400 km orbit: the umbra arc is a little shorter than the
    cylindrical shadow's 2 asin(R / r) (the umbra narrows behind the Earth), the penumbra a
    little longer. Measured: umbra 35.972 min, cylinder 36.108 min, penumbra 36.246 min; each
    penumbral band 8.2 s."""
    r = R_EARTH + 4.0e5
    P, Q = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    cr = sh.orbit_shadow(r, 0.0, P, Q, np.array([AU, 0, 0]), R_EARTH)
    n = math.sqrt(3.986004418e14 / r**3)

    def arc(kind):
        entry = next(c.true_anomaly for c in cr if c.kind == kind and c.entry)
        exit_ = next(c.true_anomaly for c in cr if c.kind == kind and not c.entry)
        return (exit_ - entry) % (2 * math.pi)
    arc_u, arc_p = arc(sh.UMBRA), arc(sh.PENUMBRA)
    cylinder = 2 * math.asin(R_EARTH / r)
    assert arc_u < cylinder < arc_p
    band = (arc_p - arc_u) / 2 / n
    assert 5.0 < band < 12.0  # s


def test_sunlit_fraction_follows_the_cones():
    r_sun = np.array([AU, 0, 0])
    u = np.array([1.0, 0, 0])
    x = 1.0e6  # m behind the Earth
    su = (sh.R_SUN - R_EARTH) / AU
    sp = (sh.R_SUN + R_EARTH) / AU
    y_umbra = (R_EARTH - x * su) / math.sqrt(1 - su * su)  # on the umbra's surface
    y_pen = (R_EARTH + x * sp) / math.sqrt(1 - sp * sp)  # on the penumbra's surface
    frac = [sh.sunlit_fraction(-x * u + np.array([0, y, 0]), r_sun, R_EARTH)
            for y in np.linspace(y_umbra - 1.0, y_pen + 1.0, 50)]
    assert frac[0] == 0.0 and frac[-1] == 1.0
    assert all(b >= a for a, b in zip(frac, frac[1:]))  # monotone across the penumbra
    mid = -x * u + np.array([0, 0.5 * (y_umbra + y_pen), 0])
    assert sh.region(mid, r_sun, R_EARTH) == sh.PENUMBRA and 0.3 < sh.sunlit_fraction(mid, r_sun, R_EARTH) < 0.7
    # just inside and outside each surface (1 m)
    assert sh.sunlit_fraction(-x * u + np.array([0, y_umbra - 1.0, 0]), r_sun, R_EARTH) == 0.0
    assert sh.sunlit_fraction(-x * u + np.array([0, y_pen + 1.0, 0]), r_sun, R_EARTH) == 1.0
    assert sh.sunlit_fraction(-x * u + np.array([0, y_pen - 1.0, 0]), r_sun, R_EARTH) < 1.0
