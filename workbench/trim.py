"""Post-injection trim: from an orbit about the target to a circular orbit of given radius and
inclination (MAESTRO mode 7, ARMPIT, CR-132910 l. 1707-1764; TRIM2 and TWOPIT l. 8575-8738,
8980-9038; TRIM l. 8437-8573; inventory 2.7, 5.7, 5.8).

Two strategies, as in MAESTRO:

* :func:`two_impulse` — the optimal two-impulse 180-degree transfer with the plane change
  shared between the impulses (F. T. Sun, "Analytic solution for optimal two-impulse
  180-degree transfer between noncoplanar orbits and the optimal orientation of the transfer
  plane", AIAA J. 7(10), 1969; TRIM2), searched over the point of the first impulse on the
  initial orbit (TWOPIT);
* :func:`hohmann` — an in-plane Hohmann transfer and a separate plane change at the node
  of larger radius (TRIM).

The two-impulse transfer, for a first impulse at true anomaly f of the initial orbit
(position r1 = r1 r-hat, radial and transverse speeds v_r1, v_t1): the second impulse is at
-r_d r-hat, so the transfer plane and the final plane both hold the line r-hat. The final
plane is the one of inclination i_d through that line (two of them, or none when
|cos i_d| exceeds what a plane through the line can have), turned by sigma about r-hat from
the initial plane; the transfer plane is turned by omega_1 (Sun's angle; omega_2 =
sigma - omega_1 from the final plane). Every 180-degree conic from r1 to r_d has the
semi-latus rectum p_T = 2 r1 r_d / (r1 + r_d), so its transverse speeds are fixed,
v_TT1 = sqrt(mu p_T) / r1 and v_TT2 = sqrt(mu p_T) / r_d, and only its radial speed v_RT is
free (-v_RT at the far end). With A and B the impulses' parts normal to r-hat,

    A^2 = v_t1^2 + v_TT1^2 - 2 v_t1 v_TT1 cos(omega_1),
    B^2 = v_d^2 + v_TT2^2 - 2 v_d v_TT2 cos(omega_2),     v_d = sqrt(mu / r_d),

the total sqrt(A^2 + (v_RT - v_r1)^2) + sqrt(B^2 + v_RT^2) is least at
v_RT = v_r1 B / (A + B), where it is sqrt((A + B)^2 + v_r1^2) (Sun's eqs. (3) and (10),
written here in dimensional speeds: the manual's eq. (3) mixes the normalizations of r1
and r_d, and the printed n/(n+1) of its last term is 2/(n+1), as in its eq. (5)). The
angle omega_1 minimizing A + B (Sun's condition, eq. (12)) is found by Brent's method inside
the bracket of a 72-point scan, and f by TWOPIT's scan of the initial orbit with each local
minimum refined.

SI: m, m/s, rad, m^3/s^2; the reference pole of the inclinations is z of the input frame.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy.optimize import minimize_scalar

from .astro import state_from_elements



class Transfer(NamedTuple):
    """A two-impulse transfer: the impulses as vectors at their points."""

    total: float  # m/s
    dv1: np.ndarray  # m/s, at r1
    dv2: np.ndarray  # m/s, at r2
    r1: np.ndarray  # m, the first impulse's point (state before it: r1, v1)
    v1: np.ndarray
    r2: np.ndarray  # m, the second impulse's point
    v2_final: np.ndarray  # m/s, the final circular orbit's velocity at r2
    true_anomaly: float  # rad, of the first impulse on the initial orbit
    omega1: float  # rad, the transfer plane from the initial plane about r-hat
    sigma: float  # rad, the final plane from the initial plane about r-hat
    radial_speed: float  # m/s, v_RT of the transfer at r1


def final_planes(rhat, h_init, inc_d: float) -> list[float]:
    """The angles sigma (rad) that turn the plane with normal ``h_init`` about ``rhat`` into
    a plane of inclination ``inc_d``: h(sigma) = cos(sigma) h - sin(sigma) t-hat, t-hat =
    h x r-hat, with h(sigma) . z = cos(inc_d). Empty when no such plane holds r-hat."""
    t = np.cross(h_init, rhat)
    a, b = float(h_init[2]), -float(t[2])
    rho = math.hypot(a, b)
    if rho < abs(math.cos(inc_d)) - 1e-15:
        return []
    base = math.atan2(b, a)
    d = math.acos(max(-1.0, min(1.0, math.cos(inc_d) / rho)))
    return [base + d] if d == 0.0 else [base + d, base - d]


def _split(mu, r1, v1, r_d, sigma):
    """The quantities of a first impulse at (r1, v1) toward the final plane turned by sigma."""
    r1n = float(np.linalg.norm(r1))
    rhat = r1 / r1n
    h = np.cross(r1, v1)
    h /= np.linalg.norm(h)
    that = np.cross(h, rhat)
    v_r1, v_t1 = float(v1 @ rhat), float(v1 @ that)
    p_t = 2.0 * r1n * r_d / (r1n + r_d)
    v_tt1, v_tt2 = math.sqrt(mu * p_t) / r1n, math.sqrt(mu * p_t) / r_d
    v_d = math.sqrt(mu / r_d)
    return rhat, h, that, v_r1, v_t1, v_tt1, v_tt2, v_d


def _normal_parts(omega1, sigma, v_t1, v_tt1, v_tt2, v_d):
    """A and B of the module text for the transfer plane at omega1."""
    a2 = v_t1 * v_t1 + v_tt1 * v_tt1 - 2.0 * v_t1 * v_tt1 * math.cos(omega1)
    b2 = v_d * v_d + v_tt2 * v_tt2 - 2.0 * v_d * v_tt2 * math.cos(sigma - omega1)
    return math.sqrt(max(a2, 0.0)), math.sqrt(max(b2, 0.0))


def transfer_at(mu: float, r1, v1, r_d: float, sigma: float) -> Transfer:
    """The optimal 180-degree two-impulse transfer from (r1, v1) to the circular orbit of
    radius ``r_d`` in the plane turned by ``sigma`` about r-hat (TRIM2 at one point)."""
    rhat, h, that, v_r1, v_t1, v_tt1, v_tt2, v_d = _split(mu, r1, v1, r_d, sigma)

    def cost(w):
        a, b = _normal_parts(w, sigma, v_t1, v_tt1, v_tt2, v_d)
        return a + b

    grid = np.linspace(-math.pi, math.pi, 73)
    vals = [cost(w) for w in grid]
    k = int(np.argmin(vals))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    w = float(minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12}).x)
    a, b = _normal_parts(w, sigma, v_t1, v_tt1, v_tt2, v_d)
    v_rt = v_r1 * b / (a + b) if a + b > 0.0 else v_r1
    # the transfer plane's normal and transverse directions, at r1 and (reversed) at r2
    h_t = math.cos(w) * h - math.sin(w) * that
    t_t1 = np.cross(h_t, rhat)
    h_d = math.cos(sigma) * h - math.sin(sigma) * that
    r2 = -r_d * rhat
    v_transfer1 = v_rt * rhat + v_tt1 * t_t1
    v_transfer2 = v_rt * rhat - v_tt2 * t_t1  # radial -v_RT along r2-hat = -r-hat; transverse h_t x r2-hat
    v_final = v_d * np.cross(h_d, -rhat)
    dv1, dv2 = v_transfer1 - np.asarray(v1, float), v_final - v_transfer2
    total = float(np.linalg.norm(dv1) + np.linalg.norm(dv2))
    return Transfer(total, dv1, dv2, np.asarray(r1, float), np.asarray(v1, float), r2, v_final, math.nan, w,
                    sigma, v_rt)


def two_impulse(mu: float, p: float, e: float, inc: float, raan: float, argp: float, r_d: float,
                inc_d: float, points: int = 180) -> Transfer:
    """TWOPIT: the best two-impulse 180-degree transfer from the orbit (p, e, i, Omega,
    omega) to the circular orbit of radius ``r_d`` and inclination ``inc_d``, over the
    first impulse's true anomaly (a scan of ``points`` values, each local minimum refined
    by Brent's method). ValueError for an initial orbit that is not an ellipse, or when no
    point of it lies in a plane of inclination ``inc_d``."""
    if not 0.0 <= e < 1.0:
        raise ValueError(f"two_impulse: the initial orbit must be an ellipse (e = {e:g})")

    def best_at(nu):
        r1, v1 = state_from_elements(mu, (p, e, inc, raan, argp, nu))
        h = np.cross(r1, v1)
        h /= np.linalg.norm(h)
        out = None
        for sigma in final_planes(r1 / np.linalg.norm(r1), h, inc_d):
            t = transfer_at(mu, r1, v1, r_d, sigma)
            if out is None or t.total < out.total:
                out = t
        return None if out is None else out._replace(true_anomaly=nu)

    def cost(nu):
        t = best_at(nu)
        return math.inf if t is None else t.total

    grid = np.linspace(-math.pi, math.pi, points + 1)[:-1]
    vals = np.array([cost(nu) for nu in grid])
    if not np.any(np.isfinite(vals)):
        raise ValueError(f"two_impulse: no point of the initial orbit lies in a plane of inclination "
                         f"{math.degrees(inc_d):.6g} deg")
    best, n, step = None, len(grid), grid[1] - grid[0]
    for k in range(n):  # each local minimum of the scan (the orbit is closed: indices wrap)
        if not (math.isfinite(vals[k]) and vals[k] <= vals[k - 1] and vals[k] <= vals[(k + 1) % n]):
            continue
        res = minimize_scalar(cost, bounds=(grid[k] - step, grid[k] + step), method="bounded",
                              options={"xatol": 1e-10})
        t = best_at(float(res.x) if res.fun <= vals[k] else float(grid[k]))
        if t is not None and (best is None or t.total < best.total):
            best = t
    return best


class Hohmann(NamedTuple):
    """TRIM's strategy: the in-plane Hohmann transfer and the plane change."""

    total: float  # m/s
    dv1: float  # m/s, at the first apsis
    dv2: float  # m/s, circularizing at r_d
    dv_plane: float  # m/s, the plane change (0 inside the dead band)
    plane_change_radius: float  # m


