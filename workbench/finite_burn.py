"""Closed-form finite burns: MAESTRO's burn time (BURND) and its approximate finite burn
(MCBURN with KBURN = 6), CR-132910 l. 2541-2611 and 4360-4520 (inventory 3.7).

A burn of exhaust speed c (= g0 Isp) along a fixed direction T-hat, with the mass flow varying
linearly in time, mdot(t) = mdot0 + mddot t (kg/s, positive while mass is spent), so

    m(t) = m0 - mdot0 t - mddot t^2 / 2                               (eq. (16))

changes the velocity and the position, relative to the thrust-free flight, by

    dV(t_b) = -c T-hat ln(m(t_b) / m0)                                  (eq. (13))
    dR(t_b) = -c T-hat integral_0^t_b ln(m / m0) dt                    (eq. (14))

in closed form (eqs. (19), (20)). The burn is superposed on the coast over the burn time,
and the coast's gravity acting on dR(t) is corrected to first order,

    ddV = -(mu / r^3) (I - 3 R-hat R-hat^T) integral_0^t_b dR dt       (eqs. (21)-(23)).

The burn time for a velocity change dv spends dm = m0 (1 - exp(-dv / c)) (BURND):
t_b = 2 dm / (mdot0 + sqrt(mdot0^2 + 2 mddot dm)), the root of (16) that needs no division
by mddot and is the constant-flow t_b = dm / mdot0 at mddot = 0 (eq. (9)).

On the printed closed forms: eq. (19) and the integral (22) are evaluated as printed, with
a^2 = -2 mddot m0 - mdot0^2; where a^2 < 0 (mddot above -mdot0^2 / (2 m0), every increasing
flow among them) a tan^-1(a u) is continued to -b tanh^-1(b u), b^2 = -a^2. Both divide by
mddot and lose digits as mddot -> 0, so within |mddot| t_b < 1e-3 mdot0 the increments
are the integrals themselves by 20-point Gauss-Legendre quadrature (the integrand is
smooth there: 1e-15 relative), which the tests also use to check eqs. (19)-(22).
SI throughout: kg, kg/s, kg/s^2, m/s, s, m.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)
SMALL_MDDOT = 1e-3  # |mddot| t_b / mdot0 below which the closed forms give way to quadrature


def mass(t: float, m0: float, mdot0: float, mddot: float = 0.0) -> float:
    """m(t) of eq. (16), kg."""
    return m0 - mdot0 * t - 0.5 * mddot * t * t


def burn_time(dv: float, m0: float, c: float, mdot0: float, mddot: float = 0.0) -> float:
    """The time to give ``dv`` (m/s) with exhaust speed ``c`` (m/s) and the linear flow
    (BURND, eq. (9)); ValueError when the flow stops first."""
    if dv < 0.0 or c <= 0.0 or m0 <= 0.0 or mdot0 <= 0.0:
        raise ValueError(f"burn_time: dv >= 0, c > 0, m0 > 0 and mdot0 > 0 are needed (dv={dv}, c={c}, m0={m0}, "
                         f"mdot0={mdot0})")
    dm = m0 * -math.expm1(-dv / c)
    disc = mdot0 * mdot0 + 2.0 * mddot * dm
    if disc < 0.0:
        raise ValueError(f"burn_time: the flow falls to zero after spending {mdot0 * mdot0 / (-2.0 * mddot):.6g} kg, "
                         f"before the {dm:.6g} kg that {dv:g} m/s needs")
    return 2.0 * dm / (mdot0 + math.sqrt(disc))


def burn_time_table(dv: float, m0: float, c: float, times, flows) -> float:
    """BURND with a tabulated flow: ``flows`` (kg/s) at ``times`` (s from ignition),
    linear between them (one linear segment per interval). Finds the segment whose
    cumulative fuel brackets the fuel that ``dv`` needs and solves eq. (9) in it."""
    times = np.asarray(times, dtype=float)
    flows = np.asarray(flows, dtype=float)
    dm = m0 * -math.expm1(-dv / c)
    spent = 0.0
    for i in range(len(times) - 1):
        dt = times[i + 1] - times[i]
        mddot = (flows[i + 1] - flows[i]) / dt
        seg = flows[i] * dt + 0.5 * mddot * dt * dt
        if spent + seg >= dm:
            rest = dm - spent
            disc = flows[i] ** 2 + 2.0 * mddot * rest
            return float(times[i] + 2.0 * rest / (flows[i] + math.sqrt(max(disc, 0.0))))
        spent += seg
    raise ValueError(f"burn_time_table: the table's {spent:.6g} kg of fuel is less than the {dm:.6g} kg that "
                     f"{dv:g} m/s needs")


class BurnIncrements(NamedTuple):
    """The closed-form increments of a burn of duration ``t_b`` along ``direction``."""

    dv: np.ndarray  # m/s, eq. (13)
    dr: np.ndarray  # m, eqs. (19)/(20)
    dr_integral: np.ndarray  # m s, integral of dR over the burn, eq. (22)
    t_b: float
    mass_final: float  # kg


def _gl(f, t: float) -> float:
    x = 0.5 * t * (_GL_X + 1.0)
    return float(0.5 * t * np.dot(_GL_W, f(x)))


def _log_ratio_integrals(t_b: float, m0: float, mdot0: float, mddot: float) -> tuple[float, float]:
    """(I1, I2): I1 = integral_0^t_b ln(m/m0) dt and I2 = integral_0^t_b (t_b - t) ln(m/m0) dt
    (= the integral of I1(t) over the burn), by quadrature."""
    def f(t):
        return np.log1p((-mdot0 * t - 0.5 * mddot * t * t) / m0)
    return _gl(f, t_b), _gl(lambda t: (t_b - t) * f(t), t_b)


def increments(direction, t_b: float, m0: float, c: float, mdot0: float, mddot: float = 0.0) -> BurnIncrements:
    """dV, dR and the integral of dR of a burn of ``t_b`` seconds (eqs. (13), (19), (20), (22))."""
    u = np.asarray(direction, dtype=float)
    u = u / np.linalg.norm(u)
    mb = mass(t_b, m0, mdot0, mddot)
    if mb <= 0.0:
        raise ValueError(f"increments: the mass is spent before t_b = {t_b:g} s (m(t_b) = {mb:.6g} kg)")
    dv = -c * math.log(mb / m0)
    mdot_b = mdot0 + mddot * t_b
    if dv == 0.0:
        zero = np.zeros(3)
        return BurnIncrements(zero, zero, zero, t_b, mb)
    if abs(mddot) * t_b < SMALL_MDDOT * mdot0:
        i1, i2 = _log_ratio_integrals(t_b, m0, mdot0, mddot)
        dr, dri = -c * i1, -c * i2
    else:
        a2 = -2.0 * mddot * m0 - mdot0 * mdot0
        arg = t_b / (2.0 * m0 - mdot0 * t_b)
        if a2 > 0.0:
            a = math.sqrt(a2)
            a_atan = a * math.atan(a * arg)
        else:  # a = i b: a tan^-1(a u) = -b tanh^-1(b u)
            b = math.sqrt(-a2)
            a_atan = -b * math.atanh(b * arg)
        dr = (mdot_b / mddot + 2.0 * (c / dv) * (t_b + a_atan / mddot)) * dv  # eq. (19)
        dm = m0 - mb
        dri = (mdot_b * dr / dv + mb - c * dm / dv) * dv / mddot  # eq. (22)
    return BurnIncrements(dv * u, dr * u, dri * u, t_b, mb)


def gravity_correction(mu: float, r, dr_integral) -> np.ndarray:
    """ddV of eq. (21): the first-order effect of the coast's point-mass gravity on dR(t),
    m/s (``r`` the position at which the gradient is taken, m)."""
    r = np.asarray(r, dtype=float)
    rn = float(np.linalg.norm(r))
    rh = r / rn
    x = np.asarray(dr_integral, dtype=float)
    return -(mu / rn**3) * (x - 3.0 * rh * (rh @ x))


def constant_flow_dr(dv: float, t_b: float, c: float, m_b: float, mdot: float) -> float:
    """|dR| of eq. (20), the constant-flow limit: (c t_b / dv - m(t_b) / mdot) dv, m."""
    return (c * t_b / dv - m_b / mdot) * dv
