"""MAESTRO modes 1 and 2, approach (retro) analysis (APROCH, CR-132910 l. 1556-1697; RETDV
l. 7050-7082; inventory 2.2): the case's trajectory is flown to closest approach of its
central body (the ``approach`` force's stop, ``{use: approach, stop: closest}``, or simply
the end of the case's flight), the approach conic is the osculating conic of the final
state, and on it the grid of retro trials over firing point and spin-axis attitude
(:mod:`workbench.retro`) gives each trial's post-retro orbit and the trim (TRIM) to the
circular orbit of radius ``radius`` and inclination ``inclination``. ``burn: impulsive``
is mode 2 (the impulse DELV at the firing point), ``burn: finite`` mode 1 (the retro burns
``burn_time`` seconds at constant thrust centred on the firing point, integrated).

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
leaves less ``drop`` (WDROP). Angles are in the frame of the case's state, about its z.
"""

from __future__ import annotations

import math
import time

import numpy as np

from workbench.astro import elements, mean_from_true, state_from_elements, true_from_mean
from workbench.bplane import bplane
from workbench.plugin import IM, Key, Section, run_structure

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
    Key("isp_retro", unit="s", low=0.0, strict_low=True, default=282.5, doc="ASPR: the retro motor's specific impulse"),
    Key("isp_trim", unit="s", low=0.0, strict_low=True, default=226.0, doc="ASPMC: the trim motor's specific impulse"),
    Key("retro_fuel", unit="kg", low=0.0, strict_low=True, default=71.1, doc="WRETRO: the retro fuel (for RETDV)"),
    Key("drop", unit="kg", low=0.0, default=0.0, doc="WDROP: mass dropped after the retro"),
    Key("radius", unit="km", low=0.0, strict_low=True, required=True, doc="r_d: radius of the desired circular orbit"),
    Key("inclination", unit="deg", low=0.0, high=math.pi, required=True, doc="i_d: its inclination about z"),
    Key("dead_band", unit="deg", low=0.0, default=0.0, doc="no plane change within this of i_d"),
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


def analyse(mu: float, r, v, mass: float, spec) -> dict:
    """The block of the approach mode from the final state (r, v) and mass of the flight."""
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
                  isp_retro=spec["isp_retro"], drop=spec["drop"], dead_band=spec["dead_band"])
    if spec["burn"] == "finite":
        grid = retro.finite(mu, r_ca, v_ca, delv, spec["burn_time"], firing, ras, decs, **common)
    else:
        grid = retro.impulsive(mu, r_ca, v_ca, delv, firing, ras, decs, **common)
    conic = {"periapsis": el.p / (1.0 + el.e), "e": el.e, "a": el.a, "inclination": el.inc,
             "closest_approach_position": vec(r_ca), "closest_approach_velocity": vec(v_ca),
             "time_to_closest_approach": -_time_of(mu, el, el.nu)}
    if el.e > 1.0:
        bp = bplane(mu, r_ca, v_ca)
        conic.update(v_infinity=math.sqrt(-mu / el.a), b_t=bp.b_t, b_r=bp.b_r, b_mag=bp.b_mag)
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
    return block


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
        try:
            block = analyse(mu, y[:3], y[3:6], float(y[IM]), case.sections["approach"])
        except ValueError as exc:
            return result(case, "approach", "failed", f"approach: {exc}", t0, {}, flight, flown.trajectories)
        best = block["best"]
        msg = (f"{flown.message}; mode {block['mode']}: {block['trials']} retro trials of {block['delv']:.2f} m/s, "
               f"{block['captured']} captured; " + (
                   f"the best at {best['time']:.1f} s from closest approach, RA {math.degrees(best['ra']):.3f} deg, "
                   f"Dec {math.degrees(best['dec']):.3f} deg, e {best['orbit']['e']:.5f}, trim {best['trim_dv']:.3f} m/s "
                   f"({best['trim_fuel']:.3f} kg)" if best else "none captured"))
        res = result(case, "approach", "completed", msg, t0, block, flight, flown.trajectories)
        res.rhs_evaluations, res.steps = flown.rhs_evaluations, flown.steps
        return res
