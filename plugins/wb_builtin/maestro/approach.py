"""MAESTRO modes 1 and 2, approach (retro) analysis (APROCH, CR-132910 l. 1556-1697; RETDV
l. 7050-7082; inventory 2.2): the case's trajectory is flown to closest approach of its
central body (the ``approach`` force's stop, ``{use: approach, stop: closest}``, or simply
the end of the case's flight), the approach conic is the osculating conic of the final
state, and on it the grid of retro trials over firing point and spin-axis attitude
(:mod:`workbench.retro`) gives each trial's post-retro orbit and the trim (TRIM) to the
circular orbit of radius ``radius`` and inclination ``inclination``. ``burn: impulsive``
is mode 2 (the impulse DELV at the firing point), ``burn: finite`` mode 1 (the retro burns
``burn_time`` seconds at constant thrust centred on the firing point, integrated: by the
engine on the case's forces with the thrust held inertially fixed, ``integrator: engine``,
the default, or by scipy about the central body's point mass, ``integrator: scipy``).

The firing grid follows KAPOPT (``kapopt``):

* 1: ``kfire`` + 1 true anomalies within ``spread`` (TRUE) of the closest approach, attitudes within
  ``cone`` of (``ra0``, ``dec0``) in ``jra`` and ``jdec`` steps;
* 2: the firing true anomaly stepped from asymptote to asymptote (``kfire`` points inside),
  attitudes stepped by (``delra``, ``deldec``) from (``ra0``, ``dec0``), ``jra`` x ``jdec``;
* 3: ``kfire`` + 1 points equally spaced in true anomaly between the times ``tfire1`` and
  ``tfire2`` (s from closest approach, negative before it), attitudes as for 2.

(``ra0``, ``dec0``) = (0, 0) means the anti-velocity at closest approach (l. 1641). DELV is
``delv`` when given, else RETDV's: the retro fuel ``retro_fuel`` burnt at ``isp_retro``
from the mass at the end of the flight. The trim motor (``isp_trim``) carries what the retro
leaves less ``drop`` (WDROP). Attitudes are in the frame of the case's state; inclinations are
about its z (``equator: frame``, the default) or the central body's true equator of date
(``equator: body``: MAESTRO's lunar true equator for the Moon). With ``model.ephemeris`` the
block also has the spin-axis-Sun angle at the retro (the spin axis anti-parallel to the
retro's thrust) and the shadows of the post-retro orbit (:mod:`wb_builtin.maestro.post`),
per attitude of the grids and for the best trial, and Table I's stations that see the
spacecraft at each firing point (their full views at the best trial's:
:func:`station_visibility`).
"""

from __future__ import annotations

import math
import time

import numpy as np

from workbench.astro import elements, mean_from_true, state_from_elements, true_from_mean
from workbench.bplane import bplane
from workbench.plugin import IM, Key, Section, run_structure

from workbench.constants import BODIES

from .common import result, start, vec

plugin_api = "1.0"

_DEG = math.pi / 180.0

def _check(values, fail):
    if values["kapopt"] == 3 and not values["tfire2"] > values["tfire1"]:
        fail("tfire2", f"expected a firing time after tfire1 ({values['tfire1']:g} s), got {values['tfire2']:g} s")


