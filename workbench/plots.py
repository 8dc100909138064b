"""The plots of a result as data, drawn by the TUI's terminal widget, by its matplotlib
export and by ``workbench plot`` alike, so all three show the same curves.

A result's plotted trajectories are kept as plain series (:class:`Track`), which the
results JSON carries (``plots``), so a batch run's figures can be drawn later from its
JSON alone. Headless (no Textual, no matplotlib). Values are in the units an analyst
reads: AU for the plane, days for time, kg for mass; kappa is dimensionless (eq. (47)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .constants import AU

DAY = 86400.0


@dataclass
class Series:
    label: str
    x: np.ndarray
    y: np.ndarray
    style: str = "line"  # line | step | dashed | dotted | thin (a sweep's other points) | marker | marker-line
    right: bool = False  # on a second y axis (thrust on/off beside kappa)


@dataclass
class PlotSpec:
    name: str  # file stem of the export
    title: str
    xlabel: str
    ylabel: str
    series: list[Series] = field(default_factory=list)
    equal: bool = False  # equal axes (the plane)
    ylabel_right: str = ""
    contour: tuple | None = None  # (x, y, z, label) of scattered points: a filled contour map


def radius_of(targets) -> float | None:
    """The end-condition radius (m) of level-1 targets {quantity: SI value}: a matched
    ``r``, or |(x, y)| of matched x and y."""
    if not targets:
        return None
    if "r" in targets:
        return abs(targets["r"])
    if "x" in targets and "y" in targets:
        return math.hypot(targets["x"], targets["y"])
    return None


def target_radius(case) -> float | None:
    """The end-condition radius (m) the case file asks for."""
    if case is None or case.level1 is None:
        return None
    return radius_of({m.quantity: m.target for m in case.level1.match})


SHOW = ("final", "all")  # a sweep's plots: the final trajectory, or every solved point's
_TRACKED = ("x", "y", "kappa", "engine", "mass")
MAX_POINTS = 1500  # per track in the JSON: the plotted curves, not the integration record


@dataclass
class Track:
    """One plotted trajectory: its label, line style and level-1 targets (SI), and its
    time (s) and tracked quantities (SI) as arrays."""

    label: str
    style: str
    targets: dict
    t: np.ndarray
    values: dict

    @classmethod
    def of(cls, label, flight, style, targets) -> "Track":
        return cls(label, style, dict(targets or {}), np.asarray(flight.t, float),
                   {q: np.asarray(flight.series(q), float) for q in _TRACKED})

    def to_json(self) -> dict:
        step = max(1, math.ceil(len(self.t) / MAX_POINTS))
        keep = np.r_[np.arange(0, len(self.t), step), len(self.t) - 1] if len(self.t) else np.arange(0)
        keep = np.unique(keep)
        return {"label": self.label, "style": self.style, "targets": self.targets,
                "t": self.t[keep].tolist(), **{q: v[keep].tolist() for q, v in self.values.items()}}

    @classmethod
    def from_json(cls, d) -> "Track":
        return cls(d["label"], d["style"], dict(d.get("targets") or {}), np.asarray(d["t"], float),
                   {q: np.asarray(d[q], float) for q in _TRACKED})


def tracks(case, result, show="final") -> list[Track]:
    """The shown trajectories, each with the level-1 targets it was solved for (a sweep
    moves them: Example 1's target.r runs from 4.71 to 5.20 AU): the final (converged or
    best), with ``show="all"`` every other solved point of a sweep, grid or level 2, and
    the first. ``case`` may be None (the result's own targets then stand for the case's)."""
    out = []
    final, first = result.final_flight, result.first_flight
    case_targets = ({m.quantity: m.target for m in case.level1.match} if case is not None and case.level1
                    else dict(result.targets))
    points = [p for p in getattr(result, "points", ()) or () if p.flight is not None and p.converged]
    final_targets = result.targets or (points[-1].targets if points else {}) or case_targets
    if final is not None:
        label = ("converged" if result.converged and result.mode != "trajectory" else
                 "trajectory" if result.mode == "trajectory" else "best")
        out.append(Track.of(label, final, "line", final_targets))
    if show == "all":
        out += [Track.of(f"point {p.index}", p.flight, "thin", p.targets) for p in points if p.flight is not final]
    if first is not None and first is not final:
        out.append(Track.of("first", first, "dashed", points[0].targets if points else case_targets))
    return out


def specs(case, result, show: str = "final") -> list[PlotSpec]:
    """Trajectory in the plane with each shown trajectory's own target radius, kappa with
    thrust on/off, and mass against time (``show``: see :func:`tracks`); with the
    criterion against the swept quantities of a sweep, grid or level 2."""
    if result is None:
        return specs_of([], case_radius=target_radius(case))
    own = getattr(result, "plot_specs", None)  # a mode's own figures (Monte Carlo histograms)
    return specs_of(tracks(case, result, show), points_json(result)) + (own() if callable(own) else [])


def specs_of(shown: list[Track], points: dict | None = None, case_radius: float | None = None) -> list[PlotSpec]:
    """The plots of tracks (and of the points table, :func:`points_json`)."""
    plane = PlotSpec("trajectory", "Trajectory (x-y plane)", "x [AU]", "y [AU]", equal=True)
    kap = PlotSpec("kappa", "Switching function and thrust", "time [d]", "kappa",
                   ylabel_right="thrust on/off")
    mass = PlotSpec("mass", "Mass", "time [d]", "mass [kg]")
    for tr in shown:
        t = tr.t / DAY
        plane.series.append(Series(tr.label, tr.values["x"] / AU, tr.values["y"] / AU, tr.style))
        kap.series.append(Series(f"kappa ({tr.label})", t, tr.values["kappa"], tr.style))
        mass.series.append(Series(tr.label, t, tr.values["mass"], tr.style))
    if shown:
        tr = shown[0]
        kap.series.append(Series(f"thrust ({tr.label})", tr.t / DAY, tr.values["engine"], "step", right=True))
        r0 = math.hypot(tr.values["x"][0], tr.values["y"][0]) / AU
        plane.series.append(Series("departure orbit", *_circle(r0), "dotted"))
    drawn = []
    for tr in shown:
        rt = radius_of(tr.targets)
        if rt and all(abs(rt - d) > 1e-9 * rt for d in drawn):
            drawn.append(rt)
            name = "target radius" if tr.label in ("converged", "best", "trajectory") else f"target ({tr.label})"
            plane.series.append(Series(f"{name} {rt / AU:.3f} AU", *_circle(rt / AU), "dotted"))
    if not shown and case_radius:
        plane.series.append(Series(f"target radius {case_radius / AU:.3f} AU", *_circle(case_radius / AU),
                                   "dotted"))
    return [plane, kap, mass] + criterion_specs(points)


def points_json(result) -> dict | None:
    """The solved points as {criterion, unit, quantities: [(name, unit)], scheme, rows:
    [[value per quantity..., criterion]]} in display units; None without points."""
    from . import quantities as Q
    from .units import from_si

    pts = [p for p in getattr(result, "points", ()) or () if p.converged]
    if not pts:
        return None
    names = list(dict.fromkeys(k for p in pts for k in p.parameters))

    def disp(name, v):
        try:
            return float(from_si(v, Q.get(name).unit))
        except KeyError:
            return float(v)

    def unit(name):
        try:
            return Q.get(name).unit
        except KeyError:
            return ""

    crit = pts[0].criterion
    rows = [[disp(k, p.parameters[k]) if k in p.parameters else math.nan for k in names] + [disp(crit, p.value)]
            for p in pts]
    return {"criterion": crit, "unit": unit(crit), "quantities": [[k, unit(k)] for k in names],
            "scheme": (getattr(result, "sweep", None) or {}).get("scheme", result.mode), "rows": rows}


def criterion_specs(points: dict | None) -> list[PlotSpec]:
    """The criterion against each swept quantity (at most three), and for a two-dimensional
    grid a contour map of it over the two axes (``contour``: x, y, z on the grid)."""
    if not points or not points["rows"]:
        return []
    rows = np.asarray(points["rows"], float)
    crit = points["criterion"] + (f" [{points['unit']}]" if points["unit"] not in ("", "1") else "")
    out = []
    quantities = points["quantities"]
    if points["scheme"] == "grid" and len(quantities) == 2:
        (qx, ux), (qy, uy) = quantities
        spec = PlotSpec("criterion-map", f"{points['criterion']} over the grid", f"{qx} [{ux}]", f"{qy} [{uy}]")
        spec.contour = (rows[:, 0], rows[:, 1], rows[:, 2], crit)
        spec.series.append(Series("points", rows[:, 0], rows[:, 1], "marker"))
        out.append(spec)
    for i, (q, u) in enumerate(quantities[:3]):
        order = np.argsort(rows[:, i], kind="stable")
        spec = PlotSpec(f"criterion-{i + 1}", f"{points['criterion']} against {q}", f"{q} [{u}]", crit)
        spec.series.append(Series(points["criterion"], rows[order, i], rows[order, -1], "marker-line"))
        out.append(spec)
    return out


def to_json(case, result) -> dict:
    """What ``workbench plot`` needs of a result, for its JSON: the tracks of both views
    (the final trajectory first) and the points table."""
    every = tracks(case, result, "all")
    return {"tracks": [t.to_json() for t in every], "points": points_json(result)}


def specs_from_json(data: dict, show: str = "final") -> list[PlotSpec]:
    """The plots of a results JSON's ``plots`` entry (:func:`to_json`)."""
    shown = [Track.from_json(d) for d in data.get("tracks", [])]
    if show != "all":
        shown = [t for t in shown if t.style != "thin"]
    return specs_of(shown, data.get("points"))


def _circle(radius, n=181):
    a = np.linspace(0.0, 2.0 * math.pi, n)
    return radius * np.cos(a), radius * np.sin(a)
