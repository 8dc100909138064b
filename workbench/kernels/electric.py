"""NBODY low-thrust electric-spacecraft vehicle model (NASA TN D-7543, Strack 1974).

Small pure functions on floats, SI units throughout unless a docstring says otherwise.
Equation numbers refer to the report. Sign convention of the report: the initial mass
flow rate ``mdot0`` is **negative** (kg/s); the NAMELIST input PFLOW is ``-mdot0``.

Contents
--------
* solar power ratio zeta = P/P_r, eq. (8), with d/dr and d2/dr2 (r in metres);
* thruster efficiency eta(c) = b c^2/(c^2+d^2), eq. (4), and d eta/dc;
* initial flow rate from thrust-weight ratio (6) or from power (7); propellant flow (5);
* mass budget, eqs. (1)-(3), (5), (9)-(14);
* launch-vehicle curve fit, eqs. (15)-(18);
* sphere-of-influence speeds, eqs. (59) and (63);
* analytic low-thrust spiral escape, eqs. (19), (20), (55);
* transversality conditions for optimum vehicle parameters, eqs. (70a)-(72).

Units of the adjoint variables (Appendix A): primer magnitude lambda and lambda_c in
kg*s/m; lambda_m is dimensionless (kappa = c*lambda/m - lambda_m, eq. 47).

Only numpy/numba/math are imported; nothing from the rest of the project.
"""

import math
from typing import NamedTuple

from .jit import njit  # deferred: compiled when the first flight needs it

#: Astronomical unit, m (Table I).
AU = 1.495978730e11
#: Standard gravity used for c = I*g and a0 = (f/m0 g)*g, m/s^2 (FIXED.G; not printed in
#: the report, inferred from every example check).
G0 = 9.80665

# Eq. (8) break points (AU) and plateau value.
R_CUTOFF_AU = 0.13
R_PLATEAU_AU = 0.652
PLATEAU = 1.33


# ---------------------------------------------------------------------------
# Solar power ratio, eq. (8)
# ---------------------------------------------------------------------------


@njit(cache=True)
def solar_power_ratio(r):
    """Solar power ratio zeta = P/P_r at heliocentric distance ``r`` (m), eq. (8).

    With x = r/AU: 0 for x < 0.13; 1.33 for 0.13 <= x <= 0.652;
    2.825/x^2 - 1.825/x^2.5 for x > 0.652 (zeta = 1 at 1 AU). Dimensionless.
    The printed formula is not exactly continuous at 0.652 AU: it gives 1.3287115
    there, 1.2885e-3 below the 1.33 plateau (a 0.097 % drop). The curve's own maximum,
    1.3287116, lies at x = (4.5625/5.65)^2 = 0.652092 AU, so the plateau is that
    maximum rounded up and the slope is ~0 on both sides of the break.
    """
    x = r / AU
    if x < R_CUTOFF_AU:
        return 0.0
    if x <= R_PLATEAU_AU:
        return PLATEAU
    return 2.825 / (x * x) - 1.825 / (x * x * math.sqrt(x))


@njit(cache=True)
def solar_power_ratio_dr(r):
    """d zeta/dr of eq. (8) at ``r`` (m); units 1/m.

    Zero on the two flat pieces (the steps at 0.13 AU and 0.652 AU are ignored);
    (-5.65 x^-3 + 4.5625 x^-3.5)/AU beyond 0.652 AU, x = r/AU.
    """
    x = r / AU
    if x <= R_PLATEAU_AU:
        return 0.0
    x3 = x * x * x
    return (-5.65 / x3 + 4.5625 / (x3 * math.sqrt(x))) / AU


@njit(cache=True)
def solar_power_ratio_d2r(r):
    """d^2 zeta/dr^2 of eq. (8) at ``r`` (m); units 1/m^2.

    Zero on the flat pieces; (16.95 x^-4 - 15.96875 x^-4.5)/AU^2 beyond 0.652 AU.
    """
    x = r / AU
    if x <= R_PLATEAU_AU:
        return 0.0
    x4 = x * x * x * x
    return (16.95 / x4 - 15.96875 / (x4 * math.sqrt(x))) / (AU * AU)


@njit(cache=True)
def solar_power_ratio_derivs(r):
    """(zeta, d zeta/dr [1/m], d^2 zeta/dr^2 [1/m^2]) at ``r`` (m), eq. (8)."""
    return solar_power_ratio(r), solar_power_ratio_dr(r), solar_power_ratio_d2r(r)


