"""Earth environment and aerodynamic terms of the equation of motion (27), compiled.

NBODY (TN D-7543, l. 300-445) adds to the point-mass and thrust terms of eq. (27):

* the zonal harmonics J2, J3, J4 of the oblate Earth, eqs. (29)-(31), as the difference
  between :func:`workbench.kernels.oblate_earth.acceleration` and the point mass
  (the J3 sign of printed eq. (31) is corrected there);
* drag ``D = -C_D q S_ref V_r / v_r`` (32) with ``q = rho v_r^2 / 2`` (33) and the
  velocity relative to the rotating atmosphere ``V_r = V - omega z x R`` (34);
* lift ``L = l sin(beta) H_r/|H_r| + l cos(beta) B/|B|``, ``l = C_L q S_ref`` (35)-(39);
* the back-pressure loss of the thrust, ``-p A_e / m`` along T (eqs. (21), (40)).

Coefficients, eqs. (23)-(26): ``C_D = C_D0 + C_DI``, ``C_D0 = a1 + a2 M + a3 M^2``,
``C_DI = (a4 + a5 M + a6 M^2) C_L^2``, ``C_L = (a7 + a8 M + a9 M^2) sin(alpha)``, each
``(a, b, c)`` set applying on its Mach interval (NBODY's CD0C, CDIC, CLC format,
l. 1325-1327, stored in the parameter vector by :mod:`workbench.kernels.layout`). Below
the first Mach number the first set applies, above the last one the last set (NBODY
gives no rule; the tables of the examples cover Mach 0 to 100).

Angle of attack. The thrust is along the vehicle axis, so alpha is the angle between
the thrust direction T and V_r (l. 326). Writing ``T_perp = T - (T . v_r_hat) v_r_hat``
(``|T_perp| = sin(alpha)``), the lift of eq. (39) is ``(a7 + a8 M + a9 M^2) q S_ref
T_perp``: for the specified program of eq. (43), ``T_perp = sin(alpha) (sin(beta)
H_r/|H_r| + cos(beta) B/|B|)``, which is eq. (39) term by term; for optimal steering it
orients the lift the same way. Without thrust direction (an unpowered, unsteered phase)
alpha = 0: no lift and no induced drag.

The optimal-control law ignores all of these terms (l. 462): the adjoint equations of
:mod:`workbench.kernels.dynamics` are not changed, and no Jacobian terms are provided
(level 1 then uses finite-difference partials, as NBODY does for NOPT 6 and 7).

Units SI; altitude is ``r - a_ref`` with ``a_ref`` the central body's reference radius
(``P_RBODY``: Table I's a_e = 6 378 160 m for the Earth; Example 4's ALT = R - 6 378 160).
"""

import math

import numpy as np
from numba import njit

from .atmosphere1962 import atmosphere as us1962
from .layout import (
    IM, IMD, IR, IV, MACH_TABLE_LEN, P_AE, P_AEXIT, P_ATMOS, P_J2, P_J3, P_J4, P_MACH_TABLES, P_MU,
    P_OBLATE, P_OMEGA, P_RBODY, P_REFA, TABLE_CD0, TABLE_CDI, TABLE_CL,
)
from .oblate_earth import acceleration as oblate_acceleration

ATM_NONE = 0  # vacuum
ATM_US1962 = 1  # 1962 U.S. Standard Atmosphere (NBODY's WICAO)

# indices of flight_data's output (the atmospheric lines of the full output, l. 1579-1594)
FD_ALT = 0  # altitude r - a_ref, m
FD_PRESSURE = 1  # ambient pressure, Pa
FD_DENSITY = 2  # kg/m^3
FD_SOUND = 3  # speed of sound, m/s
FD_VR = 4  # speed relative to the rotating atmosphere, eq. (34), m/s
FD_RGAMMA = 5  # path angle of V_r above the local horizontal, rad
FD_MACH = 6
FD_Q = 7  # dynamic pressure, eq. (33), Pa
FD_CD = 8  # drag coefficient, eq. (23)
FD_CL = 9  # lift coefficient, eq. (26)
FD_DRAG = 10  # |D|/m, m/s^2
FD_LIFT = 11  # l/m, m/s^2
FD_HEAT = 12  # heating rate per unit mass rho v_r^3 / m, W/m^2/kg
FD_PUSH = 13  # thrust acceleration a of eq. (40), m/s^2
FD_GLOAD = 14  # thrust plus aerodynamic acceleration along the vehicle axis, in g
FD_LATITUDE = 15  # geocentric latitude, rad
FD_LONGITUDE = 16  # east longitude in the rotating frame (Earth-fixed at t = 0), rad
FD_ALPHA = 17  # angle of attack (T to V_r), rad
N_FLIGHT_DATA = 18

