"""Speed of sweeps and grids.

Prints, measured in this run:

* NBODY Example 1's full multidimensional sweep (eq. (135), 8 points), warm: wall time,
  runs, trajectories, time per trajectory;
* a 4 x 4 grid (Isp x target travel angle, 16 points) of Example 1's start problem with 1
  worker and with 2 workers and the speed-up, twice: with the compiled NBODY RK4 (about
  1 ms a trajectory, so the process pool's start-up and messages weigh) and with the
  compiled DOP853 at a tight tolerance (a few ms a trajectory; once the integrators were
  compiled there is no cheap stand-in left for an expensive model, and the pool pays only
  where a point costs much more than its messages).

Runs alternate between 1 and 2 workers and each figure is the median, so both see the
same machine load. Usage: python benchmarks/bench_sweeps.py [repeats]
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

ROOT = Path(__file__).resolve().parents[1]
SWEEP = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous.yaml"
START = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
ISP_SWEEP = ROOT / "cases" / "nbody" / "example2_solar_probe_isp_sweep.yaml"
GRID = """
sweep:
  scheme: grid
  grid:
    stage[1].isp: [4500 s, 5000 s, 5500 s, 6000 s]
    target.theta: [136 deg, 137 deg, 138 deg, 139 deg]
"""


def median(values):
    v = sorted(values)
    return v[len(v) // 2]


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def grid_speedup(case, repeats):
    """Median wall times with 1 and 2 workers (alternating) and the result of each."""
    cases = {n: replace(case, sweep=replace(case.sweep, workers=n)) for n in (1, 2)}
    from workbench.runners import run

    times = {1: [], 2: []}
    results = {}
    for _ in range(repeats):
        for n in (1, 2):
            dt, results[n] = timed(lambda: run(cases[n]))
            times[n].append(dt)
    same = [p.to_json() for p in results[1].points] == [p.to_json() for p in results[2].points]
    return median(times[1]), median(times[2]), results[1], same


def main(repeats: int = 5) -> None:
    from workbench.case import load_case, loads_case
    from workbench.case.model import PluginUse
    from workbench.runners import run

    sweep = load_case(SWEEP)
    run(sweep)  # warm: kernels loaded, first-call costs paid
    walls = []
    for _ in range(repeats * 4):
        dt, res = timed(lambda: run(sweep))
        walls.append(dt)
    wall = median(walls)
    h = res.headline()
    print("NBODY Example 1 full sweep (multidimensional, eq. (135)), warm")
    print(f"  wall: median {wall * 1e3:.1f} ms, best {min(walls) * 1e3:.1f} ms over {len(walls)} runs")
    print(f"  {len(res.points)} points, {res.runs} runs (NBODY: 25), {res.trajectories} trajectories, "
          f"{res.rhs_evaluations} rhs evaluations")
    print(f"  time per trajectory: {wall / res.trajectories * 1e3:.3f} ms (bookkeeping included)")
    print(f"  payload ratio {h['payload_ratio']:.7f} (printed 0.5226778), final mass {h['final_mass']:.3f} kg")

    isp_sweep = load_case(ISP_SWEEP)
    run(isp_sweep)
    walls = []
    for _ in range(repeats * 2):
        dt, res = timed(lambda: run(isp_sweep))
        walls.append(dt)
    wall = median(walls)
    print("NBODY Example 2 automatic sweep on Isp, 2600 to 4000 s, warm")
    print(f"  wall: median {wall * 1e3:.1f} ms, best {min(walls) * 1e3:.1f} ms over {len(walls)} runs")
    print(f"  {len(res.points)} points, {res.runs} runs, {res.trajectories} trajectories, "
          f"{res.rhs_evaluations} rhs evaluations")
    print(f"  time per trajectory: {wall / res.trajectories * 1e3:.3f} ms (bookkeeping included)")

    text = START.read_text().split("\noutput:")[0] + GRID
    grid = loads_case(text, "grid.yaml")
    ref = replace(grid, integrator=PluginUse("dop853", MappingProxyType({"rtol": 1e-13, "atol": 1e-13})))
    run(replace(grid, sweep=replace(grid.sweep, workers=1)))
    for title, case in (("NBODY RK4 (compiled)", grid), ("DOP853 (compiled, tight tolerance)", ref)):
        t1, t2, r, same = grid_speedup(case, repeats if case is grid else max(2, repeats // 2))
        print(f"Grid 4 x 4 (stage[1].isp x target.theta), {title}: {len(r.points)} points, "
              f"{r.trajectories} trajectories")
        print(f"  1 worker {t1:.3f} s, 2 workers {t2:.3f} s: speed-up {t1 / t2:.2f} "
              f"({t1 / r.trajectories * 1e3:.2f} ms per trajectory with 1 worker); "
              f"identical results: {same}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
