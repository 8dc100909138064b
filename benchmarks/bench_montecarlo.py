"""1000 Monte Carlo samples of the lunar mission case (MAESTRO mode 4), with 1 and 2 workers.

cases/maestro/rae_b_montecarlo.yaml (the RAE-B-like translunar coast in the Earth's point
mass and the DE421 Moon; KMONTE 3: each sample re-targeted at 12 h and again at 36 h, then
the retro and the trim), ``samples`` = N (default 1000), run in this process
(``workers: 1``) and on the local process pool of 2 workers, in this one run. Both must
give the same statistics (checked: the same seed gives the same samples whatever runs
them). Printed: the wall time of each, the samples per second and the ratio, and the
statistics of the correction fuel, the probability of staying within the fuel, and
BELL's expected second midcourse against the samples' rms.

Measured on this project's 2-core machine (shared with other jobs), N = 1000:

    see the figures printed by a run (the machine's load changes the ratio)

Usage: python benchmarks/bench_montecarlo.py [N]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "maestro" / "rae_b_montecarlo.yaml"


def case_text(n: int, workers: int) -> str:
    head, section = CASE.read_text().split("\nmontecarlo:\n")
    keys = [ln for ln in section.splitlines() if ln.strip() and not ln.strip().startswith(("samples:", "workers:"))]
    return head + "\nmontecarlo:\n" + "\n".join(keys + [f"  samples: {n}", f"  workers: {workers}"]) + "\n"


def timed(n: int, workers: int):
    from workbench.case import loads_case
    from workbench.runners import run

    case = loads_case(case_text(n, workers), str(CASE))
    t0 = time.perf_counter()
    res = run(case)
    return time.perf_counter() - t0, res


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    timed(4, 1)  # load the kernels, the ephemeris and the caches once, outside the timings
    rows = []
    for workers in (1, 2):
        wall, res = timed(n, workers)
        assert res.status == "completed", res.message
        rows.append((workers, wall, res))
    (_, w1, r1), (_, w2, r2) = rows
    same = all(a.get(k) == b.get(k) for a, b in zip(r1.samples, r2.samples) for k in ("dv1", "dv2", "correction_fuel"))
    print(f"{n} samples of {CASE.name} (kmonte {r1.block['kmonte']}), {r1.trajectories} flights")
    print(f"  {'workers':>7} {'wall s':>9} {'samples/s':>10}")
    for workers, wall, _ in rows:
        print(f"  {workers:>7} {wall:>9.2f} {n / wall:>10.1f}")
    print(f"  ratio wall(1) / wall(2) = {w1 / w2:.3f}   same samples: {same}")
    b = r1.block
    cf = b["items"]["correction_fuel"]
    p = b["probabilities"]["within_fuel"]
    print(f"  correction fuel {cf['mean']:.3f} +- {cf['std']:.3f} kg, P95 {cf['percentiles']['95']:.3f} kg; "
          f"P(within {b['fuel_available']:g} kg) = {p['p']:.4f} [{p['interval'][0]:.4f}, {p['interval'][1]:.4f}]")
    bell = b["bell"]
    print(f"  second midcourse: BELL {bell['expected_second_dv']:.4f} m/s, samples' rms {b['items']['dv2']['rms']:.4f} m/s")


if __name__ == "__main__":
    main()
