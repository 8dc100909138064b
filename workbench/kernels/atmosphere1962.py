"""The 1962 U.S. Standard Atmosphere, 0 to 700 km, as compiled numba kernels.

NBODY (NASA TN D-7543) programs "the 1962 U.S. Standard Atmosphere model (ref. 9)" for
the Earth in its subroutine WICAO (manual L182 and L1290); it is not an input. This module
is that model: temperature, pressure, density and speed of sound against geometric
altitude Z in metres, SI throughout. Reference: U.S. Standard Atmosphere, 1962 (U.S.
Government Printing Office, Washington, D.C., December 1962), its defining Table I
(layer bases, molecular-scale temperature gradients) and the hydrostatic equations of
its Part I.

Model
-----
* Constants of the standard: sea level T0 = 288.15 K, p0 = 101 325 Pa,
  rho0 = 1.2250 kg/m^3; g0 = 9.80665 m/s^2; R* = 8314.32 J/(kmol K); M0 = 28.9644
  kg/kmol; r0 = 6 356 766 m (the radius used in the geopotential and in g(Z)); the ratio
  of specific heats 1.4 (for the speed of sound).
* 0 to 90 km (geometric; 88.743 km' geopotential): eight layers linear in geopotential
  altitude H = r0 Z / (r0 + Z), bases at 0, 11, 20, 32, 47, 52, 61, 79 km' with
  gradients -6.5, 0, +1.0, +2.8, 0, -2.0, -4.0, 0 K/km'.
* 90 to 700 km: thirteen layers linear in *geometric* altitude, bases at 90, 100, 110,
  120, 150, 160, 170, 190, 230, 300, 400, 500, 600 km with gradients +3.0, +5.0, +10.0,
  +20.0, +15.0, +10.0, +7.0, +5.0, +4.0, +3.3, +2.6, +1.7, +1.1 K/km, so that T_M is
  180.65 K at 90 km and 2700.65 K at 700 km.
* Pressure from the hydrostatic equation dp/p = -(g M0 / (R* T_M)) dZ with
  g = g0 (r0/(r0+Z))^2, which is dp/p = -(g0 M0/R*) dH / T_M exactly. Below 90 km
  T_M is linear in H and the usual power-law / exponential forms result; above 90 km
  T_M is linear in Z and the integral has the closed form used in :func:`_upper_log_ratio`.
  Density rho = p M0 / (R* T_M).

Which temperature is returned
-----------------------------
The standard is *defined* by the molecular-scale temperature T_M = T M0 / M. Below
90 km the molecular weight is constant (M = M0) and T_M is the kinetic temperature.
Above 90 km dissociation lowers M and the kinetic temperature T = T_M M / M0 is smaller
(the 1962 tables give 1507.6 K at 700 km against T_M = 2700.65 K). Pressure and density
follow from T_M alone, the M(Z) table is an extra published table, and T_M is what NBODY
itself keeps in COMMON (Table III, AERODY.TM, location 1279: "atmospheric molecular scale
temperature, K"). So ``T`` returned here is **T_M at every altitude**; it equals the
kinetic temperature only up to 90 km.

Speed of sound
--------------
The standard defines the speed of sound a = sqrt(1.4 R* T_M / M0) only up to 90 km (above
that it has no acoustic meaning in the rarefied gas). NBODY still needs a Mach number
for its drag tables on the way to orbit, so above 90 km the same formula is applied to
T_M and returned; treat it as a convention for Mach number, not as a physical property.

Range
-----
-5 km <= Z <= 700 km. Below sea level the first layer is extrapolated (as the standard's
own tables do, to -5 km). Below -5 km the kernel returns NaN for every output (the
wrapper raises instead). Above 700 km the standard ends; the kernel returns p = rho = 0
(no sensible atmosphere, as NBODY skips aerodynamics above its RATMOS radius) and T_M,
a held at their 700 km values.

This module imports nothing from the rest of the project (layer 1, kernels).
"""

import math

import numpy as np
from .jit import njit  # deferred: compiled when the first flight needs it

# --- constants of the 1962 standard (SI) ---------------------------------------------
G0 = 9.80665  # m/s^2, standard gravity
R_STAR = 8314.32  # J/(kmol K), universal gas constant (1962 value)
M0 = 28.9644  # kg/kmol, sea-level mean molecular weight
R0 = 6356766.0  # m, effective Earth radius of the geopotential and of g(Z)
GAMMA = 1.4  # ratio of specific heats (speed of sound)
T0 = 288.15  # K
P0 = 101325.0  # Pa
RHO0 = 1.2250  # kg/m^3 (= P0 M0 / (R* T0) to five figures)
Z_MIN = -5000.0  # m, lowest altitude of the tables (first layer extrapolated)
Z_MAX = 700000.0  # m, top of the 1962 standard