# The three pieces of eq. (8) as zones: the integrator holds one piece over a step and
# switches at the located crossings of the break radii (the jump at 0.652 AU and the
# cut at 0.13 AU are discontinuities a step must not straddle).
ZONE_FROM_R = 0  #: no piece chosen yet: take the one that contains r
ZONE_CUT = 1  #: r < 0.13 AU, zeta = 0
ZONE_PLATEAU = 2  #: 0.13 <= r <= 0.652 AU, zeta = 1.33
ZONE_CURVE = 3  #: r > 0.652 AU, zeta = 2.825/x^2 - 1.825/x^2.5


@njit(cache=True)
def solar_power_zone(r):
    """The piece of eq. (8) that contains ``r`` (m): ZONE_CUT, ZONE_PLATEAU or ZONE_CURVE."""
    x = r / AU
    if x < R_CUTOFF_AU:
        return ZONE_CUT
    if x <= R_PLATEAU_AU:
        return ZONE_PLATEAU
    return ZONE_CURVE


@njit(cache=True)
def solar_power_zone_boundary(zone_a, zone_b):
    """Break radius (m) between two neighbouring pieces of eq. (8): 0.13 AU between the
    cut-off and the plateau, 0.652 AU between the plateau and the curve."""
    if min(zone_a, zone_b) == ZONE_CUT:
        return R_CUTOFF_AU * AU
    return R_PLATEAU_AU * AU


@njit(cache=True)
def solar_power_ratio_piece(r, zone):
    """(zeta, d zeta/dr [1/m], d^2 zeta/dr^2 [1/m^2]) of piece ``zone`` of eq. (8) at ``r``
    (m), the piece's formula continued beyond its interval; ZONE_FROM_R takes the piece
    that contains r (then equal to :func:`solar_power_ratio_derivs`)."""
    if zone == ZONE_FROM_R:
        zone = solar_power_zone(r)
    if zone == ZONE_CUT:
        return 0.0, 0.0, 0.0
    if zone == ZONE_PLATEAU:
        return PLATEAU, 0.0, 0.0
    x = r / AU
    x2 = x * x
    sx = math.sqrt(x)
    x3 = x2 * x
    x4 = x2 * x2
    return (2.825 / x2 - 1.825 / (x2 * sx),
            (-5.65 / x3 + 4.5625 / (x3 * sx)) / AU,
            (16.95 / x4 - 15.96875 / (x4 * sx)) / (AU * AU))


# ---------------------------------------------------------------------------
# Thruster efficiency, eq. (4)
# ---------------------------------------------------------------------------


@njit(cache=True)
def thruster_efficiency(c, b, d):
    """Overall conversion efficiency eta = b c^2/(c^2 + d^2), eq. (4).

    c: exhaust speed, m/s; b: dimensionless; d: m/s (defaults in NBODY b = 0.75,
    d = 14350 m/s; constant efficiency is b = eta, d = 0). Returns eta (dimensionless).
    """
    c2 = c * c
    return b * c2 / (c2 + d * d)


@njit(cache=True)
def thruster_efficiency_dc(c, b, d):
    """d eta/dc of eq. (4): 2 b c d^2/(c^2 + d^2)^2, units s/m."""
    s = c * c + d * d
    return 2.0 * b * c * d * d / (s * s)


# ---------------------------------------------------------------------------
# Flow rates, eqs. (5)-(7)
# ---------------------------------------------------------------------------


def mass_flow_from_thrust_weight(tw, m0, c, g=G0):
    """Initial flow rate from the thrust-weight ratio, eq. (6).

    mdot0 = -(f/m0 g) m0 g / c.  tw = f/(m0 g) (dimensionless, at 1 AU); m0 in kg;
    c in m/s. Returns mdot0 in kg/s (negative; PFLOW = -mdot0).
    """
    return -tw * m0 * g / c


def mass_flow_from_power(p_r, c, eta, zeta0=1.0):
    """Initial flow rate from the electric power, eq. (7).

    mdot0 = -2 eta P_r (P/P_r)_0 / c^2.  p_r: 1-AU power P_r in W (NAMELIST POWER is
    in kW: multiply by 1e3); c in m/s; eta from eq. (4); zeta0 = (P/P_r)_0, eq. (8) at
    the initial radius (1 for constant power). Returns mdot0 in kg/s (negative).
    """
    return -2.0 * eta * p_r * zeta0 / (c * c)


