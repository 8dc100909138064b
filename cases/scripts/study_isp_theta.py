"""A 3 x 3 study of Example 1's start problem over Isp and the target travel angle, on an
executor of your choice, printing each point as it finishes.

    python cases/scripts/study_isp_theta.py [--executor inline|processes|dask|tcp://HOST:PORT] [--json OUT]

``dask`` starts a local Dask cluster (2 worker processes) for the study; an address uses a
running cluster. The points are the same whichever executor solves them.
"""

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import workbench as wb

CASE = Path(__file__).resolve().parents[1] / "nbody" / "example1_jupiter_rendezvous_start.yaml"
GRID = {"stage[1].isp": ["4500 s", "5000 s", "5500 s"], "target.theta": ["137 deg", "138 deg", "139 deg"]}


def solve(case, executor):
    study = wb.study(case, grid=GRID, executor=executor)
    for p in study:  # as they finish
        isp, theta = p.parameters["stage[1].isp"].to("s"), p.parameters["target.theta"].to("deg")
        print(f"  Isp {isp:6.0f} s, theta {theta:5.1f} deg: {p.status}, payload ratio "
              f"{p.payload_ratio.to('1'):.7f} ({p.runs} runs)", flush=True)
    return study.result()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--executor", default="processes")
    ap.add_argument("--json", help="write the study's points (the JSON contract's) here")
    args = ap.parse_args(argv)
    case = wb.load_case(CASE)
    print(f"3 x 3 study on {args.executor}:")
    if args.executor == "dask":
        from distributed import Client, LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            result = solve(case, client.get_executor())
    elif args.executor == "processes":
        with ProcessPoolExecutor(max_workers=2) as pool:
            result = solve(case, pool)
    elif args.executor == "inline":
        result = solve(case, 1)
    else:  # a scheduler's address
        result = solve(case, args.executor)
    print(f"{result.status}: {result.message}")
    if args.json:
        Path(args.json).write_text(json.dumps([p.to_json() for p in result.points], indent=1) + "\n")


if __name__ == "__main__":
    main()
