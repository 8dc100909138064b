"""Tests of the oblate-Earth gravity kernels and Earth-fixed frame helpers.

NBODY (TN D-7543) eqs. (29)-(31) (oblate potential and its gradient), (34) (relative
velocity), (126)-(127) (Earth-fixed launch state). Constants from Table I.
"""

import math

import numpy as np
import pytest

from workbench.kernels.oblate_earth import (
    AE,
    J2,
    J3,
    J4,
    MU_EARTH,
    OMEGA_EARTH,
    acceleration,
    earth_fixed_to_inertial,
    inertial_to_earth_fixed,
    potential,
    relative_velocity,
)

# Points (m) in the equatorial frame: equator, mid latitudes both hemispheres, near the
# pole, and a high orbit.
POINTS = [
    (AE + 200e3, 0.0, 0.0),
    (4.0e6, 3.0e6, 4.0e6),
    (-2.5e6, 5.0e6, -3.5e6),
    (1.0e5, -2.0e5, AE + 10e3),
    (3.0e7, -2.0e7, 1.5e7),
]
# Table I coefficients, and each zonal term alone magnified 100x, so that a sign or
# factor error in any single term of eqs. (30)-(31) exceeds the tolerance.
COEFFS = [
    (J2, J3, J4),
    (100 * J2, 0.0, 0.0),
    (0.0, 100 * J3, 0.0),
    (0.0, 0.0, 100 * J4),
]


def minus_grad_fd(x, y, z, j2, j3, j4, h=1.0):
    """Central finite difference of -u with step h (m)."""
    args = (MU_EARTH, AE, j2, j3, j4)
    out = []
    for k in range(3):
        p = [x, y, z]
        m = [x, y, z]
        p[k] += h
        m[k] -= h
        out.append(-(potential(*p, *args) - potential(*m, *args)) / (2.0 * h))
    return np.array(out)


@pytest.mark.parametrize("point", POINTS)
@pytest.mark.parametrize("coeffs", COEFFS)
def test_acceleration_is_minus_gradient_of_potential(point, coeffs):
    a = np.array(acceleration(*point, MU_EARTH, AE, *coeffs))
    fd = minus_grad_fd(*point, *coeffs)
    # Truncation error ~ h^2 mu/r^4 is ~1e-13 m/s^2; rounding ~ eps |u| / h ~ 1e-8.
    # The J3 term at the surface is ~3e-5 m/s^2 (x100 here), so 1e-7 m/s^2 catches the
    # sign error of the printed eq. (31).
    assert np.max(np.abs(a - fd)) < 1e-7  # m/s^2


def test_point_mass_limit():
    x, y, z = POINTS[1]
    r = math.sqrt(x * x + y * y + z * z)
    assert potential(x, y, z, MU_EARTH, AE, 0.0, 0.0, 0.0) == pytest.approx(-MU_EARTH / r,
                                                                             rel=1e-15)
    a = np.array(acceleration(x, y, z, MU_EARTH, AE, 0.0, 0.0, 0.0))
    np.testing.assert_allclose(a, -MU_EARTH * np.array([x, y, z]) / r**3, rtol=1e-14)


@pytest.mark.parametrize("point", POINTS)
def test_j2_against_textbook_closed_form(point):
    # Textbook J2 acceleration (e.g. Vallado, Fundamentals of Astrodynamics, sect. 8.7):
    #   a_x = -mu x/r^3 [1 - 1.5 J2 (Re/r)^2 (5 z^2/r^2 - 1)],  a_y likewise,
    #   a_z = -mu z/r^3 [1 - 1.5 J2 (Re/r)^2 (5 z^2/r^2 - 3)].
    x, y, z = point
    r = math.sqrt(x * x + y * y + z * z)
    f = 1.5 * J2 * (AE / r) ** 2
    zz = (z / r) ** 2
    ref = -MU_EARTH / r**3 * np.array([x * (1 - f * (5 * zz - 1)), y * (1 - f * (5 * zz - 1)),
                                       z * (1 - f * (5 * zz - 3))])
    a = np.array(acceleration(x, y, z, MU_EARTH, AE, J2, 0.0, 0.0))
    assert np.max(np.abs(a - ref)) < 1e-12  # m/s^2


def test_j2_changes_surface_gravity_by_the_expected_amount():
    # On the equator the J2 term adds 1.5 J2 mu/ae^2 (~0.016 m/s^2) to the pull.
    a0 = acceleration(AE, 0.0, 0.0, MU_EARTH, AE, 0.0, 0.0, 0.0)[0]
    a2 = acceleration(AE, 0.0, 0.0, MU_EARTH, AE, J2, 0.0, 0.0)[0]
    assert a2 - a0 == pytest.approx(-1.5 * J2 * MU_EARTH / AE**2, rel=1e-12)


