"""Earth-fixed lift-off: the closed-form vertical rise and the latitude corrections.

TN D-7543, "Earth-fixed coordinate frame" (l. 1085-1135). A launch vehicle starting from
rest cannot have its thrust referenced to a velocity that is zero, so NBODY lets it rise
vertically for a short time t_v with the atmosphere ignored, in closed form, and tilts the
velocity to the input elevation and azimuth at the end of the rise:

* ``m = m0 + mdot0 t_v`` (130), ``mdot0 < 0``;
* ``c0 = c + p A_e / mdot0`` (131): the lift-off effective exhaust speed (``c0 < c``);
* ``dv_r = c0 ln(m0/m) - g t_v`` (128);
* ``dr = v0 t_v + c0 (m0/|mdot0|) [1 - (m/m0)(1 + ln(m0/m))] - g t_v^2 / 2`` (129).
  Printed with ``m0/mdot0``, which gives a negative rise for the manual's ``mdot0 < 0``;
  ``|mdot0|`` is the integral of (128) and reproduces Example 4's R - (a_e + 10 m) =
  550.4 m at t_v = 20 s (inventory sec. 8, item 16).

Example 4 (l. 2593) also fixes the constants of the rise: ``g = mu / r0^2`` (local
gravity at lift-off) and ``p`` the ambient pressure at the lift-off altitude give its
VR = 58.059677 m/s to 2e-6 (standard gravity would give 57.84 m/s).

Latitude corrections, so that the vertical (gamma = 90 deg) is the direction of sensible
gravity: the geodetic approximation of eq. (132) for an oblate Earth (J2 only) and the
centrifugal correction of eq. (133) for a rotating one; with both, phi* + dphi.

SI: angles in rad, lengths in m, speeds in m/s. Imports nothing from the project.
"""

import math


def vertical_rise(m0, mdot0, c, p_ae, v0, t_v, g):
    """Closed-form vertical rise, eqs. (128)-(131).

    ``m0`` lift-off mass (kg), ``mdot0`` flow rate (kg/s, < 0), ``c`` vacuum exhaust speed
    I g (m/s), ``p_ae`` back-pressure thrust loss p A_e at lift-off (N), ``v0`` speed at
    lift-off (m/s, vertical), ``t_v`` rise time (s), ``g`` gravity (m/s^2). Returns
    ``(dv_r, dr, m)``: speed gain (m/s), height gain (m), mass at the end of the rise (kg).
    """
    m = m0 + mdot0 * t_v  # (130)
    if t_v == 0.0:
        return 0.0, 0.0, m0
    c0 = c + p_ae / mdot0  # (131)
    lnr = math.log(m0 / m)
    dv = c0 * lnr - g * t_v  # (128)
    dr = v0 * t_v + c0 * (m0 / -mdot0) * (1.0 - (m / m0) * (1.0 + lnr)) - 0.5 * g * t_v * t_v  # (129)
    return dv, dr, m


def geodetic_latitude(phi, r, ae, j2):
    """Approximate geodetic latitude phi* of geocentric latitude ``phi`` (rad), eq. (132).

    ``r`` radius (m), ``ae`` equatorial radius (m), ``j2`` second zonal coefficient. The
    direction of the J2 gravity field at (r, phi), from eq. (29) without J3, J4.
    """
    k = 7.5 * j2 * (ae / r) ** 2
    s2 = math.sin(phi) ** 2
    return math.atan((k * (s2 - 0.6) - 1.0) / (k * (s2 - 0.2) - 1.0) * math.tan(phi))


def centrifugal_latitude_correction(phi, r, omega, g):
    """Centrifugal latitude correction dphi = omega^2 r cos(phi) sin(phi) / g (rad), eq. (133).

    ``r`` (m), ``omega`` rotation rate (rad/s), ``g`` gravity (m/s^2).
    """
    return omega * omega * r * math.cos(phi) * math.sin(phi) / g
