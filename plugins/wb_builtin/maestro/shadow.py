"""Shadow times of a flight (MAESTRO's SHADOW, SADOUT, SHORB2 and QUIKIE; CR-132910 l. 7389-7413,
7560-7810, 6911-6984; inventory 5.1): the case's own problem is flown, then

* the entries and exits located during the integration (SHADOW, KSADOW 1) by the
  ``shadow-events`` force of the case (umbra and penumbra of the central and listed bodies,
  occultation), paired into passages;
* the per-orbit arcs on the osculating conic (SHORB2, KSADOW 2): at the start of each
  revolution the osculating ellipse and the Sun of that time give the umbra and penumbra
  arcs of the revolution by the quartic (:func:`workbench.shadow.conic_arcs`);
* the days with shadows: each calendar day (UTC) with arcs, their number, total and longest;
* QUIKIE's quick estimate of the shadow season of the initial orbit taken as circular.

The case's section::

    shadow:
      orbits: true             # SHORB2's per-orbit arcs (and the days from them)
      quikie: true             # the circular-orbit estimate
      sun_rate: 0.98561 deg/d  # QUIKIE's Psi-dot (the manual prints .998 deg/day)
      j2: 2.0323e-4            # QUIKIE's node rate: the central body's J2 ...
      third_body: earth        # ... and the tidal term of this body ("" none)
"""

from __future__ import annotations

import math
import time

from workbench.constants import BODIES, mu_of
from workbench.plugin import Key, Section, run_structure

from .common import result, start

plugin_api = "1.0"

_DEG = math.pi / 180.0
KINDS = ("umbra", "penumbra", "occultation")

SECTION = Section("shadow", "Shadow times (MAESTRO SHADOW, SHORB2, QUIKIE)", (
    Key("orbits", type="flag", default=True, doc="SHORB2: the umbra and penumbra arcs of each revolution on its "
        "osculating conic, and the days with shadows from them"),
    Key("quikie", type="flag", default=True, doc="QUIKIE: the shadow season of the initial orbit taken as circular"),
    Key("sun_rate", unit="deg/d", low=0.0, strict_low=True, default=0.98561 * _DEG / 86400.0,
        doc="QUIKIE: the Sun's apparent angular rate (the manual prints .998 deg/day)"),
    Key("j2", unit="1", low=0.0, default=2.0323e-4, doc="QUIKIE: the central body's J2 for the node rate "
        "(the Moon's, LP150Q)"),
    Key("third_body", type="choice", choices=("",) + tuple(BODIES), default="earth",
        doc="QUIKIE: the body whose tidal term moves the node (none: \"\")"),
), doc="Shadow times: the umbra, penumbra and occultation passages located during the flight (the "
       "shadow-events force), the per-orbit arcs by SHORB2's quartic, the days with shadows and QUIKIE's "
       "circular-orbit estimate.", owner="wb-builtin", manual="CR-132910 l. 6911-6984, 7389-7413, 7560-7810",
    template="{orbits: true, quikie: true}")


def passages(flight) -> list[dict]:
    """The passages of the located shadow events of ``flight``: per (kind, body), each
    entry paired with the next exit; an exit with no entry before it starts at the first
    record (``complete`` False), an entry with no exit ends at the last."""
    open_: dict[tuple[str, str], float] = {}
    out = []
    t0, t1 = float(flight.t[0]), float(flight.t[-1])
    for i in range(len(flight.t)):
        slot = flight.event_slot(i)
        if slot is None or slot.tag not in KINDS:
            continue
        kind, way, body = slot.name.split(" ", 2)
        key = (kind, body)
        t = float(flight.t[i])
        if way == "entry":
            open_[key] = t
        else:
            t_in = open_.pop(key, None)
            out.append({"kind": kind, "body": body, "entry": t0 if t_in is None else t_in, "exit": t,
                        "duration": t - (t0 if t_in is None else t_in), "complete": t_in is not None})
    for (kind, body), t_in in open_.items():
        out.append({"kind": kind, "body": body, "entry": t_in, "exit": t1, "duration": t1 - t_in, "complete": False})
    return sorted(out, key=lambda p: p["entry"])


def has_events(case) -> bool:
    return any(f.name == "shadow-events" for f in case.forces)


def orbit_arcs(model, flight, central: str, radius: float, mu: float, epoch: float) -> list:
    """SHORB2 revolution by revolution along the flight: at t_k the osculating ellipse (the
    nearest record carried by Kepler to t_k) and the Sun's position of t_k; t_{k+1} = t_k
    plus the osculating period. (kind, entry, exit) in s from the start."""
    import numpy as np

    from workbench.astro import elements, kepler, period
    from workbench.plugin import IR, IV
    from workbench.shadow import conic_arcs

    t, y = flight.t, flight.y
    out, tk = [], float(t[0])
    while tk < float(t[-1]):
        i = int(np.argmin(np.abs(t - tk)))
        r, v = kepler(mu, y[i, IR:IR + 3], y[i, IV:IV + 3], tk - float(t[i]))
        sun = model.body_state("sun", central, epoch + tk)[:3]
        out += [(a.kind, tk + a.entry, tk + a.exit) for a in conic_arcs(mu, r, v, sun, radius)
                if tk + a.entry <= float(t[-1])]
        tk += period(mu, elements(mu, r, v))
    return out