def test_relative_velocity_eq34():
    r = np.array([7.0e6, -1.0e6, 2.0e6])
    v = np.array([100.0, 7500.0, -300.0])
    vr = relative_velocity(r, v, OMEGA_EARTH)
    np.testing.assert_allclose(vr, v - np.cross([0.0, 0.0, OMEGA_EARTH], r), atol=1e-12)
    assert vr[0] == v[0] + OMEGA_EARTH * r[1]  # (34a)
    assert vr[1] == v[1] - OMEGA_EARTH * r[0]  # (34b)
    assert vr[2] == v[2]  # (34c)


LAUNCH_STATES = [
    # lat deg, lon deg, alt m, vrel m/s, elev deg, azi deg
    (0.0, 0.0, 10.0, 58.06, 89.4, 90.0),  # Example 4 after the vertical rise
    (28.5, -80.6, 0.0, 300.0, 85.0, 45.0),
    (-33.0, 151.0, 1200.0, 2500.0, 20.0, 200.0),
    (62.0, 170.0, 90e3, 7000.0, -3.0, 359.0),
    (10.0, 95.0, 0.0, 50.0, 0.5, 180.0),
]


@pytest.mark.parametrize("state", LAUNCH_STATES)
def test_earth_fixed_round_trip(state):
    r, v = earth_fixed_to_inertial(*state, OMEGA_EARTH, AE)
    back = inertial_to_earth_fixed(r, v, OMEGA_EARTH, AE)
    lat, lon, alt, vrel, elev, azi = state
    assert abs(back[0] - lat) < 1e-9 and abs(back[1] - lon) < 1e-9  # deg (~0.1 mm)
    assert abs(back[2] - alt) < 1e-6  # m
    assert abs(back[3] - vrel) < 1e-9  # m/s
    assert abs(back[4] - elev) < 1e-9  # deg
    assert abs((back[5] - azi + 180.0) % 360.0 - 180.0) < 1e-9  # deg
    r2, v2 = earth_fixed_to_inertial(*back, OMEGA_EARTH, AE)
    assert np.max(np.abs(r2 - r)) < 1e-6  # m
    assert np.max(np.abs(v2 - v)) < 1e-9  # m/s
    # Consistency with eq. (34): the relative speed is the Earth-fixed speed.
    assert np.linalg.norm(relative_velocity(r, v, OMEGA_EARTH)) == pytest.approx(vrel,
                                                                                  abs=1e-9)


def test_launch_from_rest_on_the_equator_moves_east_at_omega_ae():
    r, v = earth_fixed_to_inertial(0.0, 0.0, 0.0, 0.0, 90.0, 90.0, OMEGA_EARTH, AE)
    np.testing.assert_allclose(r, [AE, 0.0, 0.0], atol=1e-9)  # m
    speed = OMEGA_EARTH * AE  # 465.10 m/s
    np.testing.assert_allclose(v, [0.0, speed, 0.0], atol=1e-9)  # m/s, east = +y here
    assert abs(speed - 465.1) < 0.01
    # At 90 deg east longitude, east is -x.
    _, v90 = earth_fixed_to_inertial(0.0, 90.0, 0.0, 0.0, 90.0, 90.0, OMEGA_EARTH, AE)
    np.testing.assert_allclose(v90, [-speed, 0.0, 0.0], atol=1e-9)
    # At rest the Earth-fixed angles are undefined and returned as 0.
    assert inertial_to_earth_fixed(r, v, OMEGA_EARTH, AE)[3:] == (0.0, 0.0, 0.0)


def test_example4_initial_position():
    # Example 4 (L2590-2592): LAT=0, LONG=0, ALT0=10 m prints X = 6378170, Y = Z = 0.
    r, _ = earth_fixed_to_inertial(0.0, 0.0, 10.0, 0.0, 89.4, 90.0, OMEGA_EARTH, AE)
    np.testing.assert_allclose(r, [6378170.0, 0.0, 0.0], atol=1e-6)


def test_vertical_and_northward_directions():
    # elev = 90: relative velocity is radial; elev = 0, azi = 0: it points north.
    lat, lon = 30.0, 40.0
    r, v = earth_fixed_to_inertial(lat, lon, 0.0, 100.0, 90.0, 0.0, 0.0, AE)
    np.testing.assert_allclose(v / 100.0, r / np.linalg.norm(r), atol=1e-12)
    _, v = earth_fixed_to_inertial(lat, lon, 0.0, 100.0, 0.0, 0.0, 0.0, AE)
    p, t = math.radians(lat), math.radians(lon)
    north = np.array([-math.sin(p) * math.cos(t), -math.sin(p) * math.sin(t), math.cos(p)])
    np.testing.assert_allclose(v / 100.0, north, atol=1e-12)


def test_table_one_constants():
    assert AE == 6378160.0
    assert (J2, J3, J4) == (1082.7e-6, -2.56e-6, -1.58e-6)
    assert OMEGA_EARTH == 7.29211515e-5
    mu_sun = 2.959122083e-4 * 1.495978730e11**3 / 86400.0**2
    assert MU_EARTH == pytest.approx(mu_sun / 332945.6, rel=1e-8)
