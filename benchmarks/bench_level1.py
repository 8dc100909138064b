"""Speed of NBODY Example 1's start problem (level 1, integrated partials).

Prints, measured in this run: the JIT warm-up (compile into an empty cache, in a
subprocess, and load from the disk cache), the warm level-1 solve, trajectories and
right-hand-side evaluations, the time per state-and-costate trajectory with and without
the four sensitivity columns, and the same trajectory with the compiled RK8(7) at rtol
1e-10 as a ratio. Usage: python benchmarks/bench_level1.py [repeats]
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"


def best_of(fn, n):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), sorted(times)[len(times) // 2]


def cold_start_seconds(cache_dir: str | None) -> float:
    """Wall time of one solve in a fresh interpreter (compile when cache_dir is empty: the
    numba cache and the generated dynamics modules both start there)."""
    env = dict(os.environ)
    if cache_dir:
        env["NUMBA_CACHE_DIR"] = cache_dir
        env["WORKBENCH_CACHE_DIR"] = os.path.join(cache_dir, "dynamics")
    code = ("import time; t0 = time.perf_counter();"
            "from workbench.case import load_case; from workbench.runners import run;"
            f"run(load_case({str(CASE)!r})); print(time.perf_counter() - t0)")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip())


def main(repeats: int = 50) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        compile_s = cold_start_seconds(tmp)
    cached_s = cold_start_seconds(None)

    from workbench.case import load_case
    from workbench.case.model import PluginUse
    from workbench.engine.flight import FlightModel
    from workbench.runners import run

    case = load_case(CASE)
    result = run(case)  # warm
    solve_best, solve_med = best_of(lambda: run(case), repeats)
    model = FlightModel(case)
    inputs = dict(case.inputs)
    names = list(case.level1.vary)
    traj_best, traj_med = best_of(lambda: model.fly(inputs), repeats * 4)
    sens_best, sens_med = best_of(lambda: model.fly(inputs, names), repeats * 4)
    f = model.fly(inputs)
    fs = model.fly(inputs, names)
    ref_case = replace(case, integrator=PluginUse("dp87", MappingProxyType({"rtol": 1e-10, "atol": 1e-10})))
    ref_model = FlightModel(ref_case)
    ref_model.fly(inputs)
    ref_best, _ = best_of(lambda: ref_model.fly(inputs), repeats)

    print("NBODY Example 1 start problem (level 1, NOPT = 2, integrated partials)")
    print(f"  JIT warm-up: compile into an empty cache {compile_s:.1f} s; load from disk cache {cached_s:.2f} s "
          "(whole first solve in a new process)")
    print(f"  level-1 solve, warm: best {solve_best * 1e3:.2f} ms, median {solve_med * 1e3:.2f} ms "
          f"({result.runs} runs, {result.trajectories} trajectories, {result.rhs_evaluations} rhs evaluations)")
    print(f"  state-and-costate trajectory: best {traj_best * 1e3:.3f} ms, median {traj_med * 1e3:.3f} ms "
          f"({f.steps} steps + {f.cutbacks} cutbacks, {f.rhs_evaluations} rhs evaluations, "
          f"{traj_best / f.rhs_evaluations * 1e9:.0f} ns per evaluation)")
    print(f"  with 4 sensitivity columns: best {sens_best * 1e3:.3f} ms, median {sens_med * 1e3:.3f} ms "
          f"({fs.steps} steps, {fs.rhs_evaluations} rhs evaluations)")
    print(f"  RK8(7) (dp87, rtol 1e-10) on the same trajectory: {ref_best * 1e3:.3f} ms, "
          f"{ref_best / traj_best:.1f} times NBODY's RK4 at EREF {case.integrator.options.get('eref', 1e-4):g}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 50)
