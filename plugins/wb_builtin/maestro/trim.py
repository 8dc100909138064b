"""MAESTRO mode 7, post-injection trim (ARMPIT, CR-132910 l. 1707-1764; TRIM l. 8437-8573;
TRIM2 and TWOPIT l. 8575-8738, 8980-9038): from the orbit of the case's initial state about
its central body to the circular orbit of radius ``radius`` and inclination
``inclination``, by both of MAESTRO's strategies (:mod:`workbench.trim`):

* the optimal two-impulse 180-degree transfer with the plane change shared between the
  impulses (F. T. Sun's method, TRIM2), searched over the first impulse's point (TWOPIT);
* the Hohmann transfer and a separate plane change at the node of larger radius (TRIM).

The case's section::

    trim:
      radius: 2838 km         # r_d (RO, input 444)
      inclination: 59 deg     # i_d, about z of the case's frame
      dead_band: 0.1 deg      # no plane change within it; beyond it, to its edge
      isp: 226 s              # the trim motor (ASPMC), for the fuel
      points: 180             # TWOPIT's scan of the initial orbit

The inclinations are measured from z of the frame of the initial state (for MAESTRO's
lunar true equator, give the state in that frame). The mass is the case's start mass.
"""

from __future__ import annotations

import math
import time

from workbench.plugin import Key, Section

from .common import fuel, result, start, vec

plugin_api = "1.0"

SECTION = Section("trim", "Post-injection trim (MAESTRO mode 7)", (
    Key("radius", unit="km", low=0.0, strict_low=True, required=True, quantity="trim.radius",
        doc="radius of the desired circular orbit (RO)"),
    Key("inclination", unit="deg", low=0.0, high=math.pi, required=True, quantity="trim.inclination",
        doc="inclination of the desired orbit about z of the case's frame"),
    Key("dead_band", unit="deg", low=0.0, default=0.0,
        doc="no plane change within this of the inclination; beyond it, the change is to the band's edge"),
    Key("isp", unit="s", low=0.0, strict_low=True, default=226.0,
        doc="specific impulse of the trim motor (ASPMC), for the fuel"),
    Key("points", type="whole", low=8, default=180, doc="points of TWOPIT's scan of the initial orbit"),
), doc="MAESTRO mode 7: the two-impulse optimum (Sun, TRIM2/TWOPIT) and the Hohmann transfer with its plane "
       "change (TRIM) from the case's initial orbit to a circular orbit of given radius and inclination.",
    owner="wb-builtin", quantities=("trim.radius", "trim.inclination"), manual="CR-132910 l. 1707-1764, 8437-9038",
    template="{radius: 2838 km, inclination: 59 deg}")


def target_inclination(inc: float, inc_d: float, dead_band: float) -> float:
    """The inclination the trim goes to: the orbit's own within the dead band, else the
    band's nearer edge (as :func:`workbench.trim.hohmann` does for its plane change)."""
    d = inc - inc_d
    return inc if abs(d) <= dead_band else inc_d + math.copysign(dead_band, d)


def analyse(mu: float, r, v, mass: float, r_d: float, inc_d: float, dead_band: float, isp: float,
            points: int) -> dict:
    """The block of the trim mode for the orbit (r, v) (SI)."""
    from workbench import trim as _trim
    from workbench.astro import elements

    el = elements(mu, r, v)
    if not 0.0 <= el.e < 1.0:
        raise ValueError(f"the initial orbit is not an ellipse (e = {el.e:.6g}): there is nothing to trim")
    inc_to = target_inclination(el.inc, inc_d, dead_band)
    two = _trim.two_impulse(mu, el.p, el.e, el.inc, el.raan, el.argp, r_d, inc_to, points=points)
    hoh = _trim.hohmann(mu, el.p, el.e, el.inc, el.argp, r_d, inc_d, dead_band)
    r_p, r_a = el.p / (1.0 + el.e), el.p / (1.0 - el.e)
    out = {
        "initial_orbit": {"a": el.a, "e": el.e, "p": el.p, "periapsis": r_p, "apoapsis": r_a,
                          "inclination": el.inc, "raan": el.raan, "argp": el.argp, "true_anomaly": el.nu},
        "desired": {"radius": r_d, "inclination": inc_d, "dead_band": dead_band, "inclination_reached": inc_to,
                    "plane_change": abs(inc_to - el.inc)},
        "mass": mass, "isp": isp,
        "hohmann": {"total": hoh.total, "dv1": hoh.dv1, "dv2": hoh.dv2, "dv_plane": hoh.dv_plane,
                    "plane_change_radius": hoh.plane_change_radius, "fuel": fuel(mass, hoh.total, isp)},
        "units": "SI: m, m/s, rad, kg",
    }
    if two is None:
        out["two_impulse"] = None
    else:
        out["two_impulse"] = {
            "total": two.total, "dv1": float(_norm(two.dv1)), "dv2": float(_norm(two.dv2)),
            "dv1_vector": vec(two.dv1), "dv2_vector": vec(two.dv2), "true_anomaly": two.true_anomaly,
            "point": vec(two.r1), "velocity_before": vec(two.v1), "second_point": vec(two.r2),
            "transfer_plane_angle": two.omega1, "final_plane_angle": two.sigma, "radial_speed": two.radial_speed,
            "fuel": fuel(mass, two.total, isp)}
    best = "two_impulse" if two is not None and two.total <= hoh.total else "hohmann"
    out["best"] = best
    out["saving"] = hoh.total - two.total if two is not None else 0.0
    return out


def _norm(x):
    return math.sqrt(sum(float(c) * float(c) for c in x))


class TrimMode:
    """MAESTRO mode 7 on the case's initial orbit (no trajectory is flown)."""

    description = ("post-injection trim (MAESTRO mode 7): Sun's two-impulse optimum against the Hohmann "
                   "transfer with its plane change, to a circular orbit of given radius and inclination")
    options = ()
    section = SECTION

    def applies(self, case) -> bool:
        return "trim" in case.sections and case.structure == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        t0 = time.perf_counter()
        spec = case.sections["trim"]
        r, v, mass, mu = start(case, registry)
        r_d = case.inputs.get("trim.radius", spec["radius"])
        inc_d = case.inputs.get("trim.inclination", spec["inclination"])
        try:
            block = analyse(mu, r, v, mass, r_d, inc_d, spec["dead_band"], spec["isp"], int(spec["points"]))
        except ValueError as exc:
            return result(case, "trim", "failed", f"trim: {exc}", t0, {})
        two, hoh = block["two_impulse"], block["hohmann"]
        msg = (f"trim to {r_d / 1e3:.6g} km at {math.degrees(inc_d):.6g} deg: "
               + (f"two-impulse {two['total']:.4f} m/s ({two['fuel']:.4g} kg), " if two else
                  "no two-impulse 180-degree transfer reaches that plane, ")
               + f"Hohmann with plane change {hoh['total']:.4f} m/s ({hoh['fuel']:.4g} kg)")
        return result(case, "trim", "completed", msg, t0, block)
