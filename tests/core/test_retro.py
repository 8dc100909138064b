"""Approach analysis (MAESTRO modes 1 and 2): the impulsive retro on the approach conic, the
finite burn integrated by DOP853, and their agreement for short burns."""

import math

import numpy as np
import pytest

from workbench import retro as rt

MU_MOON = 4.9028e12
R_P = 2.838e6  # m: the RAE-B approach
V_INF = 800.0  # m/s


@pytest.fixture(scope="module")
def approach():
    """Closest approach of an inclined approach hyperbola: r_ca along x, the velocity in the
    plane inclined 60 degrees to the equator."""
    v_p = math.sqrt(V_INF**2 + 2 * MU_MOON / R_P)
    inc = math.radians(60.0)
    r_ca = np.array([R_P, 0.0, 0.0])
    v_ca = v_p * np.array([0.0, math.cos(inc), math.sin(inc)])
    return r_ca, v_ca, v_p


def test_retro_dv_is_the_rocket_equation():
    dv, m_f, m_ar = rt.retro_dv(30.0, 300.0, 230.0, 280.0, 60.0)
    assert m_f == pytest.approx(300.0 * math.exp(-30.0 / (9.80665 * 230.0)), rel=1e-15)
    assert m_ar == pytest.approx(m_f - 60.0)
    assert dv == pytest.approx(9.80665 * 280.0 * math.log(m_f / m_ar), rel=1e-15)
    with pytest.raises(ValueError, match="retro fuel"):
        rt.retro_dv(30.0, 50.0, 230.0, 280.0, 60.0)


def test_anti_velocity_retro_at_closest_approach_circularizes(approach):
    """DELV = v_p - sqrt(mu / r_p) against the velocity at f = 0 leaves the circle of radius
    r_p: eccentricity 0 and no trim; the grid finds that trial, at its centre."""
    r_ca, v_ca, v_p = approach
    delv = v_p - math.sqrt(MU_MOON / R_P)
    ras, decs = rt.attitudes(0.0, 0.0, v_ca, 0.0, 0.0, 4, 4, cone=math.radians(4.0))
    firing = np.linspace(-0.2, 0.2, 5)
    grid = rt.impulsive(MU_MOON, r_ca, v_ca, delv, firing, ras, decs, R_P, math.radians(60.0), 200.0, 230.0, 280.0)
    assert grid.eccentricity.shape == (5, 5)
    assert grid.eccentricity[2, 2] < 1e-12
    assert grid.best.trim_dv < 1e-6 and grid.best.true_anomaly == 0.0  # m/s
    assert (grid.best.ra, grid.best.dec) == (ras[2], decs[2])
    off = [t for t in grid.trials if t.true_anomaly != 0.0 and t.orbit.captured]
    assert min(t.orbit.e for t in off) > 1e-4  # any other point leaves an ellipse


def test_finite_burn_approaches_the_impulse_for_short_burns(approach):
    r_ca, v_ca, v_p = approach
    delv = 700.0
    ras, decs = rt.attitudes(0.0, 0.0, v_ca, 0.0, 0.0, 2, 2, cone=math.radians(5.0))
    firing = [-0.1, 0.0, 0.15]
    imp = rt.impulsive(MU_MOON, r_ca, v_ca, delv, firing, ras, decs, R_P, math.radians(60.0), 200.0, 230.0, 280.0)
    gaps = {}
    for burn in (20.0, 2.0):  # RBURN's default 20 s, and a tenth of it
        fin = rt.finite(MU_MOON, r_ca, v_ca, delv, burn, firing, ras, decs, R_P, math.radians(60.0), 200.0, 230.0,
                        280.0)
        gaps[burn] = max(abs(a.orbit.r_p - b.orbit.r_p) for a, b in zip(imp.trials, fin.trials))
        de = max(abs(a.orbit.e - b.orbit.e) for a, b in zip(imp.trials, fin.trials))
        assert de < 1e-3 * burn / 20.0  # eccentricity
    # the difference falls in proportion to the burn's length (measured: 273 m at 20 s, 26.8 m
    # at 2 s): the thrust acceleration grows as the retro spends its mass, so the burn's
    # centroid lies after the firing point it is centred on
    assert gaps[2.0] < gaps[20.0] / 8.0
    assert gaps[2.0] < 50.0  # m
