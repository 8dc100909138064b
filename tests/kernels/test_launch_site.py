"""Closed-form vertical rise (eqs. (128)-(131)) and latitude corrections (eqs. (132)-(133)).

Truth: direct integration of the rise's own simplified equations (vertical flight, no
atmosphere, constant g and effective exhaust speed) with scipy; the direction of the J2
gravity field and of sensible gravity computed from the potential kernel; Example 4's
printed rise (VR = 58.059677 m/s, R - 6 378 170 = 550.4 m at t_v = 20 s, l. 2593-2597).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from workbench.kernels.atmosphere1962 import atmosphere
from workbench.kernels.launch_site import centrifugal_latitude_correction, geodetic_latitude, vertical_rise
from workbench.kernels.oblate_earth import AE, J2, MU_EARTH, OMEGA_EARTH, acceleration

G0 = 9.80665


@pytest.mark.parametrize("m0, flow, isp, p_ae, v0, t_v, g", [
    (2.0e6, 6854.8022, 425.0, 101204.9 * 40, 0.0, 20.0, 9.798),
    (5.0e5, 2500.0, 300.0, 0.0, 12.0, 35.0, 9.80665),
    (1.2e5, 900.0, 450.0, 2.0e5, 0.0, 60.0, 9.79),
])
def test_vertical_rise_against_direct_integration(m0, flow, isp, p_ae, v0, t_v, g):
    mdot0 = -flow
    c = isp * G0
    c0 = c + p_ae / mdot0  # (131)

    def f(t, s):
        m = m0 + mdot0 * t  # (130)
        return [s[1], c0 * flow / m - g]

    sol = solve_ivp(f, (0.0, t_v), [0.0, v0], rtol=1e-12, atol=1e-10)
    dv, dr, m = vertical_rise(m0, mdot0, c, p_ae, v0, t_v, g)
    assert m == pytest.approx(m0 - flow * t_v, rel=1e-15)
    assert dv == pytest.approx(sol.y[1, -1] - v0, rel=1e-9)
    assert dr == pytest.approx(sol.y[0, -1], rel=1e-9)
    assert dr > 0.0  # eq. (129) with |mdot0| (inventory sec. 8, item 16)


def test_vertical_rise_of_example4():
    """PFLOW from eq. (22) with sea-level pressure; the rise with the pressure at 10 m and
    local gravity mu/r0^2 (l. 2590-2597)."""
    m0, c = 2.0e6, 425.0 * G0
    mdot0 = -(1.25 * m0 * G0 + 101325.0 * 40.0) / c  # (22)
    assert -mdot0 == pytest.approx(6854.8022, abs=2e-4)  # printed in single precision
    r0 = AE + 10.0
    dv, dr, m = vertical_rise(m0, mdot0, c, atmosphere(10.0)[1] * 40.0, 0.0, 20.0, MU_EARTH / r0**2)
    assert m == pytest.approx(1862904.0, abs=0.05)
    assert dv == pytest.approx(58.059677, abs=2e-4)
    assert dr == pytest.approx(550.44, abs=0.15)  # printed R = 6378720.4, single precision
    assert vertical_rise(m0, mdot0, c, 0.0, 3.0, 0.0, 9.8) == (0.0, 0.0, m0)


@pytest.mark.parametrize("lat", [10.0, 28.5, 45.0, 60.0, 80.0, -35.0, 0.0])
def test_geodetic_latitude_is_the_direction_of_j2_gravity(lat):
    phi = math.radians(lat)
    r = AE + 10.0
    ax, _, az = acceleration(r * math.cos(phi), 0.0, r * math.sin(phi), MU_EARTH, AE, J2, 0.0, 0.0)
    vertical = math.atan2(-az, -ax)
    assert geodetic_latitude(phi, r, AE, J2) == pytest.approx(vertical, abs=1e-13)
    assert geodetic_latitude(phi, r, AE, 0.0) == pytest.approx(phi, abs=1e-15)


@pytest.mark.parametrize("lat", [10.0, 28.5, 45.0, 80.0, -35.0])
def test_corrected_latitude_is_the_direction_of_sensible_gravity(lat):
    """phi* + dphi (eqs. (132)-(133)) against gravity plus the centrifugal acceleration:
    within 1e-5 rad of a correction of about 3e-3 rad (eq. (133) is first order)."""
    phi = math.radians(lat)
    r = AE + 10.0
    ax, _, az = acceleration(r * math.cos(phi), 0.0, r * math.sin(phi), MU_EARTH, AE, J2, 0.0, 0.0)
    ax += OMEGA_EARTH**2 * r * math.cos(phi)
    vertical = math.atan2(-az, -ax)
    corrected = geodetic_latitude(phi, r, AE, J2) + centrifugal_latitude_correction(
        phi, r, OMEGA_EARTH, MU_EARTH / r**2)
    assert corrected == pytest.approx(vertical, abs=1e-5)
    assert abs(vertical - phi) > 2e-4 or lat == 0.0
    # the geodetic latitude of the WGS-84 ellipsoid exceeds the geocentric one by 0.192 deg at 45 deg
    if lat == 45.0:
        assert math.degrees(corrected - phi) == pytest.approx(0.192, abs=2e-3)
    assert np.sign(corrected - phi) == np.sign(phi)