def jet_power(mdot0, c):
    """Initial jet power -mdot0 c^2/2 = f c/2 (W); eta P_0 by eq. (7).

    The summary lines print it per mass as PJ/M1 (per m0) and PJ/M0 (per m_ref) in kW/kg.
    """
    return -0.5 * mdot0 * c * c


@njit(cache=True)
def propellant_flow_rate(mdot0, zeta, engine_on):
    """Instantaneous flow rate mdot = eps zeta mdot0, the integrand of eq. (5) (kg/s).

    mdot0 < 0 (kg/s); zeta from eq. (8) (or 1); engine_on: eps of eq. (49), True/False.
    The propellant mass is m_p = -integral(mdot dt) = m0 - m_a.
    """
    if engine_on:
        return zeta * mdot0
    return 0.0


# ---------------------------------------------------------------------------
# Mass budget, eqs. (1)-(3), (5), (9)-(14)
# ---------------------------------------------------------------------------


class ElectricMassBudget(NamedTuple):
    """Mass components of eq. (1), each divided by the departure mass m0."""

    m_ps: float  #: propulsion system, eq. (3)
    m_p: float  #: propellant, eq. (5)
    m_t: float  #: low-thrust tankage, eq. (9)
    m_s: float  #: structure, eq. (10)
    m_rp: float  #: retro propellant, eq. (11)
    m_rt: float  #: retro tankage/structure, eq. (12)
    m_r: float  #: retro total, eq. (13)
    m_n: float  #: net spacecraft mass (gross payload), eq. (2)


def propulsion_mass_ratio(mdot0, c, eta, alpha_ps, m0, zeta0=1.0):
    """Propulsion-system mass ratio m_ps/m0 = -mdot0 c^2 alpha_ps/(2 eta (P0/P_r) m0), eq. (3).

    mdot0: kg/s (negative); c: m/s; eta: eq. (4); alpha_ps: specific mass in **kg/W**
    (NAMELIST ALFPOW is kg/kW: divide by 1e3); m0: kg; zeta0 = P0/P_r.
    Equivalently alpha_ps P_r/m0 with P_r the 1-AU power. Dimensionless.
    """
    return -mdot0 * c * c * alpha_ps / (2.0 * eta * zeta0 * m0)


def propulsion_mass_ratio_from_thrust_weight(tw, c, eta, alpha_ps, zeta0=1.0, g=G0):
    """Eq. (3) with eq. (6) substituted: m_ps/m0 = (f/m0 g) g c alpha_ps/(2 eta zeta0).

    tw dimensionless, c m/s, alpha_ps kg/W. Independent of m0.
    """
    return tw * g * c * alpha_ps / (2.0 * eta * zeta0)


def retro_delta_v(v_r, v_cr, e_r):
    """Impulsive retro speed change dv_r = v_r - v_cr sqrt(1 + e_r), eq. (14) (m/s).

    v_r: planetocentric periapsis speed before retrofire (VB2), m/s; v_cr: circular speed
    at periapsis (VC2), m/s; e_r: capture-orbit eccentricity (ECC2).
    """
    return v_r - v_cr * math.sqrt(1.0 + e_r)


def mass_budget(mp_m0, mps_m0, k_t, k_s, dv_r=0.0, c_r=0.0, k_rt=0.0, jettison=False):
    """Net-mass budget of eqs. (1)-(2), (9)-(13), all per m0.

    mp_m0: propellant ratio m_p/m0 = 1 - m_a/m0 from the integrated mass (eq. 5);
    mps_m0: eq. (3); k_t: tankage factor (KE); k_s: structure factor (STRUCT);
    dv_r: retro speed change, m/s, eq. (14); c_r: retro exhaust speed (VJET2), m/s,
    0 = no retro; k_rt: retro tankage factor (K2); jettison: DISPO (j = 1 drops the
    propulsion system and tankage before the retrofire).
    Returns :class:`ElectricMassBudget`.
    """
    j = 1.0 if jettison else 0.0
    m_t = k_t * mp_m0  # (9)
    m_s = k_s  # (10)
    if c_r > 0.0:
        m_rp = (1.0 - mp_m0 - j * (mps_m0 + m_t)) * (1.0 - math.exp(-dv_r / c_r))  # (11)
    else:
        m_rp = 0.0
    m_rt = k_rt * m_rp  # (12)
    m_r = m_rp + m_rt  # (13)
    m_n = 1.0 - mps_m0 - mp_m0 - m_t - m_s - m_r  # (2)
    return ElectricMassBudget(mps_m0, mp_m0, m_t, m_s, m_rp, m_rt, m_r, m_n)