# g0 M0 / R*, in K/m: the "hydrostatic constant" (34.1632 K/km').
_GMR = G0 * M0 / R_STAR

# --- layer tables ----------------------------------------------------------------------
# Lower atmosphere: bases in geopotential metres (m'), gradients in K/m'.
_H_LOW = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 52000.0, 61000.0, 79000.0])
_L_LOW = np.array([-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.0e-3, -4.0e-3, 0.0])
# Upper atmosphere: bases in geometric metres, gradients in K/m.
_Z_UP = np.array(
    [90e3, 100e3, 110e3, 120e3, 150e3, 160e3, 170e3, 190e3, 230e3, 300e3, 400e3, 500e3,
     600e3]
)
_L_UP = np.array(
    [3.0e-3, 5.0e-3, 10.0e-3, 20.0e-3, 15.0e-3, 10.0e-3, 7.0e-3, 5.0e-3, 4.0e-3, 3.3e-3,
     2.6e-3, 1.7e-3, 1.1e-3]
)
Z_90 = 90000.0  # m, geometric altitude where the upper (geometric) layers start


@njit(cache=True)
def geopotential_altitude(z_m):
    """Geopotential altitude H (m') of geometric altitude Z (m): H = r0 Z / (r0 + Z)."""
    return R0 * z_m / (R0 + z_m)


@njit(cache=True)
def _low_log_ratio(tb, lb, hb, h):
    """ln(p/p_b) in a lower layer, T_M = t_b + l_b (H - h_b) linear in H (m')."""
    if lb == 0.0:
        return -_GMR * (h - hb) / tb
    return -(_GMR / lb) * math.log((tb + lb * (h - hb)) / tb)


@njit(cache=True)
def _upper_log_ratio(tb, lb, zb, z):
    """ln(p/p_b) in an upper layer, T_M = t_b + l_b (Z - z_b) linear in Z (m).

    Integrates dp/p = -(g0 M0/R*) (r0/w)^2 dZ / T_M with w = r0 + Z. Writing
    T_M = c + l_b w, c = t_b - l_b w_b, partial fractions give
    int dw / ((c + l_b w) w^2) = (l_b/c^2) ln(T_M w_b / (t_b w)) + (1/c)(1/w_b - 1/w).
    """
    wb = R0 + zb
    w = R0 + z
    t = tb + lb * (z - zb)
    c = tb - lb * wb
    integral = (lb / (c * c)) * math.log(t * wb / (tb * w)) + (1.0 / c) * (1.0 / wb - 1.0 / w)
    return -_GMR * R0 * R0 * integral


def _base_tables():
    """Base T_M (K) and p (Pa) of every layer, by marching the formulas up from sea level.

    Computed once at import with the same functions the kernel uses (their Python
    source: the kernels compile when a flight needs them), so T, p and rho are continuous
    at every layer boundary by construction.
    """
    low, up = _low_log_ratio.py_func, _upper_log_ratio.py_func
    n_low, n_up = len(_H_LOW), len(_Z_UP)
    t_low, p_low = np.empty(n_low), np.empty(n_low)
    t_low[0], p_low[0] = T0, P0
    for i in range(1, n_low):
        dh = _H_LOW[i] - _H_LOW[i - 1]
        t_low[i] = t_low[i - 1] + _L_LOW[i - 1] * dh
        p_low[i] = p_low[i - 1] * math.exp(
            low(t_low[i - 1], _L_LOW[i - 1], _H_LOW[i - 1], _H_LOW[i]))
    t_up, p_up = np.empty(n_up), np.empty(n_up)
    h90 = R0 * Z_90 / (R0 + Z_90)  # 88 743 m', top of the last (isothermal) lower layer
    t_up[0] = t_low[-1] + _L_LOW[-1] * (h90 - _H_LOW[-1])
    p_up[0] = p_low[-1] * math.exp(low(t_low[-1], _L_LOW[-1], _H_LOW[-1], h90))
    for i in range(1, n_up):
        t_up[i] = t_up[i - 1] + _L_UP[i - 1] * (_Z_UP[i] - _Z_UP[i - 1])
        p_up[i] = p_up[i - 1] * math.exp(
            up(t_up[i - 1], _L_UP[i - 1], _Z_UP[i - 1], _Z_UP[i]))
    return t_low, p_low, t_up, p_up


_T_LOW, _P_LOW, _T_UP, _P_UP = _base_tables()
# Values at the top of the standard, used above 700 km.
_T_TOP = _T_UP[-1] + _L_UP[-1] * (Z_MAX - _Z_UP[-1])  # 2700.65 K
_P_TOP = _P_UP[-1] * math.exp(_upper_log_ratio.py_func(_T_UP[-1], _L_UP[-1], _Z_UP[-1], Z_MAX))


