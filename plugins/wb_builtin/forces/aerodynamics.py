"""Drag and lift from Mach tables, TN D-7543 eqs. (23)-(26), (32)-(39).

``a = Q (-C_D u_r + l0 T_perp)`` with ``Q = q S_ref / m``, ``q = rho v_r^2 / 2`` (33),
``V_r = V - omega z x R`` (34), ``u_r = V_r / v_r``, ``T_perp = u - (u . u_r) u_r`` for the
unit thrust (vehicle-axis) direction u, ``C_L = l0(M) |T_perp|`` (26, |T_perp| = sin alpha),
``C_D = c0(M) + ci(M) C_L^2`` (23)-(25); each coefficient function is NBODY's quadratic in
Mach number on its interval (CD0C, CDIC, CLC, l. 1325-1327). The lift of eq. (39) is
``l0 Q T_perp`` (for eq. (43)'s program T_perp = sin(alpha) (sin(beta) H/|H| + cos(beta)
B/|B|), eq. (39) term by term). Without thrust direction (an unpowered phase) u = 0: no
lift and no induced drag.

The atmosphere is a service (``atmospheres`` plugin, the 1962 U.S. Standard Atmosphere
by default): it gives (T, p, rho, a) and their altitude derivatives, from which the
Jacobian is analytic:

* ``da/dV_r = A dQ/dV_r + Q dA/dV_r`` with ``A = -C_D u_r + l0 T_perp``,
  ``dQ/dV_r = 2 Q u_r^T / v_r``, ``du_r/dV_r = P / v_r`` (P = I - u_r u_r^T),
  ``dT_perp/dV_r = -(u_r T_perp^T + (u . u_r) P) / v_r``, ``d|T_perp|^2/dV_r = -2 (u . u_r) T_perp^T / v_r``,
  ``dM/dV_r = u_r^T / a``;
* ``da/dh = A Q rho'/rho + Q (-u_r dC_D/dM + T_perp l0') dM/dh`` with ``dM/dh = -M a'/a``;
* ``da/dR = da/dh R^T/r + da/dV_r dV_r/dR``, ``dV_r/dR = [[0, omega, 0], [-omega, 0, 0], [0, 0, 0]]``;
  ``da/dV = da/dV_r``; ``da/dm = -a/m``;
* ``da/du = Q (-2 ci l0^2 u_r T_perp^T + l0 P)``.

Its quantities (Mach number, dynamic pressure, coefficients, ...) are the atmospheric
lines of NBODY's full output (l. 1579-1594). Outside NBODY's reduced adjoints (l. 462).
"""

from __future__ import annotations

import math

from workbench.plugin import ForceKernels, ForceTerm, Option, P_OMEGA, QuantityDecl, kernel

TABLE_LEN = 50  # n and the NBODY words of one Mach table: at most 12 intervals (Table III)
CD0, CDI, CL = 0, 1, 2


@kernel
def mach_poly(p, base, mach):
    """(value, d/dM) of the quadratic of Mach number of table ``base`` (eqs. (24)-(26));
    interval i, M_i < M <= M_(i+1), uses its (a, b, c); before M_1 the first, after the last
    the last (NBODY gives no rule; its tables cover Mach 0 to 100); (0, 0) if empty."""
    n = int(p[base])
    if n == 0:
        return 0.0, 0.0
    k = base + 1
    for i in range(n - 1):
        if mach <= p[base + 1 + 4 * (i + 1)]:
            break
        k = base + 1 + 4 * (i + 1)
    b, c = p[k + 2], p[k + 3]
    return p[k + 1] + mach * (b + mach * c), b + 2.0 * c * mach


@kernel
def relative_velocity(y, p):
    om = p[P_OMEGA]
    return y[3] + om * y[1], y[4] - om * y[0], y[5]