# ---------------------------------------------------------------------------
# Launch vehicle, eqs. (15)-(18)
# ---------------------------------------------------------------------------


def payload_ratio(m0_mref, mn_m0):
    """Net mass relative to the launch vehicle's LEO capability, m_n/m_ref, eq. (15)."""
    return m0_mref * mn_m0


def launch_vehicle_mass_ratio(v_l, v_cl, c_l, k_l):
    """m0/m_ref = (1 + k_l) exp(-(v_l - v_cl)/c_l) - k_l, eq. (16).

    v_l: burnout speed (VB1), m/s; v_cl: parking-orbit circular speed (VC1), m/s;
    c_l (VJET1), m/s, and k_l (K1): curve-fit constants. Dimensionless.
    """
    return (1.0 + k_l) * math.exp(-(v_l - v_cl) / c_l) - k_l


def launch_vehicle_mass_ratio_dvl(v_l, v_cl, c_l, k_l):
    """d(m0/m_ref)/dv_l of eq. (16) = -(m0/m_ref + k_l)/c_l, units s/m.

    Hence d ln(m0/m_ref)/dv_l = -(1 + k_l m_ref/m0)/c_l, the factor in eq. (70c).
    """
    return -(1.0 + k_l) * math.exp(-(v_l - v_cl) / c_l) / c_l


def launch_vehicle_fit_doubling(dv1, ratio1, ratio2):
    """(k_l, c_l) from two points with dv2 = 2 dv1, eqs. (17)-(18).

    dv1 = v_l1 - v_cl (m/s); ratio1, ratio2: m0/m_ref at dv1 and 2 dv1.
    Returns (k_l, c_l in m/s).
    """
    k_l = (ratio1 * ratio1 - ratio2) / (1.0 + ratio2 - 2.0 * ratio1)  # (17)
    c_l = dv1 / math.log((1.0 + k_l) / (ratio1 + k_l))  # (18)
    return k_l, c_l


def launch_vehicle_fit(dv1, ratio1, dv2, ratio2, tol=1e-13, maxiter=200):
    """(k_l, c_l) of eq. (16) through two performance points (dv_i = v_li - v_cl, m/s).

    Uses eqs. (17)-(18) when dv2 = 2 dv1; otherwise solves
    ln((r2 + k)/(1 + k)) / ln((r1 + k)/(1 + k)) = dv2/dv1 for k by bisection on
    k in (-min(r1, r2), 1e6). Requires 0 < dv1 < dv2 and 1 > r1 > r2 > 0.
    Returns (k_l, c_l in m/s). Raises ValueError if no root is bracketed.
    """
    if abs(dv2 - 2.0 * dv1) <= 1e-12 * abs(dv2):
        return launch_vehicle_fit_doubling(dv1, ratio1, ratio2)
    q = dv2 / dv1

    def f(k):
        return math.log((ratio2 + k) / (1.0 + k)) - q * math.log((ratio1 + k) / (1.0 + k))

    lo = -min(ratio1, ratio2) * (1.0 - 1e-12)
    hi = 1.0e6
    flo, fhi = f(lo), f(hi)
    if flo * fhi > 0.0:
        raise ValueError("launch_vehicle_fit: no k_l root bracketed for these points")
    for _ in range(maxiter):
        mid = 0.5 * (lo + hi)
        fm = f(mid)
        if flo * fm <= 0.0:
            hi = mid
        else:
            lo, flo = mid, fm
        if hi - lo <= tol * max(1.0, abs(mid)):
            break
    k_l = 0.5 * (lo + hi)
    c_l = dv1 / math.log((1.0 + k_l) / (ratio1 + k_l))
    return k_l, c_l


def payload_ratio_dvl(v_l, v_cl, c_l, k_l, mn_m0):
    """d(m_n/m_ref)/dv_l from eqs. (15)-(16) at fixed m_n/m0 (fixed heliocentric trajectory
    in mass-ratio terms), units s/m: -(m_n/m_ref)(1 + k_l m_ref/m0)/c_l.
    """
    return mn_m0 * launch_vehicle_mass_ratio_dvl(v_l, v_cl, c_l, k_l)


# ---------------------------------------------------------------------------
# Sphere-of-influence speeds, eqs. (59), (63)
# ---------------------------------------------------------------------------


