"""Random-start success of ``costates: auto``: successes per 100 starts and time per converged
solution, on the 3-D rendezvous and NBODY's Examples 1-3.

For each problem, N normalized random starts (on the unit sphere of the costates in
canonical units, the primer's rate at departure within a factor of 3 of the orbit's:
``level1.start.draw: orbit-rate``; ``--draw sphere``: uniform on the sphere and without the
retry at the orbit's rate, the starts before the orbit-rate draw; the generator seeded, ``--seed``, 12 by default) are solved in
this process (one core, so the time per converged solution is comparable with single-core
figures: pykep 3.0.1 on a 3-D heliocentric fixed-time rendezvous, 62 % and 0.18 s per
converged solution, the issue's anchor) by the case's ``level1.start`` method with the default solver (trust-region):

* the 3-D rendezvous (``cases/rendezvous/earth_to_nea_3d.yaml``): the homotopy, and plain
  multi-start on the exact problem;
* Example 1's start problem and Example 3: the homotopy;
* Example 2 (no coast arcs): multi-start on its own problem, each start's psi0 and psi_dot0
  first for the flyby conditions alone, then the radius moved to 0.1 AU with the launch
  speed free; if that fails, the same in turn from the start's three sign reflections of
  the primer (-Lambda and -Lambda_r, -Lambda_r, -Lambda), from the start at the orbit's
  rate and its reflections, and then the start as drawn.

The homotopy tries up to four formulations per start, each after the one before fails (nu0
free, nu0 = 1, then both again with the thrust continuation from ``level1.start.thrust_start``
times stage 1's thrust); ``--thrust-start 1`` leaves the last two out (the figures before
they existed). If all four fail, the start's three sign reflections of the primer are tried
in turn, each through the same formulations, and then (for both methods, with the
orbit-rate draw) the start at the orbit's rate and its reflections.
A start is one direction: nothing is redrawn, and every trajectory of every try counts.

Printed per problem: starts converged (per 100), those that reached the best optimum found,
the distinct optima (criterion, switches, how many starts), wall time per converged
solution, trajectories per start, and for the homotopy the largest difference between the
final mass of the smoothed solution at the last epsilon and the exact-switch solution's.

Usage: python benchmarks/bench_starts.py [N] [--only NAME] [--seed S] [--draw orbit-rate|sphere]
[--thrust-start F] [--reference]
``--reference`` adds the issue's set-up for comparison (NBODY's hybrid from random costates
in pykep's bounds, NBODY's RK4 at EREF 1e-5 with its error test; slow: MAXNUM 200 each).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = {
    "rendezvous-homotopy": ("cases/rendezvous/earth_to_nea_3d.yaml", "both"),
    "rendezvous-multistart": ("cases/rendezvous/earth_to_nea_3d.yaml", "multistart"),
    "example1": ("cases/nbody/example1_jupiter_rendezvous_start_auto.yaml", "both"),
    "example2": ("cases/nbody/example2_solar_probe_auto.yaml", "multistart"),
    "example3": ("cases/nbody/example3_jupiter_capture_auto.yaml", "both"),
}


def measure(name: str, n: int, seed: int = 12, thrust_start: float | None = None, draw: str | None = None) -> None:
    from workbench.case import load_case
    from workbench.runners.multistart import run_auto

    path, method = PROBLEMS[name]
    case = load_case(ROOT / path)
    start = replace(case.level1.start, method=method, samples=n, seed=seed, workers=1)
    if thrust_start is not None:
        start = replace(start, thrust_start=thrust_start)
    if draw is not None:
        start = replace(start, draw=draw)
    case = replace(case, level1=replace(case.level1, start=start))
    warm = replace(case, level1=replace(case.level1, start=replace(case.level1.start, samples=1)))
    run_auto(warm)  # compile outside the timing
    t0 = time.perf_counter()
    result = run_auto(case)
    wall = time.perf_counter() - t0
    starts = result.start["starts"]
    ok = [s for s in starts if s["status"] == "converged"]
    optima = result.start["optima"]
    best = optima[0] if optima else None
    at_best = len(best["starts"]) if best else 0
    traj = np.mean([s["trajectories"] for s in starts])
    print(f"{name} ({method}, {n} starts, seed {seed}, thrust_start {start.thrust_start:g}, draw {start.draw}): {len(ok)} converged = {100 * len(ok) / n:.0f} per 100; "
          f"{at_best} at the best optimum; {wall / max(len(ok), 1):.3f} s per converged solution "
          f"({wall:.1f} s in all, {traj:.0f} trajectories per start)")
    for o in optima:
        print(f"    optimum {o['criterion']:.7g} ({result.start['criterion']}), final mass {o['final_mass']:.4f} kg, "
              f"{o['switches']} switches: {len(o['starts'])} starts")
    gaps = [abs(s["final_mass"] - s["homotopy"]["smoothed_final_mass"]) for s in ok
            if s.get("homotopy") and s["homotopy"]["smoothed_final_mass"] is not None]
    if gaps:
        eps = ok[0]["homotopy"]["epsilon"]
        print(f"    homotopy at epsilon = {eps:g} vs exact switches: final mass within {max(gaps):.2e} kg "
              f"(median {np.median(gaps):.2e} kg)")
    reasons: dict[str, int] = {}
    for s in starts:
        if s["status"] != "converged":
            key = s["message"].split(":")[0] if "MAXNUM" not in s["message"] else "MAXNUM"
            key = "stalled at a local minimum" if "stalled" in s["message"] else key
            reasons[key] = reasons.get(key, 0) + 1
    if reasons:
        print("    not converged: " + ", ".join(f"{k} ({v})" for k, v in sorted(reasons.items(), key=lambda x: -x[1])))
    split = [s["message"] for s in starts if "costates first" in s["message"]]
    if split:  # the two-step start without coast arcs: where the failed ones failed first
        moved = sum("targets moved" in m for m in split)
        folds = sum("step fell below" in m for m in split)
        print(f"    their two steps (as drawn and reflected): costates alone not converged ({len(split) - moved}), "
              f"targets moved not to the case's ({moved}; {folds} at a fold); then the start as drawn")


def reference(n: int, seed: int = 1) -> None:
    """The issue's set-up: NBODY's hybrid from random costates in pykep's bounds."""
    from workbench.case import loads_case
    from workbench.runners import run

    au, m = 1.49597873e11, 1000.0
    v = math.sqrt(1.3271244e20 / au)
    text = (ROOT / PROBLEMS["rendezvous-homotopy"][0]).read_text().replace(
        "    use: dp87\n    rtol: 1.0e-11\n    atol: 1.0e-11", "    use: nbody-rk4\n    eref: 1.0e-5\n    error_test: all")
    rng = np.random.default_rng(seed)
    ok, t0 = 0, time.perf_counter()
    for _ in range(n):
        lv = [float(x) for x in rng.uniform(-1, 1, 3) * m / v]
        lr = [float(x) for x in rng.uniform(-1, 1, 3) * m / au]
        lm = float(rng.uniform(0, 1))
        t = text.replace("costates: auto", f"costates:\n  lambda_v: {lv}\n  lambda_r: {lr}\n  lambda_m: {lm}")
        t = t.replace("  tolerance: 1.0e-9", "  tolerance: 1.0e-6\n  maxnum: 200\n  solver: {use: nbody-hybrid}")
        ok += run(loads_case(t)).status == "converged"
    wall = time.perf_counter() - t0
    print(f"reference (nbody-hybrid from pykep's bounds, {n} starts): {ok} converged = {100 * ok / n:.0f} per 100; "
          f"{wall / max(ok, 1):.2f} s per converged solution")


def main(argv) -> None:
    n = int(argv[0]) if argv and argv[0].isdigit() else 100
    names = [argv[argv.index("--only") + 1]] if "--only" in argv else list(PROBLEMS)
    thrust = float(argv[argv.index("--thrust-start") + 1]) if "--thrust-start" in argv else None
    draw = argv[argv.index("--draw") + 1] if "--draw" in argv else None
    seed = int(argv[argv.index("--seed") + 1]) if "--seed" in argv else 12
    for name in names:
        measure(name, n, seed=seed, thrust_start=thrust, draw=draw)
    if "--reference" in argv:
        reference(min(n, 30))


if __name__ == "__main__":
    main(sys.argv[1:])