def quikie_block(model, spec, central: str, radius: float, mu: float, epoch: float, r, v) -> dict:
    """QUIKIE for the initial orbit, in the frame of the Sun's apparent path about the
    central body (z along r_sun x v_sun): a = |r|, i and the node about that z."""
    import numpy as np

    from workbench.shadow import node_rate, quikie

    s = model.body_state("sun", central, epoch)
    z = np.cross(s[:3], s[3:6])
    z /= np.linalg.norm(z)
    x = s[:3] / np.linalg.norm(s[:3])  # Psi = 0 at the start
    yv = np.cross(z, x)
    h = np.cross(r, v)
    h /= np.linalg.norm(h)
    inc = math.acos(max(-1.0, min(1.0, float(h @ z))))
    node_dir = np.cross(z, h)
    node = math.atan2(float(node_dir @ yv), float(node_dir @ x)) if np.linalg.norm(node_dir) > 1e-12 else 0.0
    a = float(np.linalg.norm(r))
    tidal = 0.0
    if spec["third_body"] and spec["third_body"] != central:
        b = model.body_state(spec["third_body"], central, epoch)[:3]
        tidal = mu_of(spec["third_body"]) / float(np.linalg.norm(b)) ** 3
    node_dot = node_rate(mu, a, inc, radius, spec["j2"], tidal)
    rate = spec["sun_rate"] - node_dot
    tf1, tf2, season = quikie(a, inc, -node, rate, radius, float(np.linalg.norm(s[:3])))
    return {"a": a, "inclination": inc, "gamma": -node, "node_rate": node_dot, "gamma_rate": rate,
            "tf1": tf1, "tf2": tf2, "in_season": season, "always_shadowed": tf1 is None,
            "note": "circular-orbit estimate about the plane of the Sun's apparent path (tf1 < 0: time until the "
                    "season ends; tf1 = tf2 = null: some shadow on every orbit, the manual's 999.9)"}


class ShadowMode:
    """The case's own problem, then its final trajectory's shadow times."""

    description = ("shadow times (MAESTRO SHADOW, SHORB2, QUIKIE): located umbra/penumbra passages, per-orbit "
                   "arcs by the quartic, the days with shadows and the circular-orbit estimate")
    options = ()
    section = SECTION

    def applies(self, case) -> bool:
        return "shadow" in case.sections and case.structure == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        from workbench.engine.flight import FlightModel
        from workbench.plugin import IR, IV
        from workbench.shadow import by_day

        t0 = time.perf_counter()
        flown = run_structure(case, registry, observer, should_stop)
        flight = flown.final_flight
        if flight is None or not flight.ok:
            return result(case, "shadow", "failed", f"shadow: the flight failed: {flown.message}", t0, {}, flight,
                          flown.trajectories)
        spec = case.sections["shadow"]
        central = case.central_body
        epoch = float(case.inputs.get("epoch", 0.0))
        model = FlightModel(case, registry)
        mu, radius = start(case, registry)[3], BODIES[central][2]
        block = {"units": "s from the start; SI", "central_body": central, "radius": radius}
        notes = []
        if has_events(case):
            from workbench import epochs

            located = passages(flight)
            for p in located:  # SADOUT's calendar dates
                p["entry_utc"], p["exit_utc"] = (epochs.iso(epoch + p[k], "UTC") for k in ("entry", "exit"))
            block["passages"] = located
            block["days"] = by_day([(p["kind"] + (" " + p["body"] if p["body"] != central else ""), p["entry"],
                                     p["exit"]) for p in located], epoch)
            n_u = sum(p["kind"] == "umbra" for p in located)
            notes.append(f"{len(located)} passages located ({n_u} umbra)")
        else:
            notes.append("no shadow-events force in the case: no located passages")
        try:
            if spec["orbits"]:
                arcs = orbit_arcs(model, flight, central, radius, mu, epoch)
                block["orbit_arcs"] = [{"kind": k, "entry": a, "exit": b, "duration": b - a} for k, a, b in arcs]
                block["orbit_days"] = by_day(arcs, epoch)
                notes.append(f"{sum(k == 'umbra' for k, _, _ in arcs)} umbra arcs by the quartic on "
                             f"{len(block['orbit_days'])} days")
            if spec["quikie"]:
                y = flight.y[0]
                q = quikie_block(model, spec, central, radius, mu, epoch, y[IR:IR + 3], y[IV:IV + 3])
                block["quikie"] = q
                notes.append("QUIKIE: shadow on every orbit" if q["always_shadowed"] else
                             f"QUIKIE: {'in' if q['in_season'] else 'out of'} the shadow season, tf1 "
                             f"{q['tf1'] / 86400:.3f} d, shadow-free {q['tf2'] / 86400:.3f} d")
        except ValueError as exc:
            return result(case, "shadow", "failed", f"shadow: {exc}", t0, block, flight, flown.trajectories)
        res = result(case, "shadow", "completed", f"{flown.message}; shadow: " + "; ".join(notes), t0, block, flight,
                     flown.trajectories)
        res.rhs_evaluations, res.steps = flown.rhs_evaluations, flown.steps
        return res