@njit(cache=True)
def atmosphere(alt_m):
    """1962 U.S. Standard Atmosphere at geometric altitude ``alt_m`` (m).

    Returns ``(T, p, rho, a)``: molecular-scale temperature T_M (K; the kinetic
    temperature below 90 km, see the module docstring), pressure (Pa), density (kg/m^3)
    and speed of sound (m/s; defined by the standard to 90 km, from T_M above).
    NBODY subroutine WICAO (TN D-7543, L182, L1290). NaNs below -5 km; above 700 km
    p = rho = 0 with T and a held at their 700 km values.
    """
    z = alt_m
    if not (z >= Z_MIN):  # also catches NaN input
        nan = math.nan
        return nan, nan, nan, nan
    if z > Z_MAX:
        return _T_TOP, 0.0, 0.0, math.sqrt(GAMMA * R_STAR * _T_TOP / M0)
    if z < Z_90:
        h = R0 * z / (R0 + z)
        i = 0  # below sea level: extrapolate layer 0
        for k in range(_H_LOW.size - 1, 0, -1):
            if h >= _H_LOW[k]:
                i = k
                break
        tb, lb, hb = _T_LOW[i], _L_LOW[i], _H_LOW[i]
        t = tb + lb * (h - hb)
        p = _P_LOW[i] * math.exp(_low_log_ratio(tb, lb, hb, h))
    else:
        i = 0
        for k in range(_Z_UP.size - 1, 0, -1):
            if z >= _Z_UP[k]:
                i = k
                break
        tb, lb, zb = _T_UP[i], _L_UP[i], _Z_UP[i]
        t = tb + lb * (z - zb)
        p = _P_UP[i] * math.exp(_upper_log_ratio(tb, lb, zb, z))
    rho = p * M0 / (R_STAR * t)
    a = math.sqrt(GAMMA * R_STAR * t / M0)
    return t, p, rho, a


@njit(cache=True)
def atmosphere_derivatives(alt_m):
    """``(T, p, rho, a, dT/dZ, dp/dZ, drho/dZ, da/dZ)`` at geometric altitude ``alt_m`` (m),
    the derivatives per metre of geometric altitude, from the model's own equations:
    dT/dZ = l_b dH/dZ below 90 km (dH/dZ = (r0/(r0+Z))^2) and l_b above; the hydrostatic
    dp/dZ = -p (g0 M0/R*) (r0/(r0+Z))^2 / T_M; drho/rho = dp/p - dT/T; da/a = dT/(2T).
    Zero derivatives above 700 km (vacuum), NaN below -5 km."""
    t, p, rho, a = atmosphere(alt_m)
    z = alt_m
    if not (z >= Z_MIN):
        nan = math.nan
        return t, p, rho, a, nan, nan, nan, nan
    if z > Z_MAX:
        return t, p, rho, a, 0.0, 0.0, 0.0, 0.0
    g_ratio = (R0 / (R0 + z)) ** 2
    if z < Z_90:
        h = R0 * z / (R0 + z)
        i = 0
        for k in range(_H_LOW.size - 1, 0, -1):
            if h >= _H_LOW[k]:
                i = k
                break
        dt = _L_LOW[i] * g_ratio
    else:
        i = 0
        for k in range(_Z_UP.size - 1, 0, -1):
            if z >= _Z_UP[k]:
                i = k
                break
        dt = _L_UP[i]
    dp = -p * _GMR * g_ratio / t
    drho = rho * (dp / p - dt / t) if p > 0.0 else 0.0
    da = a * dt / (2.0 * t)
    return t, p, rho, a, dt, dp, drho, da


@njit(cache=True)
def _atmosphere_many(alt_m, out):
    """Fill ``out[4, n]`` with atmosphere(alt_m[k]) for a flat array of altitudes."""
    for k in range(alt_m.size):
        t, p, rho, a = atmosphere(alt_m[k])
        out[0, k] = t
        out[1, k] = p
        out[2, k] = rho
        out[3, k] = a


def atmosphere_array(alt_m):
    """Vectorised :func:`atmosphere`: ``alt_m`` (m, scalar or array) -> ``(T, p, rho, a)``.

    Each output has the shape of ``alt_m``. Units: K (molecular-scale temperature),
    Pa, kg/m^3, m/s. Raises ``ValueError`` for altitudes below -5 km (outside the 1962
    tables) or NaN; above 700 km pressure and density are zero.
    """
    z = np.asarray(alt_m, dtype=np.float64)
    flat = np.ascontiguousarray(z.ravel())
    if flat.size and not np.all(flat >= Z_MIN):
        bad = flat[~(flat >= Z_MIN)][0]
        raise ValueError(
            f"altitude {bad!r} m is outside the 1962 U.S. Standard Atmosphere, which "
            f"starts at {Z_MIN:g} m (geometric altitude in metres expected)")
    out = np.empty((4, flat.size))
    _atmosphere_many(flat, out)
    return tuple(out[i].reshape(z.shape) for i in range(4))
