"""Propulsion: constant power, solar-electric power, chemical thrust with the p A_e loss.

TN D-7543, with c = I g and mdot0 < 0 the states of eqs. (45d)-(45e):

* constant power (and any engine of constant flow in vacuum): thrust acceleration
  ``f = -c mdot0 / m`` and flow ``mdot = mdot0`` (eqs. (40), (45a), (45c) with zeta = 1);
* solar-electric power: ``f = -c mdot0 zeta(r) / m``, ``mdot = mdot0 zeta(r)`` with the
  power ratio zeta of eq. (8). Its pieces (cut-off below 0.13 AU, plateau 1.33 to 0.652
  AU, the curve beyond) are a discrete state switched at located crossings of the break
  radii, so that no step straddles the cut or the jump at 0.652 AU;
* chemical: the constant-flow thrust plus, when the stage has an exit area and the case
  an atmosphere, the back-pressure loss ``-p A_e / m`` along the thrust (eqs. (21),
  (22), (40)) as a separate force term (:mod:`wb_builtin.forces.back_pressure`), so that
  NBODY's reduced adjoints can leave it out as they leave out every air term (l. 462).
"""

from __future__ import annotations

from workbench.kernels.electric import (AU, R_CUTOFF_AU, R_PLATEAU_AU, ZONE_CUT, ZONE_CURVE, ZONE_PLATEAU,
                                        solar_power_ratio_piece, solar_power_zone)
from workbench.kernels.layout import IC, IM, IMD, IR
from workbench.plugin import EV_SWITCH, Contribution, EventDecl, PropulsionKernels, kernel
import math


# --- constant flow: f = -c mdot0 / m, mdot = mdot0 ---------------------------------------
@kernel
def constant_thrust(t, y, p, o, d, od):
    return -y[IC] * y[IMD] / y[IM], y[IMD]


@kernel
def constant_vjp(t, y, p, o, d, od, wf, wm):
    """wf grad f + wm grad mdot over q = (R, V, m, c, mdot0)."""
    m, c, md = y[IM], y[IC], y[IMD]
    return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, wf * c * md / (m * m), -wf * md / m, -wf * c / m + wm


@kernel
def constant_jacobian(t, y, p, o, d, od, G):
    m, c, md = y[IM], y[IC], y[IMD]
    G[0, 6] += c * md / (m * m)
    G[0, 7] += -md / m
    G[0, 8] += -c / m
    G[1, 8] += 1.0


@kernel
def constant_hessian(t, y, p, o, d, od, wf, wm, H):
    m, c, md = y[IM], y[IC], y[IMD]
    H[6, 6] += wf * (-2.0 * c * md / (m * m * m))
    H[6, 7] += wf * md / (m * m)
    H[7, 6] += wf * md / (m * m)
    H[6, 8] += wf * c / (m * m)
    H[8, 6] += wf * c / (m * m)
    H[7, 8] += -wf / m
    H[8, 7] += -wf / m


CONSTANT = PropulsionKernels(constant_thrust, constant_jacobian, constant_hessian, constant_vjp,
                             depends=("m", "c", "mdot0"))


# --- solar-electric power, eq. (8) -------------------------------------------------------
@kernel
def _zeta(y, zone):
    r = math.sqrt(y[IR] ** 2 + y[IR + 1] ** 2 + y[IR + 2] ** 2)
    z, dz, d2z = solar_power_ratio_piece(r, zone)
    return r, z, dz, d2z


@kernel
def solar_thrust(t, y, p, o, d, od):
    r, z, dz, d2z = _zeta(y, d[od])
    return -y[IC] * y[IMD] * z / y[IM], y[IMD] * z


@kernel
def solar_vjp(t, y, p, o, d, od, wf, wm):
    r, z, dz, d2z = _zeta(y, d[od])
    m, c, md = y[IM], y[IC], y[IMD]
    sr = (wf * (-c * md * dz / m) + wm * md * dz) / r  # times R_i
    return (sr * y[IR], sr * y[IR + 1], sr * y[IR + 2], 0.0, 0.0, 0.0, wf * c * md * z / (m * m),
            -wf * md * z / m, -wf * c * z / m + wm * z)


@kernel
def solar_jacobian(t, y, p, o, d, od, G):
    r, z, dz, d2z = _zeta(y, d[od])
    m, c, md = y[IM], y[IC], y[IMD]
    for i in range(3):
        G[0, i] += -c * md * dz / m * y[IR + i] / r
        G[1, i] += md * dz * y[IR + i] / r
    G[0, 6] += c * md * z / (m * m)
    G[0, 7] += -md * z / m
    G[0, 8] += -c * z / m
    G[1, 8] += z