def sphere_of_influence_speed(v, v_c, rs_over_r):
    """Speed at the sphere of influence, eqs. (59)/(63) (m/s).

    v_s^2 = v^2 - 2 v_c^2 (1 - r/r_s).  v: planetocentric speed at radius r (v_l or v_r),
    m/s; v_c: circular speed at r, m/s; rs_over_r: r_s/r **as entered in RRAT1/RRAT2**
    (Table III and Examples 2-3 use r_s/r = 150, 345, so r/r_s = 1/RRAT; the input list's
    "r_l/r_s,d" wording is inverted). rs_over_r = inf gives the hyperbolic excess speed.
    Raises ValueError below the sphere-of-influence escape speed.
    """
    ratio = 0.0 if math.isinf(rs_over_r) else 1.0 / rs_over_r
    s2 = v * v - 2.0 * v_c * v_c * (1.0 - ratio)
    if s2 < 0.0:
        raise ValueError("sphere_of_influence_speed: v below escape to the sphere of influence")
    return math.sqrt(s2)


def departure_soi_speed(v_l, v_cl, rrat1):
    """v_s,d of eq. (59) from VB1 (m/s), VC1 (m/s), RRAT1 (= r_s,d/r_l). m/s."""
    return sphere_of_influence_speed(v_l, v_cl, rrat1)


def arrival_soi_speed(v_r, v_cr, rrat2):
    """v_s,a of eq. (63) from VB2 (m/s), VC2 (m/s), RRAT2 (= r_s,a/r_r). m/s."""
    return sphere_of_influence_speed(v_r, v_cr, rrat2)


def sphere_of_influence_speed_dv(v, v_c, rs_over_r):
    """d v_s/d v = v/v_s from eqs. (59)/(63) (dimensionless)."""
    return v / sphere_of_influence_speed(v, v_c, rs_over_r)


# ---------------------------------------------------------------------------
# Spiral escape, eqs. (19), (20), (55)
# ---------------------------------------------------------------------------


def spiral_xi(tw):
    """Empirical spiral factor xi(a0/g), eq. (20); tw = a0/g (dimensionless), printed fit.

    xi = 0.28988 - 0.14084 tw - 0.010483 tw^2 - 0.00028355 tw^3.
    Note: for realistic tw ~ 1e-4 this is ~0.29, which with eq. (55) gives spiral times
    well below the report's "typically 50 to 350 days"; implemented as printed.
    """
    return 0.28988 - tw * (0.14084 + tw * (0.010483 + tw * 0.00028355))


def spiral_mass_ratio(tw, v_cl, c):
    """m0/m_ref = 1 - xi (1 - exp(-v_cl/c)) for the low-thrust spiral escape, eq. (19).

    tw = a0/g; v_cl: initial circular-orbit speed (VC1), m/s; c: exhaust speed, m/s.
    """
    return 1.0 - spiral_xi(tw) * (1.0 - math.exp(-v_cl / c))


def spiral_time(tw, v_cl, c, g=G0):
    """Spiral escape time t_s = xi (c/a0)(1 - exp(-v_cl/c)), eq. (55), in s (a0 = tw g)."""
    return spiral_xi(tw) * (c / (tw * g)) * (1.0 - math.exp(-v_cl / c))


# ---------------------------------------------------------------------------
# Transversality conditions for optimum vehicle parameters, eqs. (70a)-(72)
# ---------------------------------------------------------------------------
# Masses may be in kg or any common unit in (71)-(72) and (70a) (they appear as ratios);
# in (70b)-(70d) they must be in kg, consistent with the adjoint units. The conditions
# assume (lambda_c)_0 = (lambda_mdot0)_a = lambda_vL = lambda_vR = 0, eq. (73), and are
# valid only for the built-in net-mass model (eqs. 2, 3, 9-16).


def _retro_base(m_a, m_ps, m_t, jettison):
    """m_a - j (m_ps + m_t): the mass the retro decelerates (eq. 11 numerator)."""
    return m_a - (m_ps + m_t) if jettison else m_a


def transversality_a1(m_a, m_ps, m_t, m_r, k_t, jettison=False):
    """A1 = 1 + k_t - m_r (1 + j k_t)/[m_a - j (m_ps + m_t)], eq. (71).

    m_a = m0 - m_p: arrival mass before retrofire. Equals dm_n/dm_a at fixed m0, m_ps,
    dv_r (pure vehicle algebra of eqs. 2, 9, 11-13).
    """
    j = 1.0 if jettison else 0.0
    return 1.0 + k_t - m_r * (1.0 + j * k_t) / _retro_base(m_a, m_ps, m_t, jettison)


