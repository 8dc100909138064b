"""MAESTRO mode 6, lunar orbit lifetime (FOWARD, CR-132910 l. 387; inventory 2.6): the
case's orbit flown to impact or to the end of its stage, by the averaged mean elements and
by Cowell on the engine (:mod:`workbench.lifetime`), with each method's lifetime and its
history of periapsis altitude, eccentricity and inclination, and the figures of those
(``workbench run --plots DIR``, ``workbench plot``).

The case's section::

    lifetime:
      impact_altitude: 0 km   # the impact: this altitude above the body's reference radius
      method: both            # averaged | cowell | both
      nord: 6                 # NORD: Gauss-Legendre nodes of the averaging
      intervals: 3            # INT: sub-intervals of the revolution
      chunk: 5 d              # the averaged runs' span between altitude checks

The force model, the start (any ``initial_state`` form), the end time (the stage's
duration) and Cowell's integrator are the case's.
"""

from __future__ import annotations

import time

from workbench.plugin import Key, Section

from .common import result

plugin_api = "1.0"

METHODS = ("both", "averaged", "cowell")

SECTION = Section("lifetime", "Lunar orbit lifetime (MAESTRO mode 6)", (
    Key("impact_altitude", unit="km", default=0.0,
        doc="the impact: altitude above the central body's reference radius (the altitude quantity's)"),
    Key("method", type="choice", choices=METHODS, default="both",
        doc="averaged mean elements (METH 5 with AVSTRT), Cowell on the engine, or both"),
    Key("nord", type="whole", low=2, high=16, default=6, doc="NORD: Gauss-Legendre nodes of the averaging"),
    Key("intervals", type="whole", low=1, high=16, default=3, doc="INT: sub-intervals of the averaged revolution"),
    Key("chunk", unit="d", low=0.0, strict_low=True, default=5 * 86400.0,
        doc="span of each averaged run between checks of the altitude"),
), doc="MAESTRO mode 6: the orbit flown to impact (an altitude) or to the stage's end by the averaged mean "
       "elements and by Cowell; lifetime and the history of periapsis altitude, eccentricity and inclination.",
    owner="wb-builtin", manual="CR-132910 l. 387, 1802-1995", template="{impact_altitude: 0 km}")


def _days(t) -> str:
    return "no impact" if t is None else f"{t / 86400.0:.4f} d"


class LifetimeMode:
    """MAESTRO mode 6 on the case's orbit."""

    description = ("lunar orbit lifetime (MAESTRO mode 6): the orbit flown to impact or to the end by the "
                   "averaged mean elements and by Cowell, with the periapsis altitude, e and i histories")
    options = ()
    section = SECTION

    def applies(self, case) -> bool:
        return "lifetime" in case.sections and case.structure == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        from workbench import lifetime as L

        t0 = time.perf_counter()
        spec = case.sections["lifetime"]
        h_imp, method = float(spec["impact_altitude"]), spec["method"]
        epoch = case.inputs.get("epoch")
        runs, flight = [], None
        block = {"impact_altitude": h_imp, "end_time": float(case.inputs["stage[1].duration"]), "method": method,
                 "units": "SI: m, s, rad"}
        try:
            if method in ("both", "averaged"):
                avg = L.averaged(case, h_imp, nord=int(spec["nord"]), intervals=int(spec["intervals"]),
                                 chunk=float(spec["chunk"]), should_stop=should_stop)
                runs.append(avg)
                block["averaged"] = avg.to_json(epoch)
            if method in ("both", "cowell"):
                cow, flight = L.cowell(case, h_imp, registry=registry)
                runs.append(cow)
                block["cowell"] = cow.to_json(epoch)
        except (RuntimeError, ValueError) as exc:
            return result(case, "lifetime", "failed", f"lifetime: {exc}", t0, block, flight, 1 if flight else 0)
        msg = "lifetime: " + ", ".join(f"{h.method} {_days(h.lifetime)}" for h in runs)
        if len(runs) == 2 and runs[0].lifetime is not None and runs[1].lifetime is not None:
            diff = (runs[0].lifetime - runs[1].lifetime) / runs[1].lifetime
            block["difference"] = diff
            msg += f" (averaged {100 * diff:+.2f} % of Cowell's)"
        elif len(runs) == 2 and (runs[0].lifetime is None) != (runs[1].lifetime is None):
            msg += " (only one method finds an impact before the end)"
        msg += f", impact altitude {h_imp / 1e3:g} km, end {_days(block['end_time'])}"
        res = result(case, "lifetime", "completed", msg, t0, block, flight, 1 if flight is not None else 0)
        res.figures = L.figures(runs)
        if flight is not None:
            res.rhs_evaluations, res.steps = flight.rhs_evaluations, flight.steps
        return res
