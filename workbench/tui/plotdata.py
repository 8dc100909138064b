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
    style: str = "line"  # line | step | dashed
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


def target_radius(case) -> float | None:
    """The end-condition radius (m): a matched ``r``, or |(x, y)| of matched x and y."""
    if case is None or case.level1 is None:
        return None
    t = {m.quantity: m.target for m in case.level1.match}
    if "r" in t:
        return abs(t["r"])
    if "x" in t and "y" in t:
        return math.hypot(t["x"], t["y"])
    return None


def _flights(result):
    """(label, flight, style) of the final and, when different, the first trajectory."""
    out = []
    final, first = result.final_flight, result.first_flight
    if final is not None:
        out.append(("converged" if result.converged and result.mode != "trajectory" else
                    "trajectory" if result.mode == "trajectory" else "best", final, "line"))
    if first is not None and first is not final:
        out.append(("first", first, "dashed"))
    return out


def specs(case, result) -> list[PlotSpec]:
    """Trajectory in the plane, kappa with thrust on/off, and mass against time."""
    flights = _flights(result) if result is not None else []
    plane = PlotSpec("trajectory", "Trajectory (x-y plane)", "x [AU]", "y [AU]", equal=True)
    kap = PlotSpec("kappa", "Switching function and thrust", "time [d]", "kappa",
                   ylabel_right="thrust on/off")
    mass = PlotSpec("mass", "Mass", "time [d]", "mass [kg]")
    for label, fl, style in flights:
        t = np.asarray(fl.t) / DAY
        x, y = fl.series("x") / AU, fl.series("y") / AU
        plane.series.append(Series(label, x, y, style))
        kap.series.append(Series(f"kappa ({label})", t, fl.series("kappa"), style))
        mass.series.append(Series(label, t, fl.series("mass"), style))
    if flights:
        label, fl, _ = flights[0]
        kap.series.append(Series(f"thrust ({label})", np.asarray(fl.t) / DAY, fl.series("engine"), "step",
                                 right=True))
        r0 = math.hypot(fl.value_at(0, "x"), fl.value_at(0, "y")) / AU
        plane.series.append(Series("departure orbit", *_circle(r0), "dotted"))
    rt = target_radius(case)
    if rt:
        plane.series.append(Series("target radius", *_circle(rt / AU), "dotted"))
    return [plane, kap, mass]


def _circle(radius, n=181):
    a = np.linspace(0.0, 2.0 * math.pi, n)
    return radius * np.cos(a), radius * np.sin(a)