@kernel
def _coefficients(y, u, p, o, sv):
    """(v_r, u_r, M, Q, c0, c0', ci, ci', l0, l0', tv, T_perp, |T_perp|^2, C_D)."""
    vrx, vry, vrz = relative_velocity(y, p)
    vr = math.sqrt(vrx * vrx + vry * vry + vrz * vrz)
    ur = (vrx / vr, vry / vr, vrz / vr) if vr > 0.0 else (0.0, 0.0, 0.0)
    a_s = sv[3]
    mach = vr / a_s if a_s > 0.0 else 0.0
    c0, dc0 = mach_poly(p, o + 1 + CD0 * TABLE_LEN, mach)
    ci, dci = mach_poly(p, o + 1 + CDI * TABLE_LEN, mach)
    l0, dl0 = mach_poly(p, o + 1 + CL * TABLE_LEN, mach)
    tv = u[0] * ur[0] + u[1] * ur[1] + u[2] * ur[2]
    tp = (u[0] - tv * ur[0], u[1] - tv * ur[1], u[2] - tv * ur[2])
    tp2 = tp[0] * tp[0] + tp[1] * tp[1] + tp[2] * tp[2]
    cd = c0 + ci * l0 * l0 * tp2
    q_over_m = 0.5 * sv[2] * vr * vr * p[o] / y[6]
    return vr, ur, mach, q_over_m, c0, dc0, ci, dci, l0, dl0, tv, tp, tp2, cd


@kernel
def acceleration(t, y, u, p, o, d, od, sv):
    if p[o] == 0.0 or sv[2] == 0.0:
        return 0.0, 0.0, 0.0
    vr, ur, mach, Q, c0, dc0, ci, dci, l0, dl0, tv, tp, tp2, cd = _coefficients(y, u, p, o, sv)
    return (Q * (-cd * ur[0] + l0 * tp[0]), Q * (-cd * ur[1] + l0 * tp[1]), Q * (-cd * ur[2] + l0 * tp[2]))


@kernel
def jacobian(t, y, u, p, o, d, od, sv, J):
    if p[o] == 0.0 or sv[2] == 0.0:
        return
    vr, ur, mach, Q, c0, dc0, ci, dci, l0, dl0, tv, tp, tp2, cd = _coefficients(y, u, p, o, sv)
    if vr == 0.0:
        return
    a_s, rho, drho, da_s = sv[3], sv[2], sv[6], sv[7]
    om = p[P_OMEGA]
    A = (-cd * ur[0] + l0 * tp[0], -cd * ur[1] + l0 * tp[1], -cd * ur[2] + l0 * tp[2])
    cd_m = dc0 + (dci * l0 * l0 + 2.0 * ci * l0 * dl0) * tp2
    cd_t2 = ci * l0 * l0
    dm_dvr = 1.0 / a_s if a_s > 0.0 else 0.0  # times u_r
    dm_dh = -mach * da_s / a_s if a_s > 0.0 else 0.0
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    for i in range(3):
        jv0 = _dvr(i, 0, A, ur, tp, tv, vr, Q, cd, cd_m, cd_t2, l0, dl0, dm_dvr)
        jv1 = _dvr(i, 1, A, ur, tp, tv, vr, Q, cd, cd_m, cd_t2, l0, dl0, dm_dvr)
        jv2 = _dvr(i, 2, A, ur, tp, tv, vr, Q, cd, cd_m, cd_t2, l0, dl0, dm_dvr)
        dah = A[i] * Q * (drho / rho) + Q * (-ur[i] * cd_m + tp[i] * dl0) * dm_dh
        # R: through the altitude and through V_r = V - omega z x R
        J[i, 0] += dah * y[0] / r - om * jv1
        J[i, 1] += dah * y[1] / r + om * jv0
        J[i, 2] += dah * y[2] / r
        J[i, 3] += jv0
        J[i, 4] += jv1
        J[i, 5] += jv2
        for j in range(3):
            pij = (1.0 if i == j else 0.0) - ur[i] * ur[j]
            J[i, 7 + j] += Q * (-2.0 * cd_t2 * ur[i] * tp[j] + l0 * pij)
        J[i, 6] += -Q * A[i] / y[6]


