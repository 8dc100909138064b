"""Solar radiation pressure with the umbra cut-off (MAESTRO's SOLP, KSOLP = 1; CR-132910
l. 7871-7937).

SOLP's sphere (or flat plate facing the Sun): ``a = SOL / (W R_sun^2) (1 - REFLEK) x_sun``
with SOL = 1e-8 SOLARA SPRESS AU^2 (the printed ``/(W R_sun)`` lacks the square the units
need, inventory appendix), x_sun the unit vector from the Sun to the vehicle. In SI:

    a = P A (1 - reflectivity) (AU / d)^2 / m  d_hat,     d = R - R_sun,

with P the pressure at 1 AU (MAESTRO's SPRESS, BLOCK DATA 4.5e-5 dyn/cm^2 = 4.5e-6 Pa),
A the area (SOLARA 13560 cm^2 = 1.356 m^2), m the vehicle's mass (W, 331.4 kg in the
RAE-B defaults) and (1 - REFLEK) as printed (REFLK 0.2). At 1 AU the defaults give
1.4730e-11 km/s^2 (inventory sec. 7.3). The Sun's position is the case ephemeris's.

The umbra (SOLP's "zero inside any planet's umbral cone", l. 7937): for each shadow body
(the central body, and ``shadow_bodies``) a conical umbra of the Sun (radius 6.957e8 m)
behind a sphere of the body's radius: the signed distance to the cone
``g = rho cos(alpha) + x sin(alpha) - R_b`` (x along the anti-Sun axis, rho from the axis,
sin(alpha) = (R_s - R_b)/d_s; SHADOW's "distance to cone") beyond the circle x = R_b
sin(alpha) where the cone touches the body, ``r - R_b`` short of it (the two have the same
sign on that plane), negative in the umbra. Each
body's lit flag is a discrete state switched by a located event (the declared
discontinuity), so the integrators step exactly to the shadow boundary.

Block: [tail offset, epoch, P, A, 1 - reflectivity, AU, sun radius, n_shadow, k_sun, 0]
+ (k_body, R_b) per shadow body; the ephemeris block of (central, sun, shadow bodies...)
follows.
"""

from __future__ import annotations

import math

from workbench.constants import BODIES
from workbench.kernels.cones import cone_distance
from workbench.kernels.ephemeris import relative_state
from workbench.plugin import EV_SWITCH, EventDecl, ForceKernels, ForceTerm, Option, kernel

HEAD = 10
AU_MAESTRO = 149597893.0e3  # m, BLOCK DATA (l. 2396)
SUN_RADIUS = 6.957e8  # m (IAU 2015 nominal)


@kernel
def _sun(t, p, o):
    s = relative_state(p, int(p[o]), int(p[o + 8]), 0, p[o + 1] + t)
    return s[0], s[1], s[2]


@kernel
def shadow(t, y, p, o, i):
    """g of shadow body i: > 0 lit, < 0 inside its umbra (continuous)."""
    kb = int(p[o + HEAD + 2 * i])
    rb = p[o + HEAD + 2 * i + 1]
    sx, sy, sz = _sun(t, p, o)
    if kb != 0:  # a body other than the central one: positions about it
        b = relative_state(p, int(p[o]), kb, 0, p[o + 1] + t)
        rx, ry, rz = y[0] - b[0], y[1] - b[1], y[2] - b[2]
        sx, sy, sz = sx - b[0], sy - b[1], sz - b[2]
    else:
        rx, ry, rz = y[0], y[1], y[2]
    ds = math.sqrt(sx * sx + sy * sy + sz * sz)
    return cone_distance(rx, ry, rz, -sx / ds, -sy / ds, -sz / ds, rb, (p[o + 6] - rb) / ds, 1.0)


@kernel
def _lit(p, o, d, od):
    for i in range(int(p[o + 7])):
        if d[od + i] == 0:
            return False
    return True


@kernel
def _push(t, y, p, o):
    """(k, dx, dy, dz, dn): a = k d/dn with k = P A (1 - rho) AU^2 / (m dn^2)."""
    sx, sy, sz = _sun(t, p, o)
    dx, dy, dz = y[0] - sx, y[1] - sy, y[2] - sz
    d2 = dx * dx + dy * dy + dz * dz
    au = p[o + 5]
    return p[o + 2] * p[o + 3] * p[o + 4] * au * au / (y[6] * d2), dx, dy, dz, math.sqrt(d2)


