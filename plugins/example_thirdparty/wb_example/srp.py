"""Cannonball solar radiation pressure with a cylindrical umbra: a force term written the
way any third-party plugin writes one, through :mod:`workbench.plugin` only.

Physics (e.g. Montenbruck and Gill, *Satellite Orbits*, sec. 3.4): a sphere of area A and
reflectivity coefficient C_r at distance d from the Sun feels

    a = nu P0 C_r (A / m) (AU / d)^2 d_hat,     d = R - R_sun,

with P0 = 4.56e-6 N/m^2 the radiation pressure at 1 AU and nu = 1 in sunlight, 0 in the
umbra of the central body, taken as a cylinder of radius R_b behind it (the shadow
function g = |R - (R.s) s| - R_b on the night side, s the unit vector to the Sun, and
|R| - R_b on the day side, which is continuous where R.s = 0). The Sun moves on a circle
of radius ``sun_distance`` about the central body (period, phase, inclination), or sits
at the centre (``sun_distance: 0``, a heliocentric case: no umbra then).

What the plugin supplies:

* the acceleration kernel and its Jacobian, analytic: ``da/dR = nu P0 C_r (A/m) AU^2
  (I - 3 d_hat d_hat^T) / d^3`` and ``da/dm = -a/m``; no Hessian: the engine's compiled
  central differences of this Jacobian serve the adjoints' variational equations;
* a discrete flag (lit or not) and the umbra crossing as a switch event, located exactly;
  its gradient is left to the engine's central differences;
* a quantity, ``srp.lit`` (1 in sunlight, 0 in the umbra), usable in events and reports.
"""

from __future__ import annotations

import math

from workbench.plugin import (EV_SWITCH, EventDecl, ForceKernels, ForceTerm, Option, P_RADIUS, QuantityDecl,
                              kernel)

plugin_api = "1.0"  # the workbench.plugin version this is written for (the registry checks it)
AU = 1.495978707e11  # m (IAU 2012)
P0 = 4.56e-6  # N/m^2, solar radiation pressure at 1 AU


@kernel
def sun_position(t, p, o):
    rho, period, phase, inc = p[o + 3], p[o + 4], p[o + 5], p[o + 6]
    th = phase + (2.0 * math.pi * t / period if period != 0.0 else 0.0)
    return rho * math.cos(th), rho * math.sin(th) * math.cos(inc), rho * math.sin(th) * math.sin(inc)


@kernel
def shadow_function(t, y, p, o):
    """> 0 in sunlight, < 0 inside the cylindrical umbra of radius R_b (continuous)."""
    sx, sy, sz = sun_position(t, p, o)
    rho = math.sqrt(sx * sx + sy * sy + sz * sz)
    rb = p[o + 7] if p[o + 7] >= 0.0 else p[P_RADIUS]  # default: the central body's radius
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    if rho == 0.0 or rb == 0.0:
        return r  # the Sun at the centre, or no umbra: always lit
    sx, sy, sz = sx / rho, sy / rho, sz / rho
    proj = y[0] * sx + y[1] * sy + y[2] * sz
    if proj >= 0.0:
        return r - rb
    px, py, pz = y[0] - proj * sx, y[1] - proj * sy, y[2] - proj * sz
    return math.sqrt(px * px + py * py + pz * pz) - rb


@kernel
def _push(t, y, p, o):
    """(k, dx, dy, dz, dn): the acceleration is k d/dn with k = P0 C_r A AU^2 / (m dn^2)."""
    sx, sy, sz = sun_position(t, p, o)
    dx, dy, dz = y[0] - sx, y[1] - sy, y[2] - sz
    d2 = dx * dx + dy * dy + dz * dz
    return p[o] * p[o + 1] * p[o + 2] * AU * AU / (y[6] * d2), dx, dy, dz, math.sqrt(d2)


@kernel
def acceleration(t, y, u, p, o, d, od):
    if d[od] == 0:
        return 0.0, 0.0, 0.0
    k, dx, dy, dz, dn = _push(t, y, p, o)
    return k * dx / dn, k * dy / dn, k * dz / dn


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    if d[od] == 0:
        return
    k, dx, dy, dz, dn = _push(t, y, p, o)
    e = (dx / dn, dy / dn, dz / dn)
    for i in range(3):
        for j in range(3):
            J[i, j] += k / dn * ((1.0 if i == j else 0.0) - 3.0 * e[i] * e[j])
        J[i, 6] += -k * e[i] / y[6]


@kernel
def umbra(t, y, p, o, d, od, i):
    """> 0 when the lit flag is wrong: -g while lit (entering the umbra), g in the umbra."""
    g = shadow_function(t, y, p, o)
    return -g if d[od] == 1 else g


@kernel
def cross(t, y, p, o, d, od, i):
    d[od] = 1 - d[od]
    return 0


@kernel
def initialize(t, y, p, o, d, od):
    d[od] = 1 if shadow_function(t, y, p, o) > 0.0 else 0


@kernel
def q_lit(t, y, c, p, o, d, od):
    return float(d[od])


QUANTITIES = (QuantityDecl("srp.lit", q_lit, "1", "1", "1 in sunlight, 0 in the umbra (cannonball-srp plugin)",
                           owner=("forces", "cannonball-srp")),)


class CannonballSRP(ForceTerm):
    """Cannonball solar radiation pressure, switched off in the central body's umbra."""

    description = "cannonball solar radiation pressure with a cylindrical umbra (example third-party plugin)"
    options = (
        Option("area", float, 1.0, "m^2", low=0.0, description="cross-section A"),
        Option("reflectivity", float, 1.3, low=0.0, high=2.0, description="coefficient C_r (1 absorbs, 2 mirrors)"),
        Option("pressure", float, P0, "Pa", low=0.0, description="radiation pressure at 1 AU"),
        Option("sun_distance", float, AU, "m", low=0.0, description="the Sun's distance from the central body "
               "(0: the Sun is the central body)"),
        Option("sun_period", float, 365.25 * 86400.0, "s", description="period of the Sun's apparent circle"),
        Option("sun_phase", float, 0.0, "deg", description="the Sun's argument at t = 0"),
        Option("sun_inclination", float, 0.0, "deg", description="inclination of the Sun's circle (obliquity)"),
        Option("shadow_radius", float, None, "m", low=0.0,
               description="radius of the umbra cylinder; default the central body's reference radius"),
    )
    kernels = ForceKernels(acceleration, jacobian, depends=("r", "m", "t"))
    category = "surface"
    discrete = (1,)
    initialize = initialize

    def parameters(self, values):
        rb = values["shadow_radius"]
        return (values["pressure"], values["area"], values["reflectivity"], values["sun_distance"],
                values["sun_period"], values["sun_phase"], values["sun_inclination"],
                -1.0 if rb is None else rb)

    def events(self):
        return (EventDecl("umbra crossing", umbra, EV_SWITCH, cross, tag="shadow"),)