@kernel
def _dvr(i, j, A, ur, tp, tv, vr, Q, cd, cd_m, cd_t2, l0, dl0, dm_dvr):
    """d a_i / d V_r,j."""
    pij = (1.0 if i == j else 0.0) - ur[i] * ur[j]
    dcd = cd_m * dm_dvr * ur[j] - 2.0 * cd_t2 * tv * tp[j] / vr
    dtp = -(ur[i] * tp[j] + tv * pij) / vr
    dA = -ur[i] * dcd - cd * pij / vr + tp[i] * dl0 * dm_dvr * ur[j] + l0 * dtp
    return A[i] * 2.0 * Q * ur[j] / vr + Q * dA


# --- the atmospheric-flight quantities (NBODY's full-output lines, l. 1579-1594) -----------
@kernel
def q_pressure(t, y, c, p, o, d, od, sv):
    return sv[1]


@kernel
def q_density(t, y, c, p, o, d, od, sv):
    return sv[2]


@kernel
def q_sound(t, y, c, p, o, d, od, sv):
    return sv[3]


@kernel
def q_relative_speed(t, y, c, p, o, d, od, sv):
    vrx, vry, vrz = relative_velocity(y, p)
    return math.sqrt(vrx * vrx + vry * vry + vrz * vrz)


@kernel
def q_relative_path_angle(t, y, c, p, o, d, od, sv):
    vrx, vry, vrz = relative_velocity(y, p)
    vr = math.sqrt(vrx * vrx + vry * vry + vrz * vrz)
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    if vr == 0.0:
        return 0.0
    return math.asin(min(1.0, max(-1.0, (y[0] * vrx + y[1] * vry + y[2] * vrz) / (r * vr))))


@kernel
def q_mach(t, y, c, p, o, d, od, sv):
    vrx, vry, vrz = relative_velocity(y, p)
    return math.sqrt(vrx * vrx + vry * vry + vrz * vrz) / sv[3] if sv[3] > 0.0 else 0.0


@kernel
def q_dynamic_pressure(t, y, c, p, o, d, od, sv):
    vrx, vry, vrz = relative_velocity(y, p)
    return 0.5 * sv[2] * (vrx * vrx + vry * vry + vrz * vrz)


@kernel
def q_drag_coefficient(t, y, c, p, o, d, od, sv):
    return _coefficients(y, (c[0], c[1], c[2]), p, o, sv)[13]


@kernel
def q_lift_coefficient(t, y, c, p, o, d, od, sv):
    k = _coefficients(y, (c[0], c[1], c[2]), p, o, sv)
    return k[8] * math.sqrt(k[12])


@kernel
def q_drag_acceleration(t, y, c, p, o, d, od, sv):
    k = _coefficients(y, (c[0], c[1], c[2]), p, o, sv)
    return k[13] * k[3]


@kernel
def q_lift_acceleration(t, y, c, p, o, d, od, sv):
    k = _coefficients(y, (c[0], c[1], c[2]), p, o, sv)
    return k[8] * math.sqrt(k[12]) * k[3]


@kernel
def q_heating_rate(t, y, c, p, o, d, od, sv):
    vrx, vry, vrz = relative_velocity(y, p)
    vr = math.sqrt(vrx * vrx + vry * vry + vrz * vrz)
    return sv[2] * vr * vr * vr / y[6]


@kernel
def q_angle_of_attack(t, y, c, p, o, d, od, sv):
    k = _coefficients(y, (c[0], c[1], c[2]), p, o, sv)
    if k[12] == 0.0:
        return 0.0
    return math.atan2(math.sqrt(k[12]), k[10])


_OWNER = ("forces", "aerodynamics")


def _aq(name, fn, si, unit, text, nbody="", scale=1.0, path_angle=False):
    return QuantityDecl(name, fn, si, unit, text, owner=_OWNER, services=("atmosphere",), nbody=nbody,
                        scale=scale, path_angle=path_angle)


