"""Built-in trajectory quantities: compiled values (and gradients) of the state.

Registered through the entry-point group ``workbench.quantities`` like any plugin's. The
kernels take ``(t, y, c, p, o, d, od)``: the state block, the stage summary ``c``
(:mod:`workbench.kernels.layout` C_*), the parameter vector with the central body's
header, and the discrete state (the travel angle counts revolutions in ``d[D_REVS]``:
NBODY's THETA reaches 262 deg in Example 3). Angles are in radians; the catalogue
converts at the edge. The NBODY COMMON location each replaces is in ``nbody``.
"""

from __future__ import annotations

import math

from workbench.kernels.layout import C_SURFACE, C_THRUST, C_U, D_REVS, NY
from workbench.plugin import ILM, ILR, ILV, IM, IR, IV, P_MU, P_OMEGA, P_RADIUS, QuantityDecl, kernel

from .controls.primer import kappa, kappa_dot

G0 = 9.80665  # m/s^2, the g of NBODY's printed G (Example 4: (PUSH - DRAG)/9.80665)


@kernel
def _zero(g):
    for i in range(NY):
        g[i] = 0.0


@kernel
def q_time(t, y, c, p, o, d, od):
    return t


@kernel
def q_r(t, y, c, p, o, d, od):
    return math.sqrt(y[IR] ** 2 + y[IR + 1] ** 2 + y[IR + 2] ** 2)


@kernel
def g_r(t, y, c, p, o, d, od, g):
    _zero(g)
    r = q_r(t, y, c, p, o, d, od)
    for i in range(3):
        g[IR + i] = y[IR + i] / r


@kernel
def q_v(t, y, c, p, o, d, od):
    return math.sqrt(y[IV] ** 2 + y[IV + 1] ** 2 + y[IV + 2] ** 2)


@kernel
def g_v(t, y, c, p, o, d, od, g):
    _zero(g)
    v = q_v(t, y, c, p, o, d, od)
    for i in range(3):
        g[IV + i] = y[IV + i] / v


@kernel
def q_gamma(t, y, c, p, o, d, od):
    r = q_r(t, y, c, p, o, d, od)
    v = q_v(t, y, c, p, o, d, od)
    s = (y[IR] * y[IV] + y[IR + 1] * y[IV + 1] + y[IR + 2] * y[IV + 2]) / (r * v)
    return math.asin(min(1.0, max(-1.0, s)))


@kernel
def g_gamma(t, y, c, p, o, d, od, g):
    """d gamma/dy with sin gamma = R.V/(r v)."""
    _zero(g)
    r = q_r(t, y, c, p, o, d, od)
    v = q_v(t, y, c, p, o, d, od)
    rv = y[IR] * y[IV] + y[IR + 1] * y[IV + 1] + y[IR + 2] * y[IV + 2]
    s = rv / (r * v)
    cg = math.sqrt(max(1e-300, 1.0 - s * s))
    for i in range(3):
        g[IR + i] = (y[IV + i] / (r * v) - s * y[IR + i] / (r * r)) / cg
        g[IV + i] = (y[IR + i] / (r * v) - s * y[IV + i] / (v * v)) / cg


@kernel
def q_theta(t, y, c, p, o, d, od):
    """Travel angle from the x axis, counting revolutions (the counter event of the
    generated dynamics adds 2 pi at each crossing of the negative x axis)."""
    return math.atan2(y[IR + 1], y[IR]) + 2.0 * math.pi * d[D_REVS]


@kernel
def g_theta(t, y, c, p, o, d, od, g):
    _zero(g)
    rho2 = y[IR] ** 2 + y[IR + 1] ** 2
    g[IR] = -y[IR + 1] / rho2
    g[IR + 1] = y[IR] / rho2


@kernel
def q_x(t, y, c, p, o, d, od):
    return y[IR]


@kernel
def q_y(t, y, c, p, o, d, od):
    return y[IR + 1]


@kernel
def q_z(t, y, c, p, o, d, od):
    return y[IR + 2]


@kernel
def q_vx(t, y, c, p, o, d, od):
    return y[IV]


@kernel
def q_vy(t, y, c, p, o, d, od):
    return y[IV + 1]


@kernel
def q_vz(t, y, c, p, o, d, od):
    return y[IV + 2]


@kernel
def q_mass(t, y, c, p, o, d, od):
    return y[IM]


@kernel
def q_energy(t, y, c, p, o, d, od):
    return 0.5 * (y[IV] ** 2 + y[IV + 1] ** 2 + y[IV + 2] ** 2) - p[P_MU] / q_r(t, y, c, p, o, d, od)