G0 = 9.80665  # m/s^2, the g of the printed G (Example 4: (PUSH - DRAG)/9.80665)


@njit(cache=True)
def atmosphere(code, alt):
    """``(T, p, rho, a)`` of atmosphere model ``code`` at altitude ``alt`` (m).

    ATM_US1962: the 1962 U.S. Standard Atmosphere (:mod:`atmosphere1962`; vacuum above
    700 km; below its -5 km floor the floor values, so that a trajectory that dips into
    the ground fails on its own terms rather than on NaNs). ATM_NONE: vacuum, a = 0.
    """
    if code == ATM_US1962:
        return us1962(max(alt, -5000.0))
    return 0.0, 0.0, 0.0, 0.0


@njit(cache=True)
def mach_table(p, table, mach):
    """Quadratic of Mach number from table ``table`` of p (eqs. (24)-(26)); 0 if empty.

    Interval i, ``M_i < M <= M_(i+1)``, uses its ``(a, b, c)``: ``a + b M + c M^2``.
    """
    base = P_MACH_TABLES + table * MACH_TABLE_LEN
    n = int(p[base])
    if n == 0:
        return 0.0
    k = base + 1
    for i in range(n - 1):
        if mach <= p[base + 1 + 4 * (i + 1)]:
            break
        k = base + 1 + 4 * (i + 1)
    return p[k + 1] + mach * (p[k + 2] + mach * p[k + 3])


@njit(cache=True)
def air_data(y, p):
    """``(alt, pressure, rho, a, vrx, vry, vrz, v_r)`` at state y: eq. (34) and the atmosphere."""
    x, yy, z = y[IR], y[IR + 1], y[IR + 2]
    r = math.sqrt(x * x + yy * yy + z * z)
    alt = r - p[P_RBODY]
    _, pres, rho, a = atmosphere(int(p[P_ATMOS]), alt)
    om = p[P_OMEGA]
    vrx = y[IV] + om * yy  # (34a)
    vry = y[IV + 1] - om * x  # (34b)
    vrz = y[IV + 2]  # (34c)
    vr = math.sqrt(vrx * vrx + vry * vry + vrz * vrz)
    return alt, pres, rho, a, vrx, vry, vrz, vr


@njit(cache=True)
def aerodynamics(y, p, T, out, o):
    """Add the drag and lift accelerations ``(D + L)/m`` (eqs. (32)-(39)) to ``out[o:o+3]``.

    ``T`` is the unit thrust (vehicle-axis) vector as a 3-tuple, zero when there is none. Returns
    ``(mach, q, C_D, C_L, |D|/m, l/m, alpha)``: the coefficients at the current Mach
    number also where ``q S_ref`` is zero (Example 4 prints CD in its vacuum phase).
    """
    alt, pres, rho, a, vrx, vry, vrz, vr = air_data(y, p)
    mach = vr / a if a > 0.0 else 0.0
    ux = uy = uz = px = py = pz = 0.0
    alpha = 0.0
    if vr > 0.0:
        ux, uy, uz = vrx / vr, vry / vr, vrz / vr
        tv = T[0] * ux + T[1] * uy + T[2] * uz
        px, py, pz = T[0] - tv * ux, T[1] - tv * uy, T[2] - tv * uz  # T_perp
        if px != 0.0 or py != 0.0 or pz != 0.0:
            alpha = math.atan2(math.sqrt(px * px + py * py + pz * pz), tv)
    cl0 = mach_table(p, TABLE_CL, mach)
    cl = cl0 * math.sin(alpha)  # (26)
    cd = mach_table(p, TABLE_CD0, mach) + mach_table(p, TABLE_CDI, mach) * cl * cl  # (23)-(25)
    q = 0.5 * rho * vr * vr  # (33)
    qs_m = q * p[P_REFA] / y[IM]
    drag = cd * qs_m  # |D|/m, (32)
    lift = cl * qs_m  # l/m, (38)
    lk = cl0 * qs_m  # (39): T_perp carries sin(alpha) and the beta orientation
    out[o] += -drag * ux + lk * px
    out[o + 1] += -drag * uy + lk * py
    out[o + 2] += -drag * uz + lk * pz
    return mach, q, cd, cl, drag, lift, alpha


