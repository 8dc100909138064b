"""PROTO's two-dimensional scans of mode 3 (CR-132910 l. 6755-6770, FIXATG l. 3537-3604;
inventory 2.3), inside the scan over execution times:

* :func:`flight_time_scan` (KTF > 0): at one execution time, FTA solved at ``count``
  flight times ``flight_time`` + j ``step`` (PSID(3) = DTFIN and one-hour steps in MAESTRO),
  each from the previous solution, the partials regenerated on every fourth flight time
  and reused between (as PROTO salvages its gradients);
* :func:`fixed_attitude_scan` (KTF < 0): no targeting; the correction held along a fixed
  direction (RAI, DECI; or a grid of directions CONE apart about it) with its magnitude
  stepped from zero in ``count`` steps of ``step``
  (DINK in MAESTRO), each flown to closest approach: the arrival (radius, inclination,
  flight time) and FIXATG's three retro quantities, with the retro and trim attitudes free:
  the radius at the opposite apsis after RETDV's retro at periapsis (ROPA), the fuel to
  circularize at periapsis (FCP) and the total correction fuel (TCF, midcourse and trim);
  ``below_surface`` marks a closest approach inside the target's mean radius (KRASH).

Both work on a :class:`~wb_builtin.maestro.midcourse.Coast` and the mode's spec, without
file I/O. SI: m, m/s, s, kg, rad.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.constants import BODIES

from .common import fuel, vec

#: PROTO regenerates the gradients every fourth hour of the flight-time scan (l. 6766)
REGENERATE_EVERY = 4


def thrust_direction(ra: float, dec: float) -> np.ndarray:
    """The unit vector of right ascension ``ra`` and declination ``dec`` (rad)."""
    return np.array([math.cos(dec) * math.cos(ra), math.cos(dec) * math.sin(ra), math.sin(dec)])


def _arrival(block: dict) -> dict:
    return {k: block["achieved"][k] for k in ("b_t", "b_r", "radius_at_closest_approach", "inclination",
                                              "flight_time", "v_infinity")}


def flight_time_scan(coast, spec: dict, base: dict, count: int, step: float, solve) -> list[dict]:
    """FTA at ``count`` flight times from ``spec['flight_time']`` (s from the case's start) in
    steps of ``step`` (s), at ``coast.t_exec``; ``base`` the execution time's solution (the
    first start), ``solve`` the mode's solver (coast, spec, start) -> block."""
    rows, near = [], base
    t_f0 = spec["flight_time"] if spec["flight_time"] is not None else base["uncorrected"]["flight_time"]
    for j in range(count):
        t_f = t_f0 + j * step
        regenerate = int(spec["ngropt"]) if j % REGENERATE_EVERY == 0 or near["partials"] is None else 0
        start = (near["dv"], np.array(near["partials"]) if near["partials"] else None)
        before = coast.flights
        one = solve(coast, dict(spec, law="fixed-time-of-arrival", flight_time=t_f, staged=False,
                                ngropt=max(regenerate, 0)), start=start)
        rows.append({"execution_time": coast.t_exec, "flight_time": t_f, "converged": one["converged"],
                     "trials": one["trials"], "partials_regenerated": regenerate > 0,
                     "flights": coast.flights - before, "dv": one["dv"], "dv_size": one["dv_size"],
                     "fuel": one["fuel"], "burn_time": one["burn_time"],
                     "total_fuel": one["post"]["total_fuel"], "trim_dv": one["post"].get("trim_dv"),
                     "achieved": _arrival(one)})
        if one["converged"]:
            near = one
    return rows


def attitudes(spec: dict) -> list[tuple[float, float]]:
    """FIXATG's thrust directions (RA, Dec): (``right_ascension``, ``declination``) alone, or
    the grid of ``attitude_ra_steps`` x ``attitude_dec_steps`` (JRA, JDEC) directions
    ``attitude_step`` (CONE) apart centred on it (the manual gives the steps, not where the
    grid lies: centred here, so that it brackets the nominal attitude)."""
    n_ra, n_dec, cone = int(spec.get("attitude_ra_steps", 1)), int(spec.get("attitude_dec_steps", 1)), \
        spec.get("attitude_step", 0.0)
    return [(spec["right_ascension"] + (i - 0.5 * (n_ra - 1)) * cone, spec["declination"] + (j - 0.5 * (n_dec - 1)) * cone)
            for i in range(n_ra) for j in range(n_dec)]


def fixed_attitude_scan(coast, spec: dict, count: int, step: float, measures, post) -> list[dict]:
    """FIXATG at ``coast.t_exec``: the correction along each of :func:`attitudes` of magnitude
    k ``step`` (m/s), k = 0 .. ``count``, flown to closest approach; ``measures`` and ``post``
    the mode's arrival and fuel budget."""
    y_exec = coast.execution_state()
    rows = []
    for ra, dec in attitudes(spec):
        rows += _one_attitude(coast, spec, y_exec, ra, dec, count, step, measures, post)
    return rows


def _one_attitude(coast, spec, y_exec, ra, dec, count, step, measures, post) -> list[dict]:
    from .common import G0

    u = thrust_direction(ra, dec)
    mass = float(y_exec[6])
    rows = []
    for k in range(count + 1):
        size = k * step
        row = {"execution_time": coast.t_exec, "dv_size": size, "dv": vec(size * u),
               "right_ascension": ra, "declination": dec}
        got = coast.arrive(y_exec, size * u)
        if got is None:
            rows.append(dict(row, reached=False))
            continue
        rel, v_rel, t = got
        m = measures(spec, coast.mu_t, rel, v_rel, t)
        budget = post(spec, coast.mu_t, rel, v_rel, mass, size, t=t)
        r_p, v_p = m["radius_at_closest_approach"], float(np.linalg.norm(v_rel))
        left = mass * math.exp(-size / (G0 * spec["isp"]))  # after the midcourse burn
        circularize = fuel(left, v_p - math.sqrt(coast.mu_t / r_p), spec["isp_retro"])
        orbit = budget.get("orbit") or {}
        rows.append(dict(row, reached=True, radius_at_closest_approach=r_p, inclination=m["inclination"],
                         below_surface=r_p < BODIES[coast.target][2],
                         flight_time=t, b_t=m["b_t"], b_r=m["b_r"], opposite_apsis=orbit.get("apoapsis"),
                         circularization_fuel=circularize, total_fuel=budget["total_fuel"],
                         midcourse_fuel=budget["midcourse_fuel"]))
    return rows
