"""Approach analysis: the retro-motor firing point and attitude for orbit insertion (MAESTRO
modes 1 and 2, APROCH, CR-132910 l. 1556-1697; RETDV l. 7050-7082; inventory 2.2, 5.7).

On the approach hyperbola about the target, a grid of trials: firing points (true anomalies
of the conic) and spin-axis attitudes (right ascension and declination in the frame of the
state, the retro impulse along the attitude: anti-parallel to the spin axis, l. 7113). Each
trial gives the post-retro orbit and the trim the orbit then needs to reach the circle of
radius r_d and inclination i_d (:func:`workbench.trim.hohmann`, TRIM), and the trim fuel by
the rocket equation. After the loops, the grids of the post-retro eccentricity and of the
trim fuel over the attitudes, each at its best firing point (the printed grids of l. 1697).

* mode 2 (:func:`impulsive`): the retro is an impulse DELV at the firing point;
* mode 1 (:func:`finite`): the retro burns for ``burn_time`` seconds centred on the firing
  point, integrated (scipy's DOP853 with the motor's thrust along the attitude; the
  approach mode passes ``fly`` to fly it on the engine with the case's forces instead). For
  short burns the two agree (the tests).

The firing grid follows KAPOPT: 1, ``spread`` about the closest approach (f_0 +- TRUE) and
the attitudes within CONE of (RA0, DEC0); 2 and 3, the attitude stepped from (RA0, DEC0) by
(DELRA, DELDEC). Attitude (0, 0) means the anti-velocity at closest approach (l. 1641).
SI: m, m/s, s, kg, rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from . import trim as _trim
from .astro import kepler

G0 = 9.80665  # m/s^2 (CONST(45) in km/s^2)


def retro_dv(dv_midcourse: float, mass0: float, isp_midcourse: float, isp_retro: float, retro_fuel: float):
    """RETDV: (retro Delta-v, mass after the midcourse burn, mass after the retro), by the
    rocket equation for both burns (attitude fuel ignored)."""
    m_f = mass0 * math.exp(-dv_midcourse / (G0 * isp_midcourse))
    m_ar = m_f - retro_fuel
    if m_ar <= 0.0:
        raise ValueError(f"retro_dv: the retro fuel {retro_fuel:g} kg is more than the {m_f:.6g} kg on board")
    return -G0 * isp_retro * math.log(m_ar / m_f), m_f, m_ar


def attitude(ra: float, dec: float) -> np.ndarray:
    """The unit vector of right ascension ``ra`` and declination ``dec``."""
    return np.array([math.cos(dec) * math.cos(ra), math.cos(dec) * math.sin(ra), math.sin(dec)])


def ra_dec(u) -> tuple[float, float]:
    u = np.asarray(u, dtype=float) / np.linalg.norm(u)
    return math.atan2(u[1], u[0]), math.asin(max(-1.0, min(1.0, u[2])))


@dataclass
class Orbit:
    """The post-retro orbit of one trial."""

    a: float  # m (inf for a parabola, negative for a hyperbola)
    e: float
    inc: float  # rad
    argp: float  # rad
    p: float  # m
    r_p: float  # m
    r_a: float  # m (inf when not captured)

    @property
    def captured(self) -> bool:
        return self.e < 1.0


def orbit_of(mu: float, r, v, pole=(0.0, 0.0, 1.0)) -> Orbit:
    """The conic of (r, v) with inclination and argument of periapsis about ``pole``."""
    r = np.asarray(r, dtype=float)
    v = np.asarray(v, dtype=float)
    k = np.asarray(pole, dtype=float)
    rn = float(np.linalg.norm(r))
    h = np.cross(r, v)
    hn = float(np.linalg.norm(h))
    ev = np.cross(v, h) / mu - r / rn
    e = float(np.linalg.norm(ev))
    p = hn * hn / mu
    energy = float(v @ v) / 2.0 - mu / rn
    a = -mu / (2.0 * energy) if energy != 0.0 else math.inf
    inc = math.acos(max(-1.0, min(1.0, float(h @ k) / hn)))
    node = np.cross(k, h)
    nn = float(np.linalg.norm(node))
    if nn < 1e-12 * hn or e < 1e-12:
        argp = 0.0
    else:
        argp = math.acos(max(-1.0, min(1.0, float(node @ ev) / (nn * e))))
        if float(ev @ k) < 0.0:
            argp = 2.0 * math.pi - argp
    r_p = p / (1.0 + e)
    r_a = p / (1.0 - e) if e < 1.0 else math.inf
    return Orbit(a, e, inc, argp, p, r_p, r_a)


@dataclass
class Trial:
    true_anomaly: float  # rad, of the firing point on the approach conic
    ra: float  # rad, attitude (thrust direction)
    dec: float
    orbit: Orbit
    trim_dv: float  # m/s (inf when not captured)
    trim_fuel: float  # kg
    state: tuple | None = None  # (r, v) just after the retro (at burnout for a finite burn), m, m/s


@dataclass
class Grid:
    trials: list
    anomalies: np.ndarray
    ras: np.ndarray
    decs: np.ndarray
    eccentricity: np.ndarray  # (ra, dec): the least post-retro eccentricity over the firing points
    trim_fuel: np.ndarray  # (ra, dec): the least trim fuel over the firing points
    best: Trial | None  # the trial of least trim fuel


def _state_on_conic(mu: float, r_ca, v_ca, nu: float):
    """The state at true anomaly ``nu`` of the conic through closest approach (r_ca, v_ca)."""
    r_ca = np.asarray(r_ca, dtype=float)
    v_ca = np.asarray(v_ca, dtype=float)
    rp = float(np.linalg.norm(r_ca))
    vp = float(np.linalg.norm(v_ca))
    p_hat, q_hat = r_ca / rp, v_ca / vp
    h = rp * vp
    p = h * h / mu
    e = p / rp - 1.0
    r = p / (1.0 + e * math.cos(nu))
    return (r * (math.cos(nu) * p_hat + math.sin(nu) * q_hat),
            mu / h * (-math.sin(nu) * p_hat + (e + math.cos(nu)) * q_hat))


def time_from_periapsis(mu: float, r_ca, v_ca, nu: float) -> float:
    """The time (s) from closest approach (``r_ca``, ``v_ca``) to true anomaly ``nu`` on its conic."""
    from .astro import mean_from_true

    rp = float(np.linalg.norm(r_ca))
    h = rp * float(np.linalg.norm(v_ca))
    e = h * h / (mu * rp) - 1.0
    if e == 1.0:  # Barker: t = sqrt(p^3 / mu) (D + D^3 / 3) / 2
        return 0.5 * mean_from_true(1.0, nu) * math.sqrt((h * h / mu) ** 3 / mu)
    return mean_from_true(e, nu) / math.sqrt(mu / abs(rp / (1.0 - e)) ** 3)


def _grid(mu, r_ca, v_ca, firing, ras, decs, post, r_d, inc_d, mass, isp_trim, pole, dead_band):
    trials = []
    ecc = np.full((len(ras), len(decs)), math.inf)
    fuel = np.full((len(ras), len(decs)), math.inf)
    best = None
    for nu in firing:
        for i, ra in enumerate(ras):
            for j, dec in enumerate(decs):
                r, v = post(nu, attitude(ra, dec))
                o = orbit_of(mu, r, v, pole)
                if o.captured:
                    dv = _trim.hohmann(mu, o.p, o.e, o.inc, o.argp, r_d, inc_d, dead_band).total
                    kg = mass * -math.expm1(-dv / (G0 * isp_trim))
                else:
                    dv = kg = math.inf
                t = Trial(nu, ra, dec, o, dv, kg, (r, v))
                trials.append(t)
                ecc[i, j] = min(ecc[i, j], o.e)
                fuel[i, j] = min(fuel[i, j], kg)
                if math.isfinite(kg) and (best is None or kg < best.trim_fuel):
                    best = t
    return Grid(trials, np.asarray(firing), np.asarray(ras), np.asarray(decs), ecc, fuel, best)


def attitudes(ra0: float, dec0: float, v_ca, step_ra: float, step_dec: float, n_ra: int, n_dec: int,
              cone: float | None = None):
    """The attitude grid (right ascensions, declinations): about (ra0, dec0), or the
    anti-velocity at closest approach when both are 0; within +-``cone`` in ``n`` steps
    (KAPOPT = 1) or stepped by (``step_ra``, ``step_dec``) from it (KAPOPT = 2, 3)."""
    if ra0 == 0.0 and dec0 == 0.0:
        ra0, dec0 = ra_dec(-np.asarray(v_ca, dtype=float))
    if cone is not None:
        return (ra0 - cone + np.arange(n_ra + 1) * (2.0 * cone / max(n_ra, 1)),
                dec0 - cone + np.arange(n_dec + 1) * (2.0 * cone / max(n_dec, 1)))
    return ra0 + np.arange(n_ra) * step_ra, dec0 + np.arange(n_dec) * step_dec


def impulsive(mu: float, r_ca, v_ca, delv: float, firing, ras, decs, r_d: float, inc_d: float, mass: float,
              isp_trim: float, isp_retro: float, drop: float = 0.0, pole=(0.0, 0.0, 1.0),
              dead_band: float = 0.0) -> Grid:
    """Mode 2: the impulse ``delv`` (m/s) along each attitude at each firing true anomaly of
    the approach conic through closest approach (``r_ca``, ``v_ca``). ``mass`` is the mass
    before the retro; the trim motor carries what the retro leaves less ``drop`` (WDROP)."""
    def post(nu, u):
        r, v = _state_on_conic(mu, r_ca, v_ca, nu)
        return r, v + delv * u
    left = mass * math.exp(-delv / (G0 * isp_retro)) - drop
    return _grid(mu, r_ca, v_ca, firing, ras, decs, post, r_d, inc_d, left, isp_trim, pole, dead_band)


def finite(mu: float, r_ca, v_ca, delv: float, burn_time: float, firing, ras, decs, r_d: float, inc_d: float,
           mass: float, isp_trim: float, isp_retro: float, drop: float = 0.0, pole=(0.0, 0.0, 1.0),
           dead_band: float = 0.0, fly=None) -> Grid:
    """Mode 1: the retro burns for ``burn_time`` seconds at constant thrust, centred on each
    firing point (ignition half a burn before it), spending the mass that gives ``delv``
    (its exhaust speed g0 ``isp_retro``), integrated by DOP853 about the target; the orbit
    is taken at burnout. ``fly(t, r, v, u, mdot)`` replaces that integration (e.g. by the
    engine with the case's forces): the burn from (r, v) at ``t`` s from closest approach
    along ``u`` at flow ``mdot``, returning (r, v) at burnout."""
    c = G0 * isp_retro
    spent = mass * -math.expm1(-delv / c)
    mdot = spent / burn_time

    def post(nu, u):
        r, v = _state_on_conic(mu, r_ca, v_ca, nu)
        back = kepler(mu, r, v, -burn_time / 2.0)
        if fly is not None:
            return fly(time_from_periapsis(mu, r_ca, v_ca, nu) - burn_time / 2.0, back[0], back[1], u, mdot)

        def rhs(t, y):
            rr = y[:3]
            return np.concatenate([y[3:6], -mu * rr / np.linalg.norm(rr) ** 3 + c * mdot / y[6] * u, [-mdot]])
        sol = solve_ivp(rhs, (0.0, burn_time), np.concatenate([back[0], back[1], [mass]]), method="DOP853",
                        rtol=1e-12, atol=1e-6)
        return sol.y[:3, -1], sol.y[3:6, -1]
    return _grid(mu, r_ca, v_ca, firing, ras, decs, post, r_d, inc_d, mass - spent - drop, isp_trim, pole, dead_band)