@kernel
def q_altitude(t, y, c, p, o, d, od):
    return q_r(t, y, c, p, o, d, od) - p[P_RADIUS]


@kernel
def q_latitude(t, y, c, p, o, d, od):
    return math.asin(y[IR + 2] / q_r(t, y, c, p, o, d, od))


@kernel
def q_longitude(t, y, c, p, o, d, od):
    """East longitude in the frame rotating with the central body (Earth-fixed at t = 0)."""
    lon = math.atan2(y[IR + 1], y[IR]) - p[P_OMEGA] * t
    return lon - 2.0 * math.pi * math.floor((lon + math.pi) / (2.0 * math.pi))


# --- costates ---------------------------------------------------------------------------
@kernel
def q_kappa(t, y, c, p, o, d, od):
    return kappa(y)


@kernel
def q_kappa_dot(t, y, c, p, o, d, od):
    return kappa_dot(y)


@kernel
def q_lambda(t, y, c, p, o, d, od):
    return math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)


@kernel
def q_lambda_m(t, y, c, p, o, d, od):
    return y[ILM]


@kernel
def q_psi(t, y, c, p, o, d, od):
    return math.atan2(y[ILV + 1], y[ILV])


@kernel
def q_psi_dot(t, y, c, p, o, d, od):
    """psi = atan2(l2, l1); psi' = (l1 l2' - l2 l1') / lambda^2 with Lambda' = -Lambda_r
    (the point-mass adjoint; NBODY's DPSI)."""
    l1, l2 = y[ILV], y[ILV + 1]
    return (l2 * y[ILR] - l1 * y[ILR + 1]) / (l1 * l1 + l2 * l2)


@kernel
def q_primer_over_lambda_m_x(t, y, c, p, o, d, od):
    return y[ILV] / y[ILM]


@kernel
def q_primer_over_lambda_m_y(t, y, c, p, o, d, od):
    return y[ILV + 1] / y[ILM]


@kernel
def q_primer_over_lambda_m_z(t, y, c, p, o, d, od):
    return y[ILV + 2] / y[ILM]


@kernel
def q_lambda_v_x(t, y, c, p, o, d, od):
    return y[ILV]


@kernel
def q_lambda_v_y(t, y, c, p, o, d, od):
    return y[ILV + 1]


@kernel
def q_lambda_v_z(t, y, c, p, o, d, od):
    return y[ILV + 2]


@kernel
def q_lambda_r_x(t, y, c, p, o, d, od):
    return y[ILR]


@kernel
def q_lambda_r_y(t, y, c, p, o, d, od):
    return y[ILR + 1]


@kernel
def q_lambda_r_z(t, y, c, p, o, d, od):
    return y[ILR + 2]


# --- gradients of the state components: unit vectors (exact, and no differences to fly) -----
@kernel
def _unit(g, i):
    _zero(g)
    g[i] = 1.0


@kernel
def g_x(t, y, c, p, o, d, od, g):
    _unit(g, IR)


@kernel
def g_y(t, y, c, p, o, d, od, g):
    _unit(g, IR + 1)


@kernel
def g_z(t, y, c, p, o, d, od, g):
    _unit(g, IR + 2)


@kernel
def g_vx(t, y, c, p, o, d, od, g):
    _unit(g, IV)


@kernel
def g_vy(t, y, c, p, o, d, od, g):
    _unit(g, IV + 1)


@kernel
def g_vz(t, y, c, p, o, d, od, g):
    _unit(g, IV + 2)


@kernel
def g_mass(t, y, c, p, o, d, od, g):
    _unit(g, IM)


@kernel
def g_lambda_m(t, y, c, p, o, d, od, g):
    _unit(g, ILM)


@kernel
def g_lambda_v_x(t, y, c, p, o, d, od, g):
    _unit(g, ILV)


@kernel
def g_lambda_v_y(t, y, c, p, o, d, od, g):
    _unit(g, ILV + 1)


@kernel
def g_lambda_v_z(t, y, c, p, o, d, od, g):
    _unit(g, ILV + 2)


@kernel
def g_lambda_r_x(t, y, c, p, o, d, od, g):
    _unit(g, ILR)


@kernel
def g_lambda_r_y(t, y, c, p, o, d, od, g):
    _unit(g, ILR + 1)


@kernel
def g_lambda_r_z(t, y, c, p, o, d, od, g):
    _unit(g, ILR + 2)


