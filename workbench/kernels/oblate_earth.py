"""Oblate-Earth gravity (J2, J3, J4) and rotating-Earth helpers, NBODY eqs. (29)-(34), (126)-(127).

Sign convention (TN D-7543, L345-L370). The equation of motion (27) is
``R'' = -grad u - ...``, and for a point mass the manual writes ``u = -mu/r`` so that
``grad u = mu R / r^3`` (eq. (28)). So ``u`` is the *negative* of the usual
(positive) gravitational potential, it is negative everywhere, and the gravitational
acceleration is ``-grad u``. Eq. (29), the oblate form used when OBLATE=T, is

    u = -(mu/r) [1 - (J2/2)(ae/r)^2 (3 s^2 - 1) - (J3/2)(ae/r)^3 (5 s^3 - 3 s)
                   - (J4/8)(ae/r)^4 (35 s^4 - 30 s^2 + 3)],   s = sin(phi) = z/r,

with phi the geocentric latitude, i.e. u = -(mu/r)[1 - sum_n J_n (ae/r)^n P_n(s)].
The zonal terms are referred to the Earth's equator, so (x, y, z) must be an
Earth-centred *equatorial* frame with z along the spin axis (manual L367).

Gradient. Eq. (30) (du/dx, du/dy) follows from (29) as printed. Eq. (31) (du/dz) as
printed in the OCR'd manual carries the J3 term with the wrong sign: differentiating (29)
gives ``+(5/2) J3 (ae/r)^3 (6 - 7 s^2 - 3/(5 s^2)) s`` inside the bracket, not ``-``
(checked here against a finite difference of (29) and against the textbook Cartesian
J3 formula; the inventory, reference/nbody-inventory.md, lists (31) without remarking on
this). The printed form also divides by s^2, which is singular on the equator. The
kernels below therefore use the equivalent regular form

    du/dz = (mu/r^2) [ s - (3/2) J2 (ae/r)^2 (5 s^2 - 3) s
                         - (1/2) J3 (ae/r)^3 (35 s^4 - 30 s^2 + 3)
                         - (35/8) J4 (ae/r)^4 (9 s^4 - 10 s^2 + 15/7) s ].

Table I values (manual L3132-L3157) are provided as constants: ae = 6 378 160 m,
J2 = 1082.7e-6, J3 = -2.56e-6, J4 = -1.58e-6, omega_r = 7.29211515e-5 rad/s, and the
derived mu_Earth = mu_Sun / 332 945.6 = 3.98600991e14 m^3/s^2 (inventory section 5).

Everything is SI (m, s, rad) except the degree-valued angles of the Earth-fixed
launch-site functions, which keep NBODY's input units (LAT, LONG, ELEV, AZI in degrees).
This module imports nothing from the rest of the project.
"""

import math

import numpy as np
from .jit import njit  # deferred: compiled when the first flight needs it

# --- Table I (TN D-7543, L3132-L3157) and derived constants ---------------------------
AE = 6378160.0  # m, equatorial Earth radius a_e
J2 = 1082.7e-6
J3 = -2.56e-6
J4 = -1.58e-6
OMEGA_EARTH = 7.29211515e-5  # rad/s, Earth rotation rate omega_r
MU_EARTH = 3.98600991e14  # m^3/s^2, mu_Sun / 332 945.6 (inventory section 5) [calc]


@njit(cache=True)
def potential(x, y, z, mu, ae, j2, j3, j4):
    """NBODY's oblate potential u (m^2/s^2), eq. (29); u < 0 and acceleration = -grad u.

    ``x, y, z`` (m) in an Earth-centred equatorial frame; ``mu`` (m^3/s^2); ``ae`` (m);
    ``j2, j3, j4`` dimensionless zonal coefficients. With j2 = j3 = j4 = 0 this is the
    point-mass ``u = -mu/r`` of eq. (28).
    """
    r = math.sqrt(x * x + y * y + z * z)
    s = z / r
    s2 = s * s
    q = ae / r
    q2 = q * q
    bracket = (1.0
               - 0.5 * j2 * q2 * (3.0 * s2 - 1.0)
               - 0.5 * j3 * q2 * q * (5.0 * s2 - 3.0) * s
               - 0.125 * j4 * q2 * q2 * (35.0 * s2 * s2 - 30.0 * s2 + 3.0))
    return -mu / r * bracket


@njit(cache=True)
def acceleration(x, y, z, mu, ae, j2, j3, j4):
    """Gravitational acceleration ``-grad u`` (m/s^2) of the oblate Earth, eqs. (29)-(31).

    Returns ``(ax, ay, az)``. Same arguments as :func:`potential`. The x and y parts are
    eq. (30); the z part is eq. (31) written without the 1/sin^2(phi) factor and with the
    J3 sign that follows from eq. (29) (see the module docstring).
    """
    r2 = x * x + y * y + z * z
    r = math.sqrt(r2)
    s = z / r
    s2 = s * s
    q = ae / r
    q2 = q * q
    q3 = q2 * q
    q4 = q2 * q2
    # Eq. (30): du/dx = (mu/r^2) * bxy * (x/r); likewise y.
    bxy = (1.0
           - 1.5 * j2 * q2 * (5.0 * s2 - 1.0)
           - 2.5 * j3 * q3 * (7.0 * s2 - 3.0) * s
           - 4.375 * j4 * q4 * (9.0 * s2 * s2 - 6.0 * s2 + 3.0 / 7.0))
    # Eq. (31), regular form: du/dz = (mu/r^2) * bz.
    bz = (s
          - 1.5 * j2 * q2 * (5.0 * s2 - 3.0) * s
          - 0.5 * j3 * q3 * (35.0 * s2 * s2 - 30.0 * s2 + 3.0)
          - 4.375 * j4 * q4 * (9.0 * s2 * s2 - 10.0 * s2 + 15.0 / 7.0) * s)
    k = mu / r2
    return -k * bxy * x / r, -k * bxy * y / r, -k * bz


