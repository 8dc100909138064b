"""MAESTRO's analytic Sun and Moon (``maestro-sun-moon``) against the JPL DE kernel
(``jpl-de``) as the ephemeris of cases/maestro/lunar_orbit_tables.yaml (a lunar orbit with
the L1 field, the Earth and the Sun), 30 days by default, and the cost of the print table.

Prints, measured in this run (each flight run once first to compile): wall time and
right-hand-side evaluations of the flight on each ephemeris, the ratio of the analytic
one's time to the DE one's, the end states' difference, and the time of a print-table of
the flight every hour in the lunar true equator (Hermite interpolation and the frame
rotations) against the flight's.

Usage: python benchmarks/bench_sun_moon.py [DAYS]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "maestro" / "lunar_orbit_tables.yaml"


def main(days: float = 30.0) -> None:
    from workbench import print_table as P
    from workbench.case import loads_case
    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry

    text = CASE.read_text().replace("    - duration: 2 d", f"    - duration: {days} d")
    text = text[:text.index("output:")]  # the flights alone: no files written
    results = {}
    for name in ("jpl-de", "maestro-sun-moon"):
        case = loads_case(text.replace("use: maestro-sun-moon, moon: perturbed,", f"use: {name},"), str(CASE))
        model = FlightModel(case, default_registry())
        model.fly(dict(case.inputs))  # compile
        t0 = time.perf_counter()
        fl = model.fly(dict(case.inputs))
        results[name] = (time.perf_counter() - t0, fl)
        print(f"{name:18s} {results[name][0]:7.3f} s  {fl.rhs_evaluations:8d} rhs evaluations  "
              f"{1e9 * results[name][0] / fl.rhs_evaluations:8.0f} ns per evaluation")
    (t_de, de), (t_sm, sm) = results["jpl-de"], results["maestro-sun-moon"]
    print(f"ratio maestro-sun-moon / jpl-de: {t_sm / t_de:.2f}")
    print(f"end states differ by {np.linalg.norm(de.y[-1, :3] - sm.y[-1, :3]):.3g} m")
    times = P.print_times(0.0, float(sm.t[-1]), [(3600.0, float("inf"))])
    P.rows(sm, times[:3], "moon-true-equator")  # compile
    t0 = time.perf_counter()
    P.rows(sm, times, "moon-true-equator")
    t_table = time.perf_counter() - t0
    print(f"print table, {len(times)} rows in the lunar true equator: {t_table:.3f} s "
          f"({t_table / t_sm:.2f} of the flight)")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 30.0)