def transversality_a2(m_a, m_ps, m_t, m_r, jettison=False):
    """A2 = 1 - j m_r/[m_a - j (m_ps + m_t)], eq. (72); equals -dm_n/dm_ps."""
    if not jettison:
        return 1.0
    return 1.0 - m_r / _retro_base(m_a, m_ps, m_t, jettison)


def transversality_mdot0(lam_m_a, lam_m_0, m0, m_a, m_ps, m_t, m_r, k_t, jettison=False):
    """T_mdot0 of eq. (70a) (optimum initial flow rate / thrust-weight ratio).

    T = (lam_m_a/lam_m_0) [(A2/A1)(m_ps/m0) - m_a/m0] + 1.
    lam_m_a, lam_m_0: mass adjoint lambda_m (dimensionless) at arrival and departure;
    masses in a common unit (kg). Zero at the optimum.
    """
    a1 = transversality_a1(m_a, m_ps, m_t, m_r, k_t, jettison)
    a2 = transversality_a2(m_a, m_ps, m_t, m_r, jettison)
    return (lam_m_a / lam_m_0) * ((a2 / a1) * (m_ps / m0) - m_a / m0) + 1.0


def transversality_c(lam_m_a, lam_c_a, c, eta, deta_dc, m_a, m_ps, m_t, m_r, k_t,
                     jettison=False):
    """T_c of eq. (70b) (optimum exhaust speed).

    T = (lam_m/lam_c)_a m_ps (A2/A1)(2/c - (1/eta) d eta/dc) + 1.
    lam_c_a: adjoint of c at arrival, kg*s/m; c: m/s; eta, deta_dc (s/m) from eq. (4);
    m_ps in kg. (2/c - eta'/eta) is d ln m_ps/dc of eq. (3) at fixed mdot0.
    """
    a1 = transversality_a1(m_a, m_ps, m_t, m_r, k_t, jettison)
    a2 = transversality_a2(m_a, m_ps, m_t, m_r, jettison)
    return (lam_m_a / lam_c_a) * m_ps * (a2 / a1) * (2.0 / c - deta_dc / eta) + 1.0


def transversality_vl(lam_m_a, lam_0, m_n, v_sd, v_l, c_l, k_l, m0_mref, m_a, m_ps, m_t,
                      m_r, k_t, jettison=False):
    """T_vl of eq. (70c) (optimum launch-vehicle burnout speed).

    T = (m_n/A1)(v_sd/v_l)(lam_m_a/lam_0)(1 + k_l m_ref/m0)/c_l - 1.
    lam_m_a: lambda_m at arrival (dimensionless); lam_0: primer magnitude at departure,
    kg*s/m; m_n: net mass, kg; v_sd (eq. 59), v_l, c_l in m/s; m0_mref = m0/m_ref (16).
    m_n (1 + k_l m_ref/m0)/c_l = -dm_n/dv_l at fixed mass ratios (eqs. 15-16) and
    v_sd/v_l = 1/(dv_sd/dv_l) (eq. 59). The text at L575 calls this "eq. (72)".
    """
    a1 = transversality_a1(m_a, m_ps, m_t, m_r, k_t, jettison)
    return (m_n / a1) * (v_sd / v_l) * (lam_m_a / lam_0) * (1.0 + k_l / m0_mref) / c_l - 1.0


def transversality_vr(lam_m_a, lam_a, v_sa, v_r, c_r, k_rt, m_a, m_ps, m_t, m_r, k_t,
                      jettison=False):
    """T_vr of eq. (70d) (optimum retrofire speed).

    T = (lam_m/lam)_a (v_sa/v_r) {(1 + k_rt)[m_a - j(m_ps + m_t)] - m_r}/(A1 c_r) - 1.
    lam_a: primer magnitude at arrival, kg*s/m; v_sa (eq. 63), v_r, c_r in m/s; masses
    in kg. {...}/c_r = -dm_n/dv_r (eqs. 11-14).
    """
    a1 = transversality_a1(m_a, m_ps, m_t, m_r, k_t, jettison)
    brace = (1.0 + k_rt) * _retro_base(m_a, m_ps, m_t, jettison) - m_r
    return (lam_m_a / lam_a) * (v_sa / v_r) * brace / (a1 * c_r) - 1.0
