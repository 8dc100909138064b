"""Lunar orbit lifetime (MAESTRO's mode 6, CR-132910 l. 387; inventory 2.6): the long-term
motion of an orbit about its central body under the case's force model, flown two ways,

* by the averaged mean elements (METH 5 with AVSTRT's start-up,
  :func:`workbench.propagation.averaged`), in chunks, until the mean periapsis altitude
  p / (1 + e) - R falls to the impact altitude; the impact is then the first periapsis
  passage (mean anomaly a multiple of 2 pi) after that, both located by bisection on
  short averaged runs from the last record before them;
* by Cowell, the engine's own flight (:class:`workbench.engine.flight.FlightModel`) with a
  located ``altitude`` event at the impact altitude that ends the flight,

and the history of periapsis altitude, eccentricity and inclination of each (mean elements
for the averaged run, osculating ones for Cowell). The manual does not state MAESTRO's
stopping rule (inventory 2.6): here it is the altitude above the central body's reference
radius (the ``altitude`` quantity's), reached or not before the case's end time.

Inclinations are measured from z of the frame of the case's state (ICRF for a case in it;
MAESTRO's lunar true equator needs the state given in that frame). SI: m, s, rad.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

TWO_PI = 2.0 * math.pi


@dataclass
class History:
    """One method's run: times (s from the case's start), periapsis altitude (m),
    eccentricity and inclination (rad) at its records, and the lifetime (s; None: no
    impact before the end)."""

    method: str
    t: np.ndarray
    periapsis_altitude: np.ndarray
    eccentricity: np.ndarray
    inclination: np.ndarray
    lifetime: float | None
    end: float  # s: the impact, or the end reached
    steps: int = 0
    notes: list[str] = field(default_factory=list)

    def to_json(self, epoch: float | None = None, points: int = 2000) -> dict:
        """The run for the results JSON, its history thinned to about ``points`` records
        (the first and the last kept)."""
        keep = np.unique(np.r_[np.arange(0, len(self.t), max(1, math.ceil(len(self.t) / points))), len(self.t) - 1])
        out = {"lifetime": self.lifetime, "impact": self.lifetime is not None, "end": self.end,
               "steps": self.steps, "history": {
                   "t": self.t[keep].tolist(), "periapsis_altitude": self.periapsis_altitude[keep].tolist(),
                   "eccentricity": self.eccentricity[keep].tolist(), "inclination": self.inclination[keep].tolist()}}
        if epoch is not None:
            from . import epochs

            out["end_tdb"] = epochs.iso(epoch + self.end, "TDB")
        if self.notes:
            out["notes"] = list(self.notes)
        return out


def _history(method, t, el, radius, lifetime, end, steps) -> History:
    """History of (n, 6) elements (e, omega, Omega, i, M, p)."""
    el = np.asarray(el, float)
    return History(method, np.asarray(t, float), el[:, 5] / (1.0 + el[:, 0]) - radius, el[:, 0].copy(),
                   el[:, 3].copy(), lifetime, end, steps)


def _bisect(f, lo: float, hi: float, tol: float) -> float:
    """The first t in (lo, hi] with f(t) true, f(lo) false and f(hi) true (to ``tol`` s)."""
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if f(mid):
            hi = mid
        else:
            lo = mid
    return hi


def _check_start(y0, mu: float, radius: float, impact_altitude: float) -> None:
    """A lifetime needs an ellipse that starts above the impact altitude."""
    from .astro import elements

    r = float(np.linalg.norm(y0[:3]))
    if r - radius <= impact_altitude:
        raise ValueError(f"the orbit starts at {(r - radius) / 1e3:.6g} km, not above the impact altitude "
                         f"({impact_altitude / 1e3:.6g} km)")
    e = elements(mu, y0[:3], y0[3:6]).e
    if not e < 1.0:
        raise ValueError(f"the initial orbit is not an ellipse (e = {e:.6g}): it has no lifetime to find")


def averaged(case, impact_altitude: float = 0.0, t_end: float | None = None, nord: int = 6, intervals: int = 3,
             chunk: float = 5 * 86400.0, tol: float = 1.0, dyn=None, should_stop=None) -> History:
    """The averaged lifetime (module text); ``chunk``: the span of each averaged run (s),
    after which the altitude is checked (the records of a run are its steps, hours apart);
    ``tol``: the located times' tolerance (s)."""
    from . import propagation as P
    from .kernels.layout import P_RADIUS

    dyn = dyn or P.CaseDynamics(case)
    radius = float(dyn.p[P_RADIUS])
    t_end = dyn.duration if t_end is None else float(t_end)
    _check_start(dyn.y0, dyn.mu, radius, impact_altitude)
    t0, mean = P.mean_start(case, dyn=dyn)

    def h_p(s):
        return s[5] / (1.0 + s[0]) - radius

    def run(t_from, s_from, t_to):
        return P.averaged(case, t_end=t_to, nord=nord, intervals=intervals, mean0=s_from, t0=t_from, dyn=dyn)

    ts, ss, steps = [np.array([t0])], [mean[None, :]], 0
    t, s = t0, mean
    crossed = (t0, mean, t0) if h_p(mean) <= impact_altitude else None  # down within the first revolution
    while t < t_end and crossed is None:
        if should_stop is not None and should_stop():
            break
        r = run(t, s, min(t + chunk, t_end))
        steps += r.steps
        below = np.flatnonzero(np.array([h_p(x) for x in r.states]) <= impact_altitude)
        if below.size:
            k = int(below[0])
            crossed = (r.t[k - 1], r.states[k - 1], r.t[k])
            ts.append(r.t[1:k]), ss.append(r.states[1:k])
        else:
            ts.append(r.t[1:]), ss.append(r.states[1:])
        t, s = float(r.t[-1]), r.states[-1]
    if crossed is None:
        t_all, s_all = np.concatenate(ts), np.concatenate(ss)
        out = _history("averaged", t_all, s_all, radius, None, float(t_all[-1]), steps)
        if t0 > 0.0:
            out.notes.append(f"mean elements from t = {t0:.6g} s (AVSTRT: half a revolution averaged)")
        return out
    ta, sa, tb = crossed

    def at(tq):
        return run(ta, sa, tq).final if tq > ta else sa

    t_low = _bisect(lambda tq: h_p(at(tq)) <= impact_altitude, ta, tb, tol) if tb > ta else ta
    s_low = at(t_low)
    # the first periapsis passage after: M reaches the next multiple of 2 pi (the mean
    # motion is positive, so M grows; a run of one mean period is short)
    m_next = TWO_PI * math.floor(s_low[4] / TWO_PI + 1.0)
    n = math.sqrt(dyn.mu * (1.0 - s_low[0] ** 2) ** 3 / s_low[5] ** 3)
    hi = t_low + 1.5 * (m_next - s_low[4]) / n + 60.0
    while at(hi)[4] < m_next:
        hi += (m_next - s_low[4]) / n
    t_imp = _bisect(lambda tq: at(tq)[4] >= m_next, t_low, hi, tol)
    t_all = np.concatenate(ts + [np.array([t_low, t_imp])])
    s_all = np.concatenate(ss + [s_low[None, :], at(t_imp)[None, :]])
    out = _history("averaged", t_all, s_all, radius, t_imp, t_imp, steps)
    out.notes.append(f"mean periapsis altitude reaches {impact_altitude:g} m at t = {t_low:.6g} s; impact at the "
                     f"next periapsis passage")
    return out


