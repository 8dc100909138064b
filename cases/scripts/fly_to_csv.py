"""Fly one trajectory of Example 1's start problem (no iteration) and write it as CSV.

    python cases/scripts/fly_to_csv.py OUT.csv [--interval "1 d"]

The records are the integrator's steps, the located engine switches and, with
``--interval``, one every interval; any trajectory quantity is an array by name.
"""

import argparse
from pathlib import Path

import workbench as wb

CASE = Path(__file__).resolve().parents[1] / "nbody" / "example1_jupiter_rendezvous_start.yaml"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--interval", default="1 d")
    args = ap.parse_args(argv)
    trajectory = wb.fly(wb.load_case(CASE), interval=args.interval)
    r_au = trajectory["r"].to("au")
    print(f"{len(trajectory)} records over {trajectory.time.to('d')[-1]:.1f} d: r from {r_au[0]:.4f} to "
          f"{r_au[-1]:.4f} au, final mass {trajectory.final('mass').to('kg'):.3f} kg, payload ratio "
          f"{trajectory.final('payload_ratio').to('1'):.7f}")
    trajectory.write_csv(args.csv, ["r", "v", "gamma", "theta", "mass", "kappa"], units={"r": "au", "v": "km/s"})
    print(f"written to {args.csv}")


if __name__ == "__main__":
    main()
