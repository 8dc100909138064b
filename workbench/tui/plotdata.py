"""The plots of a result as data, drawn by the terminal widget and by the matplotlib
export alike, so the two always show the same curves.

Headless (no Textual, no matplotlib). Values are in the units an analyst reads: AU for
the plane, days for time, kg for mass; kappa is dimensionless (eq. (47)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..constants import AU

DAY = 86400.0


@dataclass
class Series:
    label: str
    x: np.ndarray
    y: np.ndarray
    style: str = "line"  # line | step | dashed | dotted | thin (a sweep's other points)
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


def _flights(case, result, show="final"):
    """(label, flight, style, targets) of the shown trajectories, each with the level-1
    targets it was solved for (a sweep moves them: Example 1's target.r runs from 4.71
    to 5.20 AU). ``show="all"``: every solved point of a sweep, grid or level 2 as well."""
    out = []
    final, first = result.final_flight, result.first_flight
    case_targets = {m.quantity: m.target for m in case.level1.match} if case is not None and case.level1 else {}
    points = [p for p in getattr(result, "points", ()) or () if p.flight is not None and p.converged]
    final_targets = result.targets or (points[-1].targets if points else {}) or case_targets
    if final is not None:
        out.append(("converged" if result.converged and result.mode != "trajectory" else
                    "trajectory" if result.mode == "trajectory" else "best", final, "line", final_targets))
    if show == "all":
        for p in points:
            if p.flight is not final:
                out.append((f"point {p.index}", p.flight, "thin", p.targets))
    first_targets = points[0].targets if points else case_targets
    if first is not None and first is not final:
        out.append(("first", first, "dashed", first_targets))
    return out


def specs(case, result, show: str = "final") -> list[PlotSpec]:
    """Trajectory in the plane with each shown trajectory's own target radius, kappa with
    thrust on/off, and mass against time (``show``: see :func:`_flights`)."""
    flights = _flights(case, result, show) if result is not None else []
    plane = PlotSpec("trajectory", "Trajectory (x-y plane)", "x [AU]", "y [AU]", equal=True)
    kap = PlotSpec("kappa", "Switching function and thrust", "time [d]", "kappa",
                   ylabel_right="thrust on/off")
    mass = PlotSpec("mass", "Mass", "time [d]", "mass [kg]")
    for label, fl, style, _ in flights:
        t = np.asarray(fl.t) / DAY
        x, y = fl.series("x") / AU, fl.series("y") / AU
        plane.series.append(Series(label, x, y, style))
        kap.series.append(Series(f"kappa ({label})", t, fl.series("kappa"), style))
        mass.series.append(Series(label, t, fl.series("mass"), style))
    if flights:
        label, fl, _, _ = flights[0]
        kap.series.append(Series(f"thrust ({label})", np.asarray(fl.t) / DAY, fl.series("engine"), "step",
                                 right=True))
        r0 = math.hypot(fl.value_at(0, "x"), fl.value_at(0, "y")) / AU
        plane.series.append(Series("departure orbit", *_circle(r0), "dotted"))
    drawn = []
    for label, _, _, targets in flights:
        rt = radius_of(targets)
        if rt and all(abs(rt - d) > 1e-9 * rt for d in drawn):
            drawn.append(rt)
            name = "target radius" if label in ("converged", "best", "trajectory") else f"target ({label})"
            plane.series.append(Series(f"{name} {rt / AU:.3f} AU", *_circle(rt / AU), "dotted"))
    if not flights and target_radius(case):
        rt = target_radius(case)
        plane.series.append(Series(f"target radius {rt / AU:.3f} AU", *_circle(rt / AU), "dotted"))
    return [plane, kap, mass]


def _circle(radius, n=181):
    a = np.linspace(0.0, 2.0 * math.pi, n)
    return radius * np.cos(a), radius * np.sin(a)