@kernel
def acceleration(t, y, u, p, o, d, od):
    if not _lit(p, o, d, od):
        return 0.0, 0.0, 0.0
    k, dx, dy, dz, dn = _push(t, y, p, o)
    return k * dx / dn, k * dy / dn, k * dz / dn


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    if not _lit(p, o, d, od):
        return
    k, dx, dy, dz, dn = _push(t, y, p, o)
    e = (dx / dn, dy / dn, dz / dn)
    for i in range(3):
        for j in range(3):
            J[i, j] += k / dn * ((1.0 if i == j else 0.0) - 3.0 * e[i] * e[j])
        J[i, 6] += -k * e[i] / y[6]


@kernel
def umbra(t, y, p, o, d, od, i):
    """> 0 when body i's lit flag is wrong."""
    g = shadow(t, y, p, o, i)
    return -g if d[od + i] == 1 else g


@kernel
def cross(t, y, p, o, d, od, i):
    d[od + i] = 1 - d[od + i]
    return 0


@kernel
def initialize(t, y, p, o, d, od):
    for i in range(int(p[o + 7])):
        d[od + i] = 1 if shadow(t, y, p, o, i) > 0.0 else 0


class SolarPressure(ForceTerm):
    """MAESTRO's solar radiation pressure (SOLP, sphere or Sun-facing plate), zero in the umbra."""

    description = ("solar radiation pressure, MAESTRO SOLP (KSOLP 1): P A (1 - reflectivity) (AU/d)^2 / m from the "
                   "Sun of the case ephemeris, off inside the conical umbra of the central and listed bodies")
    options = (
        Option("area", float, 1.356, "m^2", low=0.0, description="area facing the Sun (SOLARA, 13560 cm^2)"),
        Option("reflectivity", float, 0.2, "1", low=0.0, high=1.0,
               description="REFLEK: the acceleration is scaled by (1 - reflectivity), as printed (l. 7898)"),
        Option("pressure", float, 4.5e-6, "Pa", low=0.0,
               description="radiation pressure at 1 AU (SPRESS 4.5e-5 dyn/cm^2, BLOCK DATA)"),
        Option("au", float, AU_MAESTRO, "m", low=1.0, description="the astronomical unit of the pressure's scaling"),
        Option("shadow_bodies", list, (), choices=tuple(BODIES),
               description="bodies casting an umbra besides the central body (e.g. earth for a lunar orbiter)"),
        Option("umbra", bool, True, description="switch the pressure off in the umbrae"),
    )
    kernels = ForceKernels(acceleration, jacobian, depends=("r", "m", "t"))
    category = "surface"
    initialize = initialize

    def __init__(self, **options):
        super().__init__(**options)
        self.shadow_bodies = tuple(self.shadow_bodies)

    def contribute(self, ctx, label):
        c = super().contribute(ctx, label)
        central = ctx.case.central_body
        if central == "sun":
            raise ValueError("solar-pressure: the central body is the Sun; the term needs the Sun as a third body")
        ephemeris = ctx.ephemeris
        if ephemeris is None:
            raise ValueError("solar-pressure: needs the Sun's position from model.ephemeris (e.g. {use: jpl-de})")
        shadows = ((central,) + tuple(b for b in self.shadow_bodies if b not in (central, "sun"))) if self.umbra else ()
        bodies = (central, "sun") + shadows[1:]

        def pack(inputs, y0):
            v = self.option_values(inputs, label)
            block = [0.0, inputs.get("epoch", 0.0), v["pressure"], v["area"], 1.0 - v["reflectivity"], v["au"],
                     SUN_RADIUS, float(len(shadows)), 1.0, 0.0]
            for b in shadows:
                block += [float(bodies.index(b)), BODIES[b][2]]
            return block

        c.size = HEAD + 2 * len(shadows)
        c.pack = pack
        c.tail = lambda inputs, y0: ephemeris.window_block(bodies, inputs)
        c.discrete = (1,) * len(shadows)
        c.events = tuple(EventDecl(f"umbra of {b}", umbra, EV_SWITCH, cross, index=i, tag="shadow")
                         for i, b in enumerate(shadows))
        return c