# --- thrust and loads, from the stage summary --------------------------------------------
@kernel
def q_engine(t, y, c, p, o, d, od):
    """1 while the engine is on (a thrust direction), 0 otherwise."""
    return 1.0 if (c[C_U] != 0.0 or c[C_U + 1] != 0.0 or c[C_U + 2] != 0.0) else 0.0


@kernel
def q_throttle(t, y, c, p, o, d, od):
    """The engine factor: 1 or 0 with a bang-bang engine, u in [0, 1] with a smoothed throttle."""
    return math.sqrt(c[C_U] ** 2 + c[C_U + 1] ** 2 + c[C_U + 2] ** 2)


@kernel
def _axis(y, c, p):
    """The vehicle axis: the thrust direction, or V_r without thrust."""
    ux, uy, uz = c[C_U], c[C_U + 1], c[C_U + 2]
    n = math.sqrt(ux * ux + uy * uy + uz * uz)
    if n > 0.0:
        return ux / n, uy / n, uz / n
    om = p[P_OMEGA]
    vx, vy, vz = y[IV] + om * y[IR + 1], y[IV + 1] - om * y[IR], y[IV + 2]
    v = math.sqrt(vx * vx + vy * vy + vz * vz)
    return vx / v, vy / v, vz / v


@kernel
def q_thrust_angle(t, y, c, p, o, d, od):
    """Angle from the air-relative velocity V_r to the thrust, signed about +z (0 without
    thrust): the programmed alpha of a specified stage (eq. (43))."""
    if q_engine(t, y, c, p, o, d, od) == 0.0:
        return 0.0
    om = p[P_OMEGA]
    vx, vy, vz = y[IV] + om * y[IR + 1], y[IV + 1] - om * y[IR], y[IV + 2]
    ux, uy, uz = c[C_U], c[C_U + 1], c[C_U + 2]
    dot = (ux * vx + uy * vy + uz * vz) / (math.sqrt(ux * ux + uy * uy + uz * uz) *
                                           math.sqrt(vx * vx + vy * vy + vz * vz))
    a = math.acos(min(1.0, max(-1.0, dot)))
    return a if vx * uy - vy * ux >= 0.0 else -a


@kernel
def q_thrust_acceleration(t, y, c, p, o, d, od):
    """Thrust acceleration a of eq. (40): along the thrust, the p A_e loss included."""
    if q_engine(t, y, c, p, o, d, od) == 0.0:
        return 0.0
    ax, ay, az = _axis(y, c, p)
    return c[C_THRUST] * ax + c[C_THRUST + 1] * ay + c[C_THRUST + 2] * az


@kernel
def q_axial_load(t, y, c, p, o, d, od):
    """Thrust and surface accelerations along the vehicle axis, in g (NBODY's G: Example 4's
    (PUSH - DRAG)/9.80665 at zero angle of attack, inventory sec. 6.1)."""
    ax, ay, az = _axis(y, c, p)
    s = 0.0
    for i in range(3):
        s += (c[C_THRUST + i] + c[C_SURFACE + i]) * (ax if i == 0 else ay if i == 1 else az)
    return s / G0


def _q(name, fn, si, unit, text, nbody="", scale=1.0, gradient=None, path_angle=False, aliases=()):
    return QuantityDecl(name, fn, si, unit, text, gradient=gradient, nbody=nbody, scale=scale,
                        path_angle=path_angle, aliases=aliases)


