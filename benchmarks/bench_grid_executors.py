"""The overhead of the study executors on one grid.

NBODY Example 1's start problem (the sweep's known solution, l. 1626-1748) over a grid of
Isp x the target travel angle (default 21 x 26 = 546 points: Isp 4000 to 6000 s by 100 s,
theta 130 to 142.5 deg by 0.5 deg), solved three ways in this one run:

* serially, in this process (``workers: 1``);
* on the local process pool (2 workers, the default executor);
* on a local Dask cluster (2 worker processes, one thread each) through
  ``sweep.executor: <its scheduler address>``.

For each: the wall time of a first grid (the workers build their flight models and load
the compiled dynamics from the disk cache) and of a second one, the wall time per point,
and the overhead per point, ``(workers x wall - serial wall) / points``: the worker-seconds
each point costs beyond its own solving (messages, pickling the case and the point's start,
scheduling, idle workers while the tree of warm starts is narrow), assuming the solving
itself parallelizes perfectly. The points must be the same on all three (checked).

Measured on this project's 2-core machine (shared), 21 x 26 points, all 546 converged and
the same on the three:

    executor                        first s  second s  ms/point  overhead ms/point  speed-up
    serial (this process)              0.58      0.61      1.11               0.00      1.00
    process pool, 2 workers            1.15      1.18      2.15               3.20      0.51
    Dask LocalCluster, 2 workers       4.34      4.14      7.58              14.04      0.15

A point of this problem costs about 1.1 ms (3 to 6 trajectories of 0.1 to 0.2 ms), less
than a round trip to a worker process (the pool's pipes: about 3 ms of worker time per
point; Dask's scheduler: about 14 ms), so here the serial run wins: executors pay where a
point costs much more than its messages (level 2 at each point, tight tolerances, n-body
models), and a cluster where it has many more cores than this machine. The pool before its
points became executor-agnostic (an initializer-built worker) took 1.06 s for the same grid.

Usage: python benchmarks/bench_grid_executors.py [N_ISP N_THETA]
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
START = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"


def grid_case(n_isp: int, n_theta: int):
    from workbench.case import loads_case

    isp = np.linspace(4000.0, 6000.0, n_isp)
    theta = np.linspace(130.0, 142.5, n_theta)
    text = START.read_text().split("\noutput:")[0] + (
        "\nsweep:\n  scheme: grid\n  grid:\n"
        f"    stage[1].isp: [{', '.join(f'{v:g} s' for v in isp)}]\n"
        f"    target.theta: [{', '.join(f'{v:g} deg' for v in theta)}]\n")
    return loads_case(text, "grid.yaml")


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main(n_isp: int = 21, n_theta: int = 26) -> None:
    from distributed import LocalCluster

    from workbench.runners import run

    case = grid_case(n_isp, n_theta)
    n = n_isp * n_theta
    print(f"Example 1's start problem over {n_isp} x {n_theta} = {n} points (Isp x theta), "
          f"{os.cpu_count()} CPUs")
    run(replace(case, sweep=replace(case.sweep, values=(case.sweep.values[0][:2], case.sweep.values[1][:2]),
                                    workers=1)))  # compile and load the caches once
    rows, points = [], {}
    serial = replace(case, sweep=replace(case.sweep, workers=1))
    pool = replace(case, sweep=replace(case.sweep, workers=2))
    t_cluster, cluster = timed(lambda: LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                                    dashboard_address=None))
    try:
        dask = replace(case, sweep=replace(case.sweep, executor=cluster.scheduler_address))
        for label, c, workers in (("serial (this process)", serial, 1), ("process pool, 2 workers", pool, 2),
                                  ("Dask LocalCluster, 2 workers", dask, 2)):
            first, r1 = timed(lambda: run(c))
            second, r2 = timed(lambda: run(c))
            points[label] = [p.to_json() for p in r2.points]
            rows.append((label, workers, first, second, sum(p.converged for p in r2.points)))
    finally:
        cluster.close()
    base = rows[0][3]
    print(f"(the Dask cluster started in {t_cluster:.2f} s, not counted below)")
    print(f"{'executor':30s} {'first s':>8s} {'second s':>9s} {'ms/point':>9s} {'overhead ms/point':>18s} "
          f"{'speed-up':>9s} {'converged':>10s}")
    for label, workers, first, second, ok in rows:
        over = (workers * second - base) / n * 1e3
        print(f"{label:30s} {first:8.2f} {second:9.2f} {second / n * 1e3:9.2f} {over:18.2f} "
              f"{base / second:9.2f} {ok:>6d}/{n}")
    same = all(v == points[rows[0][0]] for v in points.values())
    print(f"the same points on all three: {'yes' if same else 'NO'}")


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    main(*args)