@njit(cache=True)
def relative_velocity(r, v, omega):
    """Velocity relative to a primary rotating at ``omega`` (rad/s) about +z, eq. (34a-c).

    ``r`` (m) and ``v`` (m/s) are length-3 arrays in the inertial frame; returns a new
    length-3 array ``V_r = V - omega z_hat x R = (vx + omega y, vy - omega x, vz)``.
    This is the air-relative velocity used for drag and lift (eqs. (32)-(39)) when the
    atmosphere co-rotates (ROTATE=T).
    """
    out = np.empty(3)
    out[0] = v[0] + omega * r[1]
    out[1] = v[1] - omega * r[0]
    out[2] = v[2]
    return out


def earth_fixed_to_inertial(lat_deg, lon_deg, alt_m, vrel, elev_deg, azi_deg, omega, ae):
    """Earth-fixed launch-site state to inertial Cartesian, eqs. (126a-f) and (127).

    Parameters (NBODY inputs LAT, LONG, ALT0, VEL, ELEV, AZI; sketch (h), L1085-L1105):
    ``lat_deg`` north latitude phi (deg; geocentric, the manual's eqs. (132)-(133)
    geodetic and centrifugal corrections are up to the caller), ``lon_deg`` east
    longitude theta (deg, measured from the inertial +x axis: the Earth-fixed and inertial
    frames coincide at the initial time), ``alt_m`` altitude above the sphere of radius
    ``ae`` (m; r = ae + alt, as in Example 4 where X = 6 378 170 m for ALT0 = 10 m),
    ``vrel`` Earth-relative speed v_r (m/s), ``elev_deg`` path (elevation) angle gamma
    above the local horizontal (deg), ``azi_deg`` azimuth sigma from north towards east
    (deg), ``omega`` rotation rate omega_r (rad/s), ``ae`` (m).

    Returns ``(R, V)``: two numpy arrays of shape (3,), position (m) and inertial
    velocity (m/s): the Earth-relative velocity resolved on the local up/east/north
    axes plus ``omega z_hat x R`` (the ``-y omega``, ``+x omega`` terms of (126d-e)).
    """
    phi = math.radians(lat_deg)
    th = math.radians(lon_deg)
    gam = math.radians(elev_deg)
    sig = math.radians(azi_deg)
    r = ae + alt_m
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(th), math.sin(th)
    cgam, sgam = math.cos(gam), math.sin(gam)
    csig, ssig = math.cos(sig), math.sin(sig)
    x = r * cphi * cth  # (126a)
    y = r * cphi * sth  # (126b)
    z = r * sphi  # (126c)
    big_phi = cphi * sgam - sphi * cgam * csig  # (127)
    vx = vrel * (big_phi * cth - cgam * ssig * sth) - y * omega  # (126d)
    vy = vrel * (big_phi * sth + cgam * ssig * cth) + x * omega  # (126e)
    vz = vrel * (sphi * sgam + cphi * csig * cgam)  # (126f)
    return np.array([x, y, z]), np.array([vx, vy, vz])


def inertial_to_earth_fixed(r, v, omega, ae):
    """Inverse of :func:`earth_fixed_to_inertial` (eqs. (126)-(127) solved for the angles).

    ``r`` (m) and ``v`` (m/s) are inertial length-3 vectors, ``omega`` (rad/s), ``ae`` (m).
    Returns ``(lat_deg, lon_deg, alt_m, vrel, elev_deg, azi_deg)`` with longitude in
    (-180, 180], azimuth in [0, 360). The Earth-relative velocity is eq. (34). When the
    relative speed is zero the elevation and azimuth are undefined and returned as 0.
    """
    x, y, z = (float(c) for c in r)
    rmag = math.sqrt(x * x + y * y + z * z)
    phi = math.asin(z / rmag)
    th = math.atan2(y, x)
    vr = relative_velocity(np.asarray(r, dtype=np.float64), np.asarray(v, dtype=np.float64),
                           float(omega))
    speed = float(np.linalg.norm(vr))
    if speed == 0.0:
        return math.degrees(phi), math.degrees(th), rmag - ae, 0.0, 0.0, 0.0
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(th), math.sin(th)
    up = np.array([cphi * cth, cphi * sth, sphi])
    east = np.array([-sth, cth, 0.0])
    north = np.array([-sphi * cth, -sphi * sth, cphi])
    v_up, v_east, v_north = float(vr @ up), float(vr @ east), float(vr @ north)
    gam = math.atan2(v_up, math.hypot(v_east, v_north))
    sig = math.atan2(v_east, v_north) % (2.0 * math.pi)
    return (math.degrees(phi), math.degrees(th), rmag - ae, speed, math.degrees(gam),
            math.degrees(sig))