SECTION = Section("approach", "Approach and retro analysis (MAESTRO modes 1 and 2)", (
    Key("burn", type="choice", choices=("impulsive", "finite"), default="impulsive",
        doc="impulsive: mode 2, the impulse on the approach conic; finite: mode 1, the burn integrated"),
    Key("kapopt", type="whole", low=1, high=3, default=1,
        doc="KAPOPT: 1 spread about closest approach and a cone of attitudes; 2 asymptote to asymptote, "
            "attitudes stepped; 3 between two firing times, attitudes stepped"),
    Key("kfire", type="whole", low=0, high=200, default=4, doc="KFIRE: firing steps (kfire + 1 points)"),
    Key("spread", unit="deg", low=0.0, default=5.0 * _DEG, doc="TRUE (kapopt 1): half-spread of the firing true anomaly"),
    Key("tfire1", unit="s", default=-600.0, doc="TFIRE1 (kapopt 3): first firing time from closest approach"),
    Key("tfire2", unit="s", default=600.0, doc="TFIRE2 (kapopt 3): last firing time from closest approach"),
    Key("ra0", unit="deg", default=0.0, doc="RA0: the attitude grid's first (or central) right ascension"),
    Key("dec0", unit="deg", default=0.0, doc="DEC0: its declination; ra0 = dec0 = 0: the anti-velocity at closest "
        "approach"),
    Key("cone", unit="deg", low=0.0, default=4.0 * _DEG, doc="CONE (kapopt 1): half-width of the attitude grid"),
    Key("delra", unit="deg", default=1.0 * _DEG, doc="DELRA (kapopt 2, 3): right-ascension step"),
    Key("deldec", unit="deg", default=1.0 * _DEG, doc="DELDEC (kapopt 2, 3): declination step"),
    Key("jra", type="whole", low=1, high=60, default=4, doc="JRA: right-ascension steps"),
    Key("jdec", type="whole", low=1, high=60, default=4, doc="JDEC: declination steps"),
    Key("delv", unit="m/s", low=0.0, strict_low=True, doc="DELV: the retro's Delta-v; default RETDV's from the "
        "retro fuel"),
    Key("burn_time", unit="s", low=0.0, strict_low=True, default=20.0, doc="RBURN: the retro's burn time (burn: finite)"),
    Key("integrator", type="choice", choices=("engine", "scipy"), default="engine",
        doc="burn: finite: the retro flown by the engine (the case's forces, thrust held inertially fixed) or by "
            "scipy's DOP853 about the central body's point mass"),
    Key("isp_retro", unit="s", low=0.0, strict_low=True, default=282.5, doc="ASPR: the retro motor's specific impulse"),
    Key("isp_trim", unit="s", low=0.0, strict_low=True, default=226.0, doc="ASPMC: the trim motor's specific impulse"),
    Key("retro_fuel", unit="kg", low=0.0, strict_low=True, default=71.1, doc="WRETRO: the retro fuel (for RETDV)"),
    Key("drop", unit="kg", low=0.0, default=0.0, doc="WDROP: mass dropped after the retro"),
    Key("radius", unit="km", low=0.0, strict_low=True, required=True, doc="r_d: radius of the desired circular orbit"),
    Key("inclination", unit="deg", low=0.0, high=math.pi, required=True,
        doc="i_d: its inclination (about z of the case's frame, or the body's equator: equator)"),
    Key("dead_band", unit="deg", low=0.0, default=0.0, doc="no plane change within this of i_d"),
    Key("equator", type="choice", choices=("frame", "body"), default="frame",
        doc="what inclinations are measured about: frame, z of the case's frame; body, the central body's true "
            "equator of date (MAESTRO's lunar true equator for the Moon; needs model.ephemeris for its frame)"),
), doc="MAESTRO modes 1 and 2: the case flown to closest approach, then the grids of retro trials over firing "
       "point and attitude (post-retro eccentricity, trim fuel) and the best trial.",
    owner="wb-builtin", manual="CR-132910 l. 1556-1697, 7050-7082",
    template="{radius: 2838 km, inclination: 59 deg}", check=_check)


