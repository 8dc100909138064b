"""MAESTRO's multiconic method (METH 6, MULCON/TOBODY/AVERGE, CR-132910 l. 5172-5264;
Byrnes and Hooper, AIAA 70-1062; inventory 3.10): a fixed-step propagation by sums of
conics for a flight about a central body with one close secondary (the Earth and the Moon).

The central body's equation of motion (eq. (1), l. 5214, with the physical signs; the
first sign is misprinted "+")

    R'' = -mu_c R/R^3 - mu_m r_m/r_m^3 - mu_m R_m/R_m^3 - sum_k mu_k (r_k/r_k^3 + R_k/R_k^3)

(R_m, R_k the bodies about the centre, r_m, r_k the vehicle about them) is stepped from
T1 to T2 = T1 + dt (l. 5225-5247):

1. along the central conic (the universal-variable Kepler solution of
   :mod:`workbench.kernels.conic`) from T1 to T2;
2. with the slowly varying terms (the secondary's indirect term, each other body's direct
   and indirect terms) replaced by the mean of their values at the two ends of the step
   (at the start state and at the conic's end), applied as Delta V = a dt, Delta R = a dt^2/2;
3. the secondary's direct term by Byrnes and Hooper's device: the state relative to the
   secondary at T2 is flown back along a straight line by dt and forward along the
   secondary's conic by dt (the conic less the free motion is its pull over the step).

With ``j2`` the central conic of step 1 carries the central body's J2 term: the conic is
flown in sub-steps of a fraction of the local dynamical time sqrt(r^3/mu), each closed by
the trapezoidal mean of the J2 acceleration (converging as the sub-step shrinks). That is
not MAESTRO's OBLATE (Penzo's first-order element changes, whose printed coefficients the
inventory flags as doubtful, l. 5979-6059); the trans-Earth leg's reversed order
(l. 5249-5255) and the stop at pericynthion are not built: one leg, to the stage's end.

::

    from workbench import multiconic
    t, states = multiconic.propagate(mu_c, y0, t_end, step, bodies, secondary="moon")
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from .kernels import conic


def j2_acceleration(r: np.ndarray, mu: float, j2: float, radius: float) -> np.ndarray:
    """The J2 acceleration about a body with its pole on +z (m/s^2)."""
    x, y, z = r
    r2 = float(r @ r)
    k = -1.5 * j2 * mu * radius * radius / (r2 * r2 * np.sqrt(r2))
    f = 5.0 * z * z / r2
    return k * np.array([x * (1.0 - f), y * (1.0 - f), z * (3.0 - f)])


def propagate(mu_c: float, y0: np.ndarray, t_end: float, step: float,
              bodies: Sequence[tuple[str, float]], ephemeris: Callable[[str, float], np.ndarray],
              secondary: str | None = "moon", j2: tuple[float, float] | None = None,
              t0: float = 0.0, j2_fraction: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """The multiconic states from ``y0`` (m, m/s about the centre) at ``t0`` to ``t_end`` (s)
    in steps of ``step`` s (the last one shorter). ``bodies``: (name, mu) of the other
    attracting bodies, the secondary among them; ``ephemeris(name, t)``: the body's (R, V)
    about the centre at flight time t; ``j2``: (J2, reference radius) of the centre, or None
    (with ``j2_fraction``, the J2 sub-step as a fraction of sqrt(r^3/mu)). Returns (times, (n, 6) states)."""
    if not step > 0:
        raise ValueError(f"multiconic: the step must be > 0 s, got {step}")
    mus = dict(bodies)
    if secondary is not None and secondary not in mus:
        raise ValueError(f"multiconic: the secondary {secondary!r} is not among the bodies {', '.join(mus) or 'none'}")
    others = [(b, mu) for b, mu in bodies if b != secondary]

    def slow(t, R):
        """The slowly varying accelerations at (t, R): the secondary's indirect term, the
        other bodies' direct and indirect terms, J2."""
        a = np.zeros(3)
        if secondary is not None:
            Rm = ephemeris(secondary, t)[:3]
            a -= mus[secondary] * Rm / np.linalg.norm(Rm) ** 3
        for b, mu in others:
            Rk = ephemeris(b, t)[:3]
            rk = R - Rk
            a -= mu * (rk / np.linalg.norm(rk) ** 3 + Rk / np.linalg.norm(Rk) ** 3)
        return a

    def central(R, V, dt):
        """Along the central conic by dt; with J2, in sub-steps of ``j2_fraction`` of the local
        dynamical time sqrt(r^3/mu), each with the trapezoidal J2 kick (J2 varies on the
        orbit's own time scale near the body, which the step's two ends do not see)."""
        if j2 is None:
            s = conic.kepler(mu_c, *R, *V, dt)
            return np.array(s[:3]), np.array(s[3:])
        done = 0.0
        while done < dt:
            r = float(np.linalg.norm(R))
            h = min(dt - done, j2_fraction * np.sqrt(r ** 3 / mu_c))
            a0 = j2_acceleration(R, mu_c, j2[0], j2[1])
            s = conic.kepler(mu_c, *R, *V, h)
            R, V = np.array(s[:3]), np.array(s[3:])
            a = 0.5 * (a0 + j2_acceleration(R, mu_c, j2[0], j2[1]))
            V = V + a * h
            R = R + 0.5 * a * h * h
            done += h
        return R, V

    n = int(np.ceil((t_end - t0) / step - 1e-9))
    times = np.minimum(t0 + step * np.arange(n + 1), t_end)
    out = np.empty((n + 1, 6))
    out[0] = y0[:6]
    R, V = np.array(y0[:3], dtype=float), np.array(y0[3:6], dtype=float)
    for i in range(n):
        t1, t2 = times[i], times[i + 1]
        dt = t2 - t1
        a1 = slow(t1, R)
        R2, V2 = central(R, V, dt)
        a = 0.5 * (a1 + slow(t2, R2))
        V2 += a * dt
        R2 += 0.5 * a * dt * dt
        if secondary is not None:
            E = ephemeris(secondary, t2)
            rs, vs = R2 - E[:3], V2 - E[3:]
            rb = rs - vs * dt
            f = conic.kepler(mus[secondary], *rb, *vs, dt)
            R2, V2 = np.array(f[:3]) + E[:3], np.array(f[3:]) + E[3:]
        R, V = R2, V2
        out[i + 1, :3], out[i + 1, 3:] = R, V
    return times, out