def hohmann(mu: float, p: float, e: float, inc: float, argp: float, r_d: float, inc_d: float,
            dead_band: float = 0.0) -> Hohmann:
    """TRIM (l. 8437-8573): from the ellipse (p, e) to the circle of radius ``r_d`` by a
    Hohmann transfer from the apsis on the far side of r_d (apoapsis when r_a > r_d), then
    the plane change 2 sin(|di| / 2) v_t at the node of larger radius (of the initial orbit
    before the transfer when that node is farther out than r_d, else on the circle). No
    change within ``dead_band`` of ``inc_d``; beyond it, the change is to the band's edge."""
    r_p, r_a = p / (1.0 + e), p / (1.0 - e)
    if r_a > r_d:
        dv1 = math.sqrt(2.0 * mu / r_a) * abs(math.sqrt(r_d / (r_a + r_d)) - math.sqrt(r_p / (r_a + r_p)))
        dv2 = math.sqrt(mu / r_d) * abs(math.sqrt(2.0 * r_a / (r_a + r_d)) - 1.0)
    else:
        dv1 = math.sqrt(2.0 * mu / r_p) * abs(math.sqrt(r_d / (r_p + r_d)) - math.sqrt(r_a / (r_a + r_p)))
        dv2 = math.sqrt(mu / r_d) * abs(math.sqrt(2.0 * r_p / (r_p + r_d)) - 1.0)
    di = abs(inc_d - inc)
    di = max(0.0, di - dead_band)
    # the node of larger radius: true anomaly f with cos f = -|cos omega|
    f = math.pi - argp if abs(math.remainder(argp, 2.0 * math.pi)) <= math.pi / 2.0 else 2.0 * math.pi - argp
    r_node = p / (1.0 + e * math.cos(f))
    if r_node > r_d:
        v_t = math.sqrt(mu * p) / r_node
        where = r_node
    else:
        v_t, where = math.sqrt(mu / r_d), r_d
    dv3 = 2.0 * math.sin(di / 2.0) * v_t
    return Hohmann(dv1 + dv2 + dv3, dv1, dv2, dv3, where)
