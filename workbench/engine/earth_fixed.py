"""Earth-fixed initial conditions (NBODY's MODEI = 4): the launch site to an inertial state.

Inputs (quantities ``earth_fixed.*``, SI): latitude phi and longitude of the site
(geocentric, rad), altitude above the reference sphere (m; r0 = a_e + altitude, Example 4's
X = 6 378 170 m for ALT0 = 10 m), Earth-relative speed v_r (m/s), elevation gamma and
azimuth sigma (rad) taken after the vertical rise, and the rise time t_v (TKICK, s).

Steps (TN D-7543, l. 1085-1135):

1. the closed-form vertical rise of eqs. (128)-(131) (:mod:`workbench.kernels.launch_site`)
   for t_v seconds, with g = mu/r0^2 and the ambient pressure at lift-off;
2. the site turns with the Earth: the longitude at the end of the rise is theta + omega t_v
   (the Earth-fixed and inertial frames coincide at t = 0; Example 4 prints Y = 9302.87 m
   at t = 20 s);
3. the velocity, tilted to (gamma, sigma), goes through eqs. (126)-(127) with the latitude
   of its direction replaced by phi* (eq. (132), oblate Earth) plus dphi (eq. (133),
   rotating Earth), so that gamma = 90 deg points along sensible gravity; the position
   keeps the input (geocentric) latitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import WorkbenchError
from ..kernels.launch_site import centrifugal_latitude_correction, geodetic_latitude, vertical_rise
from ..kernels.oblate_earth import earth_fixed_to_inertial

KEYS = ("latitude", "longitude", "altitude", "speed", "elevation", "azimuth", "vertical_rise")


@dataclass(frozen=True)
class Environment:
    """What the launch site needs of the case's model (SI): the central body's mu, reference
    radius and rotation rate; the oblateness (J2 and a_e, or None); the ambient pressure
    (a function of altitude, None in vacuum) and the first stage's exit area."""

    mu: float
    radius: float
    omega: float
    j2: float | None = None
    ae: float = 0.0
    pressure: object = None
    exit_area: float = 0.0


@dataclass(frozen=True)
class Departure:
    """The lift-off point and the state where the integration starts (end of the rise)."""

    t0: float  # s, start of the integration (t_v)
    R_liftoff: np.ndarray  # m
    V_liftoff: np.ndarray  # m/s, inertial
    R: np.ndarray  # m, at t0
    V: np.ndarray  # m/s, inertial, at t0
    mass: float  # kg, at t0
    site: dict  # the earth_fixed.* inputs (SI), for the printout


def site_inputs(inputs) -> dict:
    """The ``earth_fixed.*`` inputs by short name (SI)."""
    return {k: inputs[f"earth_fixed.{k}"] for k in KEYS}


def direction_latitude(phi: float, r: float, env: Environment) -> float:
    """Latitude used for the velocity direction: phi* (132) if oblate, plus dphi (133) if
    rotating (g = mu/r^2)."""
    lat = geodetic_latitude(phi, r, env.ae, env.j2) if env.j2 is not None else phi
    if env.omega:
        lat += centrifugal_latitude_correction(phi, r, env.omega, env.mu / r**2)
    return lat


def _state(phi, phi_v, lon, r, speed, elev, azi, omega, a_ref):
    """Inertial R, V for a site at (phi, lon, r) with the relative velocity (speed, elev,
    azi) on the axes of latitude phi_v: eqs. (126)-(127) and the omega x R of (126d-e)."""
    deg = math.degrees
    R, _ = earth_fixed_to_inertial(deg(phi), deg(lon), r - a_ref, 0.0, 0.0, 0.0, 0.0, a_ref)
    _, Vr = earth_fixed_to_inertial(deg(phi_v), deg(lon), r - a_ref, speed, deg(elev), deg(azi),
                                    0.0, a_ref)
    return R, Vr + omega * np.array([-R[1], R[0], 0.0])


def departure(inputs, env: Environment, m0: float, c: float, mdot0: float) -> Departure:
    """Lift-off and start-of-integration states for the ``earth_fixed.*`` inputs.

    ``env`` is the central body and atmosphere (:class:`Environment`), ``m0`` the lift-off
    mass (kg), ``c`` (m/s) and ``mdot0`` (kg/s, < 0) the first stage's exhaust speed and
    flow rate.
    """
    s = site_inputs(inputs)
    a_ref, omega = env.radius, env.omega
    phi, lon = s["latitude"], s["longitude"]
    r0 = a_ref + s["altitude"]
    phi_v = direction_latitude(phi, r0, env)
    R0, V0 = _state(phi, phi_v, lon, r0, s["speed"], math.pi / 2, 0.0, omega, a_ref)
    t_v = s["vertical_rise"]
    p_ae = env.pressure(s["altitude"]) * env.exit_area if env.pressure is not None else 0.0
    dv, dr, m = vertical_rise(m0, mdot0, c, p_ae, s["speed"], t_v, env.mu / r0**2)
    if t_v > 0.0 and not (m > 0.0 and dv > 0.0):
        raise WorkbenchError(
            f"earth_fixed.vertical_rise: the vehicle does not rise in {t_v:g} s (eq. (128) gives "
            f"a speed gain of {dv:.4g} m/s and a mass of {m:.6g} kg): it needs more thrust than "
            "weight at lift-off and propellant for the rise")
    r1 = r0 + dr
    R, V = _state(phi, direction_latitude(phi, r1, env), lon + omega * t_v, r1, s["speed"] + dv,
                  s["elevation"], s["azimuth"], omega, a_ref)
    if t_v == 0.0:
        R0, V0 = R, V
    return Departure(t_v, R0, V0, R, V, m, s)
