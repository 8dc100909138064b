"""Load NBODY Example 1's start problem, change it by quantity name, run both and compare.

    python cases/scripts/run_and_change.py [--json OUT.json]

Every number the API returns carries its unit and converts explicitly (``.to(unit)``).
"""

import argparse
import json
from pathlib import Path

import workbench as wb

CASE = Path(__file__).resolve().parents[1] / "nbody" / "example1_jupiter_rendezvous_start.yaml"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write both results' figures here")
    args = ap.parse_args(argv)
    case = wb.load_case(CASE)
    changed = case.with_values({"stage[1].isp": "5500 s", "target.theta": "139 deg"})
    rows = {}
    for label, c in (("as printed (Isp 5000 s, theta 138 deg)", case), ("Isp 5500 s, theta 139 deg", changed)):
        r = wb.run(c)
        rows[label] = {"status": r.status, "runs": r.runs, "payload_ratio": r.payload_ratio.to("1"),
                       "delta_v_km_s": r.delta_v.to("km/s"), "final_mass_kg": r.final_mass.to("kg"),
                       "gamma_deg": r.achieved["gamma"].value.to("deg"),
                       "lambda_v_x": r.solution["costate.lambda_v.x"].to("kg s/m")}
        print(f"{label}: {r.status} in {r.runs} runs, payload ratio {r.payload_ratio.to('1'):.7f}, "
              f"delta-v {r.delta_v.to('km/s'):.4f} km/s, gamma {r.achieved['gamma'].value.to('deg'):.5f} deg")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