QUANTITIES = (
    _q("time", q_time, "s", "s", "flight time", "TIME, 1507", 1e6, aliases=("t",)),
    _q("r", q_r, "m", "m", "distance from the central body", "RADIUS 480, RMAG(1) 1255", 1e11, g_r,
       aliases=("radius",)),
    _q("v", q_v, "m/s", "m/s", "speed (with an analytic capture, the modified speed of eq. (62))", "VEL, 493",
       1e4, g_v, aliases=("speed",)),
    _q("gamma", q_gamma, "rad", "deg", "path angle above the local horizontal (with an analytic capture, of "
       "the modified velocity of eq. (62))", "PATH, 479", 1.0, g_gamma, path_angle=True,
       aliases=("path_angle",)),
    _q("theta", q_theta, "rad", "deg", "travel angle from the x axis, counting revolutions", "THETA, 485", 1.0,
       g_theta),
    _q("x", q_x, "m", "m", "position, x component", "X, 487", 1e11, g_x),
    _q("y", q_y, "m", "m", "position, y component", "Y, 488", 1e11, g_y),
    _q("z", q_z, "m", "m", "position, z component", "Z, 489", 1e11, g_z),
    _q("vx", q_vx, "m/s", "m/s", "velocity, x component", "VX, 490", 1e4, g_vx),
    _q("vy", q_vy, "m/s", "m/s", "velocity, y component", "VY, 491", 1e4, g_vy),
    _q("vz", q_vz, "m/s", "m/s", "velocity, z component", "VZ, 492", 1e4, g_vz),
    _q("mass", q_mass, "kg", "kg", "vehicle mass", "RMASS, 2159", 1e3, g_mass),
    _q("kappa", q_kappa, "1", "1", "switching function kappa = c lambda/m - lambda_m, eq. (47)", "CAPPA, 305", 10.0),
    _q("kappa_dot", q_kappa_dot, "1/s", "1/s", "rate of kappa, eq. (84)", "DCAPPA, 307", 1e-6),
    _q("energy", q_energy, "m^2/s^2", "m^2/s^2", "two-body energy per unit mass", "ENERGY, 462", 1e8),
    _q("lambda", q_lambda, "kg s/m", "kg s/m", "primer magnitude |Lambda|", "", 1.0),
    _q("lambda_m", q_lambda_m, "1", "1", "mass adjoint lambda_m", "L7", 10.0, g_lambda_m),
    _q("psi", q_psi, "rad", "deg", "thrust (primer) angle from the x axis", "PSI, 342", 1.0),
    _q("psi_dot", q_psi_dot, "rad/s", "deg/s", "rate of the primer angle", "DPSI, 478", 1e-6),
    _q("altitude", q_altitude, "m", "m", "distance above the central body's reference radius", "ALT, 1263", 1e5),
    _q("primer_over_lambda_m.x", q_primer_over_lambda_m_x, "kg s/m", "kg s/m",
       "(Lambda/lambda_m), x component: the flyby condition of eq. (69)", "LAMDAP(1), 363", 0.1),
    _q("primer_over_lambda_m.y", q_primer_over_lambda_m_y, "kg s/m", "kg s/m",
       "(Lambda/lambda_m), y component: the flyby condition of eq. (69)", "LAMDAP(2), 364", 0.1),
    _q("primer_over_lambda_m.z", q_primer_over_lambda_m_z, "kg s/m", "kg s/m",
       "(Lambda/lambda_m), z component: the flyby condition of eq. (69)", "", 0.1),
    _q("latitude", q_latitude, "rad", "deg", "geocentric latitude", "", 1.0),
    _q("longitude", q_longitude, "rad", "deg", "east longitude in the rotating (Earth-fixed) frame", "", 1.0),
    _q("lambda_v.x", q_lambda_v_x, "kg s/m", "kg s/m", "primer vector Lambda, x component (L1)", "L1", 1.0, g_lambda_v_x),
    _q("lambda_v.y", q_lambda_v_y, "kg s/m", "kg s/m", "primer vector Lambda, y component (L2)", "L2", 1.0, g_lambda_v_y),
    _q("lambda_v.z", q_lambda_v_z, "kg s/m", "kg s/m", "primer vector Lambda, z component (L3)", "L3", 1.0, g_lambda_v_z),
    _q("lambda_r.x", q_lambda_r_x, "kg/m", "kg/m", "position adjoint Lambda_r, x component (L4)", "L4", 1e-6, g_lambda_r_x),
    _q("lambda_r.y", q_lambda_r_y, "kg/m", "kg/m", "position adjoint Lambda_r, y component (L5)", "L5", 1e-6, g_lambda_r_y),
    _q("lambda_r.z", q_lambda_r_z, "kg/m", "kg/m", "position adjoint Lambda_r, z component (L6)", "L6", 1e-6, g_lambda_r_z),
    _q("thrust_angle", q_thrust_angle, "rad", "deg", "angle from the air-relative velocity to the thrust, "
       "signed about +z (eq. (43))", "ALFA", 1.0),
    _q("engine", q_engine, "1", "1", "engine indicator: 1 thrusting, 0 coasting (eq. (49))", "", 1.0),
    _q("throttle", q_throttle, "1", "1", "engine throttle: 1 or 0 (eq. (49)), between them with a smoothed "
       "throttle", "", 1.0),
    _q("thrust_acceleration", q_thrust_acceleration, "m/s^2", "m/s^2", "thrust acceleration a, eq. (40)",
       "PUSH", 10.0),
    _q("axial_load", q_axial_load, "1", "1", "thrust and aerodynamic acceleration along the vehicle axis, in g "
       "(9.80665 m/s^2)", "G", 1.0),
)

#: quantities that are not functions of the final state alone (no gradient for partials)
TIME_LIKE = ("time",)