def cowell(case, impact_altitude: float = 0.0, t_end: float | None = None, registry=None):
    """The engine's flight of the case to impact (an ``altitude`` event ending the flight)
    or its end: (History of the osculating elements at the records, the Flight)."""
    from . import propagation as P
    from .case.model import EventSpec
    from .engine.flight import FlightModel
    from .kernels.layout import P_MU, P_RADIUS

    stop = EventSpec("altitude", float(impact_altitude), "end-flight", once=True)
    flown = dataclasses.replace(case, events=tuple(case.events) + (stop,))
    model = FlightModel(flown, registry)
    inputs = dict(flown.inputs)
    y0 = model.initial_state(inputs)
    env = model.environment(inputs)
    _check_start(y0, float(env.mu), float(env.radius), impact_altitude)
    if t_end is not None:
        inputs["stage[1].duration"] = float(t_end)
    flight = model.fly(inputs)
    if not flight.ok:
        raise RuntimeError(f"the Cowell flight failed: {flight.message}")
    p = flight.params[0]
    mu, radius = float(p[P_MU]), float(p[P_RADIUS])
    impact = [t for t, q in flight.events if q == "altitude"]
    lifetime = float(impact[0]) if impact else None
    el = P.osculating(flight.y[:, :6], mu)
    return _history("cowell", flight.t, el, radius, lifetime, flight.final_t, flight.steps), flight


def figures(histories) -> list:
    """The plots of the runs (:class:`workbench.plots.PlotSpec`): periapsis altitude (km),
    eccentricity and inclination (deg) against days."""
    from .plots import PlotSpec, Series

    day = 86400.0
    specs = [PlotSpec("lifetime-periapsis", "Periapsis altitude", "time [d]", "periapsis altitude [km]"),
             PlotSpec("lifetime-eccentricity", "Eccentricity", "time [d]", "e"),
             PlotSpec("lifetime-inclination", "Inclination", "time [d]", "inclination [deg]")]
    for h in histories:
        label = "averaged (mean)" if h.method == "averaged" else "Cowell (osculating)"
        style = "line" if h.method == "averaged" else "thin"
        x = h.t / day
        specs[0].series.append(Series(label, x, h.periapsis_altitude / 1e3, style))
        specs[1].series.append(Series(label, x, h.eccentricity, style))
        specs[2].series.append(Series(label, x, np.degrees(h.inclination), style))
    return specs
