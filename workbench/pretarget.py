"""Patched-conic pre-targeting of a midcourse correction: MAESTRO's JET (CR-132910
l. 3962-4182, inventory 5.6).

A first-guess impulse DV at (R1, V1, t1) that brings the spacecraft to closest approach of the
target at the radius r_p, inclination i_d and time t_f, from two conics patched at the
target's sphere of influence (radius r_s):

* transfer phase: one conic about the central body from R1 to the entry point
  R2 = R_t(t2) + P at t2 = t_f - tau (Lambert, :func:`workbench.lambert.lambert`):
  DV = V1* - V1 and the approach velocity V = V2* - V_t(t2) (eqs. (1)-(4));
* arrival phase: from V and the desired r_p and i_d, the approach hyperbola about the target
  and from it the entry point P and the time tau from entry to closest approach
  (eqs. (5)-(23), :func:`arrival`).

The two phases are iterated from P in the target's orbital plane 20 degrees earthward of
tangential and tau = 66 000 s, with a gain of 0.7 on the changes of P (l. 4025-4046, 4130).

Readings of the printed text: the "Jacobian energy" C3 = V.V - 2 mu_t / a' (eq. (5)) leaves a'
undefined; here a' is the patch radius r_s, so that C3 is the energy of the target-relative
conic through the entry point. The half-angle (eq. (8), garbled) is
alpha = atan(v_p v_h r_p / mu) as in TARGET (l. 8264), the angle of the asymptote from the
apse line (cos alpha = 1 / e); eq. (16) (garbled) is the hyperbolic anomaly,
tanh(F / 2) = sqrt((e - 1) / (e + 1)) tan(f / 2). B-plane axes as JET defines them:
T = S x K / |S x K|, R = T x S, B = T cos(theta) + R sin(theta), H = B x S.

SI: m, m/s, s, m^3/s^2. The ephemeris is a callable ``target_state(t) -> (6,)`` of the target
about the central body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .lambert import lambert

FIRST_TAU = 66000.0  # s, the first transfer's time from the sphere to closest approach
GAIN = 0.7  # on the change of P between iterations
FIRST_ANGLE = math.radians(20.0)  # the first P: earthward of tangential, in the target's orbital plane


@dataclass
class Arrival:
    """The approach hyperbola of :func:`arrival`."""

    P: np.ndarray  # m, the entry point from the target's centre
    tau: float  # s, from the entry point to closest approach
    B: np.ndarray  # m, the miss vector
    c3: float  # m^2/s^2
    eccentricity: float
    inclination_reached: bool  # False when i_d cannot be had with this asymptote (eq. (22))


def arrival(V, r_p: float, inc_d: float, r_s: float, mu: float, pole=(0.0, 0.0, 1.0), above: bool = True) -> Arrival:
    """The arrival phase: the hyperbola with asymptote along the target-relative velocity
    ``V`` (at the sphere of radius ``r_s``), closest approach ``r_p`` and inclination
    ``inc_d`` to the plane normal to ``pole`` (eqs. (5)-(23)). ``above`` takes the miss
    vector above that plane (sin(theta) >= 0)."""
    V = np.asarray(V, dtype=float)
    K = np.asarray(pole, dtype=float) / np.linalg.norm(pole)
    c3 = float(V @ V) - 2.0 * mu / r_s
    if c3 <= 0.0:
        raise ValueError(f"arrival: the approach is not hyperbolic about the target (C3 = {c3:.6g} m^2/s^2)")
    v_h = math.sqrt(c3)
    v_p = math.sqrt(c3 + 2.0 * mu / r_p)
    alpha = math.atan(v_p * v_h * r_p / mu)
    a = -mu / c3
    b = (r_p - a) * math.sin(alpha)
    e = math.sqrt(1.0 + (b / a) ** 2)
    p = -a * (b / a) ** 2
    inv_n = abs(a) * math.sqrt(abs(a) / mu)
    f = math.acos(max(-1.0, min(1.0, (p / r_s - 1.0) / e)))
    F = 2.0 * math.atanh(math.sqrt((e - 1.0) / (e + 1.0)) * math.tan(f / 2.0))
    tau = inv_n * (e * math.sinh(F) - F)
    S = V / np.linalg.norm(V)
    T = np.cross(S, K)
    T /= np.linalg.norm(T)
    R = np.cross(T, S)
    rk = float(R @ K)
    ci = math.cos(inc_d)
    reached = abs(rk) >= abs(ci)
    cos_t = ci / rk if reached else math.copysign(1.0, ci * rk)
    sin_t = math.sqrt(max(0.0, 1.0 - cos_t * cos_t)) * (1.0 if above else -1.0)
    Bhat = T * cos_t + R * sin_t
    P = r_s * (S * math.cos(f + alpha) + Bhat * math.sin(f + alpha))
    return Arrival(P, tau, b * Bhat, c3, e, reached)


@dataclass
class PreTarget:
    """The outcome of :func:`jet`."""

    dv: np.ndarray  # m/s, the first-guess correction
    v1: np.ndarray  # m/s, the velocity after it (V1*)
    arrival: Arrival
    t2: float  # s, the entry into the sphere
    iterations: int
    history: list = field(default_factory=list)  # |DV| per iteration


def jet(mu: float, r1, v1, t1: float, t_f: float, target_state: Callable, mu_t: float, r_s: float, r_p: float,
        inc_d: float, pole=(0.0, 0.0, 1.0), above: bool = True, iterations: int = 40, tol: float = 1e-3,
        launch: float | None = None, time_factor: float = 1.0) -> PreTarget:
    """JET: the fixed-time-of-arrival patched-conic correction at (``r1``, ``v1``, ``t1``) for
    closest approach at ``t_f`` (s on the same scale as ``target_state``'s argument), the
    approach at ``r_p`` with inclination ``inc_d``. Iterates until |DV| changes by less than
    ``tol`` m/s (the gain makes the iteration a damped oscillation: 13 iterations on the
    tests' lunar transfer).

    ``time_factor`` stretches the flight time from ``launch``: MAESTRO pre-targets the FTA
    law to 1.015 times the desired flight time, an empirical allowance for the patched
    conics' early arrival (l. 4155; on the tests' transfer the conics arrive 4096 s, 1.48 %,
    early)."""
    if launch is not None:
        t_f = launch + time_factor * (t_f - launch)
    r1 = np.asarray(r1, dtype=float)
    v1 = np.asarray(v1, dtype=float)
    tau = FIRST_TAU
    x_t = np.asarray(target_state(t_f - tau), dtype=float)
    # the first entry point: in the target's orbital plane, 20 deg earthward of tangential
    h_t = np.cross(x_t[:3], x_t[3:])
    h_t /= np.linalg.norm(h_t)
    along = x_t[3:] / np.linalg.norm(x_t[3:])
    inward = np.cross(h_t, along)  # toward the central body's side of the velocity
    if inward @ x_t[:3] > 0.0:
        inward = -inward
    # ahead of the target: a slow transfer is overtaken by it, so it enters from the front
    P = r_s * (along * math.cos(FIRST_ANGLE) + inward * math.sin(FIRST_ANGLE))
    dv_old, history, arr = None, [], None
    for k in range(1, iterations + 1):
        t2 = t_f - tau
        x_t = np.asarray(target_state(t2), dtype=float)
        sols = lambert(mu, r1, x_t[:3] + P, t2 - t1, prograde=bool(np.cross(r1, v1)[2] >= 0.0))
        v_star1, v_star2 = sols[0]
        dv = v_star1 - v1
        history.append(float(np.linalg.norm(dv)))
        arr = arrival(v_star2 - x_t[3:], r_p, inc_d, r_s, mu_t, pole, above)
        if dv_old is not None and np.linalg.norm(dv - dv_old) < tol:
            return PreTarget(dv, v_star1, arr, t2, k, history)
        P = P + GAIN * (arr.P - P)
        tau = arr.tau
        dv_old = dv
    return PreTarget(dv, v_star1, arr, t_f - tau, iterations, history)
