"""MAESTRO's propagation methods on the lunar orbit cases (the L1 field, the Earth and the
Sun about a 1838 x 2638 km lunar orbit), one year by default, each flown from its case file:

* cases/maestro/lunar_orbit_l1.yaml: Cowell with DOP853 at rtol 1e-12 (the reference),
* the same with MAESTRO's Sarafyan RK7(4) (``maestro-rk7``) at rtol 1e-9 (its error test is
  the 4th-order estimate's, so a looser tolerance buys a comparable accuracy),
* cases/maestro/lunar_orbit_l1_encke.yaml: ``formulation: encke`` (DOP853, atol 1e-8 m on
  the deviation, rectified at |xi|^2/|R_ref|^2 = 0.001),
* lunar_orbit_l1.yaml with ``formulation: {use: elements, set: u}`` (METH 7, atol 1e-14),
* lunar_orbit_l1.yaml with a method table (Cowell, Encke, METH 7 by thirds of the span),
* cases/maestro/lunar_orbit_l1_averaged.yaml: ``formulation: averaged`` (Gauss-Legendre
  6 x 3 after the AVSTRT start-up),
* and, for comparison, Encke in the library loop (workbench.propagation.encke, RK8(7)).

Prints, measured in this run (every method run once first, to compile): wall time, the
ratio to Cowell + DOP853's, steps, and the end state's distance from Cowell's (for the
averaged method the mean elements against the running one-revolution mean of Cowell's
osculating elements over the last revolution).

Usage: python benchmarks/bench_maestro.py [DAYS]
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases" / "maestro"


def timed(fn, repeat=1):
    fn()  # compile / warm
    t0 = time.perf_counter()
    for _ in range(repeat):
        out = fn()
    return (time.perf_counter() - t0) / repeat, out


def main(days: float) -> None:
    from workbench import propagation as P
    from workbench.case import loads_case
    from workbench.engine.flight import FlightModel
    from workbench.engine.segment import RecordBuffer

    def case_text(name: str) -> str:
        return (CASES / name).read_text().replace("365.25 d", f"{days} d")

    base = case_text("lunar_orbit_l1.yaml")
    third = days / 3.0
    variants = [
        ("Cowell + DOP853 rtol 1e-12", "lunar_orbit_l1.yaml", base),
        ("Cowell + Sarafyan RK7 rtol 1e-9", "lunar_orbit_l1.yaml",
         base.replace("use: dop853\n    rtol: 1.0e-12", "use: maestro-rk7\n    rtol: 1.0e-9")
         .replace("max_steps: 400000", "max_steps: 2000000")),
        ("Cowell + TWELVE, 60 s steps", "lunar_orbit_l1.yaml",
         base.replace("use: dop853\n    rtol: 1.0e-12\n    atol: 1.0e-6\n    max_steps: 400000",
                      "use: maestro-twelve\n    max_steps: 2000000")
         .replace("      steering: none", "      steering: none\n      step: 60 s")),
        ("Cowell + TWELVE, table 30 s 1 d, 60 s", "lunar_orbit_l1.yaml",
         base.replace("use: dop853\n    rtol: 1.0e-12\n    atol: 1.0e-6\n    max_steps: 400000",
                      "use: maestro-twelve\n    max_steps: 2000000\n"
                      "    compute_intervals: ['30 s until 1 d', '60 s']")
         .replace("      steering: none", "      steering: none\n      step: 60 s")),
        ("Encke (formulation: encke)", "lunar_orbit_l1_encke.yaml", case_text("lunar_orbit_l1_encke.yaml")),
        ("METH 7 elements (formulation)", "lunar_orbit_l1.yaml",
         base.replace("  integrator:\n", "  formulation: {use: elements, set: u}\n  integrator:\n")
         .replace("atol: 1.0e-6", "atol: 1.0e-14")),
        ("method table cowell/encke/elements", "lunar_orbit_l1.yaml",
         base.replace("  integrator:\n", f"  formulation: {{use: method-table, table: [cowell until {third} d, "
                                         f"encke until {2 * third} d, elements]}}\n  integrator:\n")
         .replace("atol: 1.0e-6", "atol: 1.0e-10")),
        ("averaged (formulation: averaged)", "lunar_orbit_l1_averaged.yaml", case_text("lunar_orbit_l1_averaged.yaml")),
    ]

    def flier(text, name):
        case = loads_case(text, name)
        model = FlightModel(case)  # every step is recorded: room for a year's
        model.records = RecordBuffer(capacity=2000000, nd=model.records.d.shape[1])

        def fly():
            flight = model.fly(dict(case.inputs))
            if not flight.ok:
                raise SystemExit(f"{name}: {flight.message}")
            return flight
        return case, fly

    print(f"lunar orbit, L1 field + Earth + Sun (DE421), {days} days, each from its case file")
    print(f"{'method':38s} {'wall s':>9s} {'ratio':>7s} {'steps':>8s} {'end difference':>24s}")
    t_ref = ref = None
    cowell = None
    for label, name, text in variants:
        case, fly = flier(text, name)
        t, f = timed(fly)
        if ref is None:
            t_ref, ref, cowell, ref_case = t, f.final_y[:6], f, case
            print(f"{label:38s} {t:9.3f} {1.0:7.2f} {f.steps:8d} {'(reference)':>24s}")
            continue
        if name == "lunar_orbit_l1_averaged.yaml":
            mu = P.CaseDynamics(case).mu
            tm, mean = f.mean_elements
            osc = P.osculating(cowell.y[:, :6], mu)
            period = 2 * math.pi * math.sqrt((mean[0, 5] / (1 - mean[0, 0] ** 2)) ** 3 / mu)
            tq = cowell.final_t - period / 2
            cm = P.running_mean(cowell.t, osc, tq, period)
            am = np.array([np.interp(tq, tm, np.unwrap(mean[:, j]) if j in (1, 2, 3) else mean[:, j])
                           for j in range(6)])
            d = am - cm
            d[1:5] = (d[1:5] + math.pi) % (2 * math.pi) - math.pi
            diff = "de %.1e, dp %.1f m" % (d[0], d[5])
        else:
            diff = "%.3f m" % np.linalg.norm(f.final_y[:3] - ref[:3])
        print(f"{label:38s} {t:9.3f} {t / t_ref:7.2f} {f.steps:8d} {diff:>24s}")
    dyn = P.CaseDynamics(ref_case)
    t_lib, enc = timed(lambda: P.encke(ref_case, dyn=dyn))
    print(f"{'Encke, library loop (RK8(7), %d rect.)' % enc.rectifications:38s} {t_lib:9.3f} {t_lib / t_ref:7.2f} "
          f"{enc.steps:8d} {'%.3f m' % np.linalg.norm(enc.final[:3] - ref[:3]):>24s}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 365.25)
