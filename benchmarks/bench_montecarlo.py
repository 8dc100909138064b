"""1000 Monte Carlo samples of the lunar mission case (MAESTRO mode 4), with 1 and 2 workers.

cases/maestro/rae_b_montecarlo.yaml (the RAE-B-like translunar coast in the Earth's point
mass and the DE421 Moon; KMONTE 3: each sample re-targeted at 12 h and again at 36 h, then
the retro and the trim), ``samples`` = N (default 1000), run in this process
(``workers: 1``) and on the local process pool of 2 workers, in this one run. Both must
give the same statistics (checked: the same seed gives the same samples whatever runs
them). Printed: the wall time of each, the samples per second, the CPU time per sample
(this process and the pool's reaped workers) and the wall-time ratio; the statistics of
the correction fuel, the probability of staying within the fuel, and BELL's expected
second midcourse against the samples' rms.

Measured on this project's 2-core machine, shared with other jobs (the load average is
printed: the wall times are those of a machine 4 to 9 times oversubscribed), N = 1000,
11 898 flights:

    load   workers   wall s   samples/s   CPU ms/sample
    8.9       1       29.26      34.2          8.96
              2       31.96      31.3          9.62      ratio wall(1)/wall(2) 0.915
    5.1       1       18.56      53.9                    ratio 0.707

On that machine a second worker finds no free core, so the ratio says little; the CPU
time per sample does: a sample costs 9.0 ms of CPU (12 flights of the DE421 coast), and
the pool adds 0.66 ms per sample (7 %: pickling the chunks of 10 samples and their
records), so on two free cores the ratio would be about 2 x 8.96 / 9.62 = 1.86
(inferred, not measured here). Both runs give the same samples. The statistics: the
correction fuel 22.476 +- 0.551 kg (P95 23.404 kg), P(within 23 kg) = 0.833
[0.809, 0.855]; the second midcourse by BELL 1.0645 m/s, the samples' rms 1.0523 m/s (-1.1 %).

Usage: python benchmarks/bench_montecarlo.py [N]
"""

from __future__ import annotations

import os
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
    c0, k0 = time.process_time(), os.times()
    t0 = time.perf_counter()
    res = run(case)
    wall = time.perf_counter() - t0
    k1 = os.times()  # the pool's workers are reaped when it shuts down: their CPU time is the children's
    cpu = time.process_time() - c0 + (k1.children_user - k0.children_user) + (k1.children_system - k0.children_system)
    return wall, cpu, res


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    timed(4, 1)  # load the kernels, the ephemeris and the caches once, outside the timings
    rows = []
    for workers in (1, 2):
        wall, cpu, res = timed(n, workers)
        assert res.status == "completed", res.message
        rows.append((workers, wall, cpu, res))
    (_, w1, _, r1), (_, w2, _, r2) = rows
    same = all(a.get(k) == b.get(k) for a, b in zip(r1.samples, r2.samples) for k in ("dv1", "dv2", "correction_fuel"))
    print(f"{n} samples of {CASE.name} (kmonte {r1.block['kmonte']}), {r1.trajectories} flights; "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(f"  {'workers':>7} {'wall s':>9} {'samples/s':>10} {'CPU ms/sample':>14}")
    for workers, wall, cpu, _ in rows:
        print(f"  {workers:>7} {wall:>9.2f} {n / wall:>10.1f} {1e3 * cpu / n:>14.2f}")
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