@njit(cache=True)
def earth_acceleration(y, p, thrusting, T, dy):
    """Add the Earth and aerodynamic terms of eq. (27) to ``dy`` (velocity slots).

    The one call from :func:`workbench.kernels.dynamics.rhs`, made only when
    ``p[P_EARTH]`` is set. ``thrusting``: engine on (then ``T`` is the unit thrust
    vector); the pressure loss ``-p A_e/m T`` of eq. (40) applies while propellant flows.
    """
    if p[P_OBLATE] != 0.0:
        # J2-J4 part of eqs. (29)-(31): the oblate acceleration less the point mass
        x, yy, z = y[IR], y[IR + 1], y[IR + 2]
        mu, ae = p[P_MU], p[P_AE]
        ax, ay, az = oblate_acceleration(x, yy, z, mu, ae, p[P_J2], p[P_J3], p[P_J4])
        bx, by, bz = oblate_acceleration(x, yy, z, mu, ae, 0.0, 0.0, 0.0)
        dy[IV] += ax - bx
        dy[IV + 1] += ay - by
        dy[IV + 2] += az - bz
    if p[P_ATMOS] == 0.0:
        return
    if p[P_REFA] > 0.0:
        aerodynamics(y, p, T, dy, IV)
    if thrusting and p[P_AEXIT] > 0.0 and y[IMD] != 0.0:
        loss = back_pressure(y, p) / y[IM]  # p A_e / m, eq. (40)
        dy[IV] -= loss * T[0]
        dy[IV + 1] -= loss * T[1]
        dy[IV + 2] -= loss * T[2]


@njit(cache=True)
def back_pressure(y, p):
    """The thrust loss ``p A_e`` (N) of eq. (21) at state y: ambient pressure times A_e."""
    alt = math.sqrt(y[IR] ** 2 + y[IR + 1] ** 2 + y[IR + 2] ** 2) - p[P_RBODY]
    return atmosphere(int(p[P_ATMOS]), alt)[1] * p[P_AEXIT]


@njit(cache=True)
def flight_data(t, y, p, T, push_vacuum, flowing, out):
    """The atmospheric-flight outputs of the full output (l. 1579-1594) into ``out``.

    ``T`` is the unit thrust vector (zero without thrust), ``push_vacuum`` the first term
    of eq. (40), ``-eps c mdot0 zeta / m`` (m/s^2), ``flowing`` whether propellant flows
    (then the pressure loss applies). ``out[FD_*]``, SI and radians. HEAT is
    ``rho v_r^3 / m``, which reproduces every printed HEAT of Example 4 (0.1219146 at
    t = 20 s, l. 2598). G is the acceleration along the vehicle axis,
    ``(a + (D + L).T)/g``, Example 4's ``(PUSH - DRAG)/9.80665`` at zero angle of attack
    (inventory sec. 6.1).
    """
    for i in range(N_FLIGHT_DATA):
        out[i] = 0.0
    x, yy, z = y[IR], y[IR + 1], y[IR + 2]
    r = math.sqrt(x * x + yy * yy + z * z)
    alt, pres, rho, a, vrx, vry, vrz, vr = air_data(y, p)
    out[FD_ALT] = alt
    out[FD_PRESSURE] = pres
    out[FD_DENSITY] = rho
    out[FD_SOUND] = a
    out[FD_VR] = vr
    if vr > 0.0:
        s = (x * vrx + yy * vry + z * vrz) / (r * vr)
        out[FD_RGAMMA] = math.asin(min(1.0, max(-1.0, s)))
    out[FD_LATITUDE] = math.asin(z / r)
    lon = math.atan2(yy, x) - p[P_OMEGA] * t
    out[FD_LONGITUDE] = lon - 2.0 * math.pi * math.floor((lon + math.pi) / (2.0 * math.pi))
    acc = np.zeros(3)
    mach, q, cd, cl, drag, lift, alpha = aerodynamics(y, p, T, acc, 0)
    out[FD_MACH] = mach
    out[FD_Q] = q
    out[FD_CD] = cd
    out[FD_CL] = cl
    out[FD_DRAG] = drag
    out[FD_LIFT] = lift
    out[FD_HEAT] = rho * vr * vr * vr / y[IM]
    out[FD_ALPHA] = alpha
    push = push_vacuum
    if flowing and p[P_AEXIT] > 0.0:
        push -= pres * p[P_AEXIT] / y[IM]
    out[FD_PUSH] = push
    along = acc[0] * T[0] + acc[1] * T[1] + acc[2] * T[2]
    if T[0] == 0.0 and T[1] == 0.0 and T[2] == 0.0:
        along = -drag  # no vehicle axis: take it along V_r
    out[FD_GLOAD] = (push + along) / G0