QUANTITIES = (
    _aq("pressure", q_pressure, "Pa", "Pa", "ambient pressure (atmosphere model)", "PRESS, 1278", 1e4),
    _aq("density", q_density, "kg/m^3", "kg/m^3", "atmospheric density rho", "DENSITY, 1277"),
    _aq("speed_of_sound", q_sound, "m/s", "m/s", "speed of sound (atmosphere model)", "", 300.0),
    _aq("relative_speed", q_relative_speed, "m/s", "m/s", "speed relative to the rotating atmosphere, eq. (34)",
        "VQ, 1304", 1e3),
    _aq("relative_path_angle", q_relative_path_angle, "rad", "deg", "path angle of the relative velocity",
        "R PATH ANGLE", 1.0, path_angle=True),
    _aq("mach", q_mach, "1", "1", "Mach number v_r / a", "VMACH, 1306"),
    _aq("dynamic_pressure", q_dynamic_pressure, "Pa", "Pa", "dynamic pressure q = rho v_r^2 / 2, eq. (33)",
        "Q, 1281", 1e4),
    _aq("drag_coefficient", q_drag_coefficient, "1", "1", "drag coefficient C_D, eqs. (23)-(25)", "CD, 1275"),
    _aq("lift_coefficient", q_lift_coefficient, "1", "1", "lift coefficient C_L, eq. (26)", "CL, 1276"),
    _aq("drag_acceleration", q_drag_acceleration, "m/s^2", "m/s^2", "drag acceleration |D|/m, eq. (32)",
        "TDRAG, 1299"),
    _aq("lift_acceleration", q_lift_acceleration, "m/s^2", "m/s^2", "lift acceleration l/m, eq. (38)",
        "TLIFT, 1300"),
    _aq("heating_rate", q_heating_rate, "W/m^2 kg", "W/m^2 kg", "heating rate per unit mass rho v_r^3 / m",
        "HEATR, 1293", 1e-3),
    _aq("angle_of_attack", q_angle_of_attack, "rad", "deg", "angle between the thrust axis and V_r"),
)


class Aerodynamics(ForceTerm):
    """Drag and lift of the stage's Mach tables, eqs. (23)-(26), (32)-(39).

    Coefficients from the vehicle's Mach tables (``vehicle.aerodynamics``: CD0C, CDIC,
    CLC), each stage's ``reference_area``; the atmosphere is a plugin of kind
    ``atmospheres`` (the 1962 U.S. Standard Atmosphere by default, NBODY's WICAO), rotating
    with the central body when ``earth-rotation`` is used. The chemical stages' thrust loss
    p A_e uses the same atmosphere.
    """

    description = "drag and lift from Mach tables, eqs. (23)-(26), (32)-(39)"
    options = (
        Option("atmosphere", str, "us1962", plugin_kind="atmospheres",
               description="atmosphere model (workbench plugins: atmospheres)"),
    )
    kernels = ForceKernels(acceleration, jacobian, depends=("r", "v", "m", "u"), services=("atmosphere",))
    category = "surface"

    def __init__(self, atmosphere="us1962"):
        super().__init__(atmosphere=atmosphere)

    def service_uses(self):
        return {"atmosphere": ("atmospheres", self.atmosphere)}

    def stage_parameters(self, case, stage_index, inputs):
        """[S_ref of the stage, the three Mach tables]."""
        import numpy as np  # here, not at import: the quantity catalogue reads this module's QUANTITIES

        out = np.zeros(1 + 3 * TABLE_LEN)
        out[0] = inputs.get(f"stage[{stage_index}].reference_area", 0.0)
        for k, words in enumerate(case.mach_tables):
            base = 1 + k * TABLE_LEN
            out[base] = (len(words) - 1) // 4 if words else 0
            out[base + 1:base + 1 + len(words)] = words
        return out

    def contribute(self, ctx, label):
        c = super().contribute(ctx, label)
        i = ctx.stage.index
        c.size = 1 + 3 * TABLE_LEN
        c.pack = lambda inputs, y0: self.stage_parameters(ctx.case, i, inputs)
        return c