@kernel
def solar_hessian(t, y, p, o, d, od, wf, wm, H):
    """wf d2f/dq2 + wm d2mdot/dq2 with f = -c mdot0 zeta(r) / m, mdot = mdot0 zeta(r)."""
    r, z, dz, d2z = _zeta(y, d[od])
    m, c, md = y[IM], y[IC], y[IMD]
    # the radial part: d2 zeta/dR_i dR_j = zeta'' R_i R_j / r^2 + zeta' (delta_ij - R_i R_j / r^2) / r
    kf = -c * md / m  # f = kf zeta
    wz = wf * kf + wm * md  # weight of the second derivatives of zeta
    for i in range(3):
        ri = y[IR + i] / r
        for j in range(3):
            rj = y[IR + j] / r
            v = d2z * ri * rj + dz * ((1.0 if i == j else 0.0) - ri * rj) / r
            H[i, j] += wz * v
        # mixed R-m, R-c, R-mdot0
        hm = wf * c * md * dz / (m * m) * ri
        hc = wf * (-md * dz / m) * ri
        hd = (wf * (-c * dz / m) + wm * dz) * ri
        H[i, 6] += hm
        H[6, i] += hm
        H[i, 7] += hc
        H[7, i] += hc
        H[i, 8] += hd
        H[8, i] += hd
    H[6, 6] += wf * (-2.0 * c * md * z / (m * m * m))
    H[6, 7] += wf * md * z / (m * m)
    H[7, 6] += wf * md * z / (m * m)
    H[6, 8] += wf * c * z / (m * m)
    H[8, 6] += wf * c * z / (m * m)
    H[7, 8] += -wf * z / m
    H[8, 7] += -wf * z / m


@kernel
def zone_break(t, y, p, o, d, od, i):
    """> 0 when the radius has left the current piece across break i (0: 0.13 AU, 1: 0.652 AU)."""
    r = math.sqrt(y[IR] ** 2 + y[IR + 1] ** 2 + y[IR + 2] ** 2)
    rb = (R_CUTOFF_AU if i == 0 else R_PLATEAU_AU) * AU
    below = ZONE_CUT if i == 0 else ZONE_PLATEAU  # the piece under break i
    if d[od] <= below:
        return r - rb
    return rb - r


@kernel
def zone_cross(t, y, p, o, d, od, i):
    below = ZONE_CUT if i == 0 else ZONE_PLATEAU
    d[od] = below + 1 if d[od] == below else below
    return 0


@kernel
def zone_initialize(t, y, p, o, d, od):
    d[od] = solar_power_zone(math.sqrt(y[IR] ** 2 + y[IR + 1] ** 2 + y[IR + 2] ** 2))


SOLAR = PropulsionKernels(solar_thrust, solar_jacobian, solar_hessian, solar_vjp,
                          depends=("r", "m", "c", "mdot0"))
ZONE_EVENTS = (EventDecl("power break at 0.13 AU (eq. (8))", zone_break, EV_SWITCH, zone_cross, index=0,
                         tag="power-zone"),
               EventDecl("power break at 0.652 AU (eq. (8))", zone_break, EV_SWITCH, zone_cross, index=1,
                         tag="power-zone"))
assert ZONE_CURVE == ZONE_PLATEAU + 1


class ConstantPower:
    """Electric propulsion at constant power (nuclear-electric): constant thrust and flow."""

    description = "constant power: f = -c mdot0 / m, mdot = mdot0 (eqs. (40), (45))"
    options = ()

    def contribute(self, ctx, label=""):
        return Contribution("propulsion", "constant-power", CONSTANT)


class SolarPower:
    """Solar-electric propulsion: thrust and flow scale with the power ratio of eq. (8)."""

    description = "solar-electric power, eq. (8): zeta(r) with located breaks at 0.13 and 0.652 AU"
    options = ()

    def contribute(self, ctx, label=""):
        return Contribution("propulsion", "solar-power", SOLAR, discrete=(0,), events=ZONE_EVENTS,
                            initialize=zone_initialize)


class Chemical:
    """A chemical (or nuclear thermal) rocket: constant flow; the back-pressure loss p A_e of
    eqs. (21), (22), (40) when the stage has an exit area and the case an atmosphere."""

    description = "chemical rocket: constant flow, thrust less p A_e in the atmosphere (eqs. (21), (22), (40))"
    options = ()

    def contribute(self, ctx, label=""):
        return Contribution("propulsion", "chemical", CONSTANT)