def _finite(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def _time_of(mu: float, el, nu: float) -> float:
    """Time (s) from periapsis to true anomaly ``nu`` on the conic ``el`` (negative before)."""
    a = abs(el.a)
    return mean_from_true(el.e, nu) / math.sqrt(mu / a**3)


def _anomaly_at(mu: float, el, t: float) -> float:
    return true_from_mean(el.e, t * math.sqrt(mu / abs(el.a) ** 3))


def firing_points(mu: float, el, spec) -> np.ndarray:
    """The firing true anomalies (rad) of KAPOPT ``spec['kapopt']`` on the approach conic ``el``."""
    n = int(spec["kfire"])
    if spec["kapopt"] == 1:
        return (np.zeros(1) if n == 0 else -spec["spread"] + np.arange(n + 1) * (2.0 * spec["spread"] / n))
    if spec["kapopt"] == 2:
        edge = math.acos(-1.0 / el.e) if el.e > 1.0 else math.pi
        return -edge + np.arange(1, n + 2) * (2.0 * edge / (n + 2))
    f1, f2 = _anomaly_at(mu, el, spec["tfire1"]), _anomaly_at(mu, el, spec["tfire2"])
    return np.array([f1]) if n == 0 else f1 + np.arange(n + 1) * ((f2 - f1) / n)


def analyse(mu: float, r, v, mass: float, spec, pole=(0.0, 0.0, 1.0), sun=None, radius: float | None = None,
            fly=None) -> dict:
    """The block of the approach mode from the final state (r, v) and mass of the flight,
    inclinations about ``pole``; ``sun`` the Sun's position from the central body (m) at
    closest approach, for the Sun angles and shadows of the post-retro orbits (of the body's
    mean ``radius``), or None; ``fly`` the finite retro's integration (:func:`retro_on_engine`;
    None: scipy's about the point mass)."""
    from workbench import retro

    el = elements(mu, r, v)
    r_ca, v_ca = state_from_elements(mu, el._replace(nu=0.0))  # the conic's closest approach
    firing = firing_points(mu, el, spec)
    cone = spec["cone"] if spec["kapopt"] == 1 else None
    n_ra, n_dec = int(spec["jra"]), int(spec["jdec"])
    ras, decs = retro.attitudes(spec["ra0"], spec["dec0"], v_ca, spec["delra"], spec["deldec"], n_ra, n_dec, cone)
    if spec.get("delv") is not None:
        delv = spec["delv"]
    else:
        delv = retro.retro_dv(0.0, mass, spec["isp_trim"], spec["isp_retro"], spec["retro_fuel"])[0]
    common = dict(r_d=spec["radius"], inc_d=spec["inclination"], mass=mass, isp_trim=spec["isp_trim"],
                  isp_retro=spec["isp_retro"], drop=spec["drop"], dead_band=spec["dead_band"], pole=pole)
    if spec["burn"] == "finite":
        grid = retro.finite(mu, r_ca, v_ca, delv, spec["burn_time"], firing, ras, decs, fly=fly, **common)
    else:
        grid = retro.impulsive(mu, r_ca, v_ca, delv, firing, ras, decs, **common)
    h = np.cross(r_ca, v_ca)
    k = np.asarray(pole, dtype=float)
    conic = {"periapsis": el.p / (1.0 + el.e), "e": el.e, "a": el.a,
             "inclination": math.acos(max(-1.0, min(1.0, float(h @ k) / float(np.linalg.norm(h))))),
             "closest_approach_position": vec(r_ca), "closest_approach_velocity": vec(v_ca),
             "time_to_closest_approach": -_time_of(mu, el, el.nu)}
    if el.e > 1.0:
        bp = bplane(mu, r_ca, v_ca)
        conic.update(v_infinity=math.sqrt(-mu / el.a), b_t=bp.b_t, b_r=bp.b_r, b_mag=bp.b_mag)  # T = S x z
    best = grid.best
    block = {
        "mode": 1 if spec["burn"] == "finite" else 2, "burn": spec["burn"], "kapopt": spec["kapopt"],
        "delv": delv, "burn_time": spec["burn_time"] if spec["burn"] == "finite" else 0.0, "mass": mass,
        "approach_conic": conic,
        "firing_true_anomalies": vec(firing), "firing_times": [_time_of(mu, el, f) for f in firing],
        "right_ascensions": vec(ras), "declinations": vec(decs),
        "min_eccentricity": [[_finite(x) for x in row] for row in grid.eccentricity],
        "trim_fuel": [[_finite(x) for x in row] for row in grid.trim_fuel],
        "trials": len(grid.trials), "captured": sum(t.orbit.captured for t in grid.trials),
        "units": "SI: m, m/s, s, kg, rad; the grids are indexed [right ascension][declination]",
    }
    if best is not None:
        o = best.orbit
        block["best"] = {"true_anomaly": best.true_anomaly, "time": _time_of(mu, el, best.true_anomaly),
                         "ra": best.ra, "dec": best.dec, "trim_dv": best.trim_dv, "trim_fuel": best.trim_fuel,
                         "orbit": {"a": o.a, "e": o.e, "inclination": o.inc, "argp": o.argp, "periapsis": o.r_p,
                                   "apoapsis": _finite(o.r_a)}}
    else:
        block["best"] = None
    block["equator"] = spec["equator"]
    block["pole"] = vec(k)
    if sun is not None:
        block.update(lighting(mu, grid, np.asarray(sun, dtype=float), radius, block["best"]))
    return block


def lighting(mu: float, grid, sun, radius: float, best: dict | None) -> dict:
    """The spin-axis-Sun angle at the retro (the spin axis anti-parallel to the retro's thrust,
    l. 7113) and the shadows of the post-retro orbit (SHORB2; the Sun fixed at its place at
    closest approach), per attitude of the grids (the firing point of least trim fuel there)
    and for the best trial."""
    from workbench.retro import attitude
    from workbench.sun_angles import angle

    from .post import shadow_summary

    n_ra, n_dec = len(grid.ras), len(grid.decs)
    sun_angle = [[None] * n_dec for _ in range(n_ra)]
    umbra = [[None] * n_dec for _ in range(n_ra)]
    chosen = {}
    for k, t in enumerate(grid.trials):
        ij = ((k // n_dec) % n_ra, k % n_dec)
        if math.isfinite(t.trim_fuel) and (ij not in chosen or t.trim_fuel < chosen[ij].trim_fuel):
            chosen[ij] = t

    def light(t):
        r, v = t.state
        sa = angle(-attitude(t.ra, t.dec), sun - np.asarray(r))
        return sa, shadow_summary(mu, r, v, sun, radius)

    for (i, j), t in chosen.items():
        sa, sh = light(t)
        sun_angle[i][j] = sa
        umbra[i][j] = sh["umbra"]["duration"] if sh else None
    out = {"sun_angle": sun_angle, "umbra_duration": umbra}
    if best is not None and grid.best is not None:
        sa, sh = light(grid.best)
        best["sun_angle"], best["shadow"] = sa, sh
        best["state_after_retro"] = vec(np.concatenate(grid.best.state))
    return out


def station_visibility(case, eph, mu: float, block: dict, t_ca_abs: float) -> dict:
    """Table I's stations' view of the spacecraft at the firing points on the approach conic
    (before the retro; POST's KEL), from the case's ephemeris ``eph``: the names of the
    stations that see it at each firing point, and the full views
    (:func:`workbench.tracking.views`) at the best trial's; closest approach at ``t_ca_abs``
    (TDB s past J2000)."""
    from workbench import retro, tracking

    if getattr(eph, "frame", None) not in tracking.FRAMES:
        return {}
    conic = block["approach_conic"]
    r_ca, v_ca = conic["closest_approach_position"], conic["closest_approach_velocity"]

    def views(nu, t):
        r, v = retro._state_on_conic(mu, r_ca, v_ca, nu)
        return tracking.views(t_ca_abs + t, r, v, eph, center=case.central_body)

    out = {"stations_seeing_firing_points": [[w["name"] for w in views(nu, t) if w["visible"]]
                                             for nu, t in zip(block["firing_true_anomalies"], block["firing_times"])]}
    if block["best"] is not None:
        block["best"]["stations_at_firing"] = views(block["best"]["true_anomaly"], block["best"]["time"])
    return out


def retro_on_engine(case, registry, spec, t_ca: float, mass: float):
    """Mode 1's retro flown by the engine: fly(t, r, v, u, mdot) -> (r, v) at burnout, the burn
    of ``spec['burn_time']`` s from (r, v) at ``t`` s from closest approach (``t_ca``, s from
    the case's start) along ``u``, on the case's forces without the approach stop."""
    from .verification import EngineBurn

    eng = EngineBurn(case, registry, case.central_body, coast_after=False)

    def fly(t, r, v, u, mdot):
        f, _ = eng.fly(t_ca + t, np.concatenate([r, v, [mass]]), u, spec["burn_time"], spec["isp_retro"], mdot)
        if not f.ok:
            raise ValueError(f"the retro burn at {t:.6g} s from closest approach failed: {f.message}")
        return f.final_y[:3].copy(), f.final_y[3:6].copy()
    return fly


def geometry(case, model, spec, y, t_final: float, mu: float):
    """(the reference pole, the Sun from the central body, the time of the conic's closest
    approach, TDB s past J2000) from ``model`` (a FlightModel of the case, None without
    model.ephemeris: the Sun is then None)."""
    from .post import reference_pole

    el = elements(mu, y[:3], y[3:6])
    t_ca = float(case.inputs.get("epoch", 0.0)) + t_final - _time_of(mu, el, el.nu)
    if model is None:
        if spec["equator"] == "body":
            raise ValueError("equator: body needs model.ephemeris (the frame of the case's states)")
        return (0.0, 0.0, 1.0), None, t_ca
    pole = reference_pole(spec["equator"], case.central_body, case.ephemeris.options.get("frame") or "icrf", t_ca)
    sun = model.body_state("sun", case.central_body, t_ca)[:3]
    return pole, sun, t_ca


class ApproachMode:
    """MAESTRO modes 1 and 2 on the case's flight to closest approach."""

    description = ("approach and retro analysis (MAESTRO modes 1, 2): the flight to closest approach, then the "
                   "grids of retro firing point and attitude, post-retro orbits and trim fuel")
    options = ()
    section = SECTION

    def applies(self, case) -> bool:
        return "approach" in case.sections and case.structure == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        t0 = time.perf_counter()
        flown = run_structure(case, registry, observer, should_stop)
        flight = flown.final_flight
        if flight is None or not flight.ok:
            return result(case, "approach", "failed", f"approach: the flight to closest approach failed: "
                          f"{flown.message}", t0, {}, flight, flown.trajectories)
        mu = start(case, registry)[3]
        y = flight.final_y
        spec = case.sections["approach"]
        try:
            model = None
            if case.ephemeris is not None:
                from workbench.engine.flight import FlightModel

                model = FlightModel(case, registry)
            pole, sun, t_ca_abs = geometry(case, model, spec, y, flight.final_t, mu)
            fly = None
            if spec["burn"] == "finite" and spec["integrator"] == "engine":
                t_ca = t_ca_abs - float(case.inputs.get("epoch", 0.0))  # s from the case's start
                fly = retro_on_engine(case, registry, spec, t_ca, float(y[IM]))
            block = analyse(mu, y[:3], y[3:6], float(y[IM]), spec, pole, sun, BODIES[case.central_body][2], fly)
            if model is not None:
                block.update(station_visibility(case, model.ephemeris, mu, block, t_ca_abs))
        except ValueError as exc:
            return result(case, "approach", "failed", f"approach: {exc}", t0, {}, flight, flown.trajectories)
        best = block["best"]
        msg = (f"{flown.message}; mode {block['mode']}: {block['trials']} retro trials of {block['delv']:.2f} m/s, "
               f"{block['captured']} captured; " + (
                   f"the best at {best['time']:.1f} s from closest approach, RA {math.degrees(best['ra']):.3f} deg, "
                   f"Dec {math.degrees(best['dec']):.3f} deg, e {best['orbit']['e']:.5f}, trim {best['trim_dv']:.3f} m/s "
                   f"({best['trim_fuel']:.3f} kg)" if best else "none captured"))
        if best and best.get("shadow"):
            msg += (f"; its spin axis {math.degrees(best['sun_angle']):.2f} deg from the Sun, umbra "
                    f"{best['shadow']['umbra']['duration'] / 60:.2f} min, penumbra "
                    f"{best['shadow']['penumbra']['duration'] / 60:.2f} min per orbit")
        res = result(case, "approach", "completed", msg, t0, block, flight, flown.trajectories)
        res.rhs_evaluations, res.steps = flown.rhs_evaluations, flown.steps
        return res
