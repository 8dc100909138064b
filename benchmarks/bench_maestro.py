"""MAESTRO's propagation methods on cases/maestro/lunar_orbit_l1.yaml (the L1 field, the
Earth and the Sun about a lunar orbit), one year by default.

Prints, measured in this run (every method warm: each is run once first to compile):
wall time, steps and right-hand-side work of

* Cowell with DOP853 at rtol 1e-12 (the engine's flight; the reference),
* Cowell with MAESTRO's Sarafyan RK7(4) (``maestro-rk7``) at rtol 1e-9 (its error test is
  the 4th-order estimate's, so a looser tolerance buys a comparable accuracy),
* Encke with rectification (workbench.propagation.encke, RK8(7) at rtol 1e-12),
* the averaged mean elements (Gauss-Legendre 6 x 3, after the AVSTRT start-up),

the ratio of each time to Cowell + DOP853's, and each end state's difference from it
(position; for the averaged method the mean elements against the running one-revolution
mean of Cowell's osculating elements over the last revolution).

Usage: python benchmarks/bench_maestro.py [DAYS]
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "maestro" / "lunar_orbit_l1.yaml"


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

    text = CASE.read_text().replace("365.25 d", f"{days} d")
    case = loads_case(text, CASE.name)
    rk7 = loads_case(text.replace("use: dop853\n    rtol: 1.0e-12", "use: maestro-rk7\n    rtol: 1.0e-9")
                     .replace("max_steps: 400000", "max_steps: 2000000"), CASE.name)
    dyn = P.CaseDynamics(case)

    def fly(c):
        model = FlightModel(c)  # every step is recorded: room for a year's
        model.records = RecordBuffer(capacity=2000000, nd=model.records.d.shape[1])
        flight = model.fly(dict(c.inputs))
        if not flight.ok:
            raise SystemExit(f"{c.name}: {flight.message}")
        return flight

    t_cow, cow = timed(lambda: fly(case))
    t_rk7, f7 = timed(lambda: fly(rk7))
    t_enc, enc = timed(lambda: P.encke(case, dyn=dyn))
    tm, m0 = P.mean_start(case, dyn=dyn)
    t_avg, avg = timed(lambda: P.averaged(case, dyn=dyn, mean0=m0, t0=tm))

    print(f"lunar orbit, L1 field + Earth + Sun (DE421), {days} days ({case.name})")
    print(f"{'method':34s} {'wall s':>9s} {'ratio':>7s} {'steps':>8s} {'end difference':>22s}")
    ref = cow.final_y[:6]
    print(f"{'Cowell + DOP853 rtol 1e-12':34s} {t_cow:9.3f} {1.0:7.2f} {cow.steps:8d} {'(reference)':>22s}")
    d7 = np.linalg.norm(f7.final_y[:3] - ref[:3])
    print(f"{'Cowell + Sarafyan RK7 rtol 1e-9':34s} {t_rk7:9.3f} {t_rk7 / t_cow:7.2f} {f7.steps:8d} {d7:19.3f} m")
    de = np.linalg.norm(enc.final[:3] - ref[:3])
    print(f"{'Encke (rectified %d times)' % enc.rectifications:34s} {t_enc:9.3f} {t_enc / t_cow:7.2f} "
          f"{enc.steps:8d} {de:19.3f} m")
    osc = P.osculating(cow.y[:, :6], dyn.mu)
    period = 2 * math.pi * math.sqrt((m0[5] / (1 - m0[0] ** 2)) ** 3 / dyn.mu)
    tq = cow.final_t - period / 2
    cm = P.running_mean(cow.t, osc, tq, period)
    am = np.array([np.interp(tq, avg.t, np.unwrap(avg.states[:, j]) if j in (1, 2, 3) else avg.states[:, j])
                   for j in range(6)])
    d = am - cm
    d[1:5] = (d[1:5] + math.pi) % (2 * math.pi) - math.pi
    print(f"{'averaged (GL 6 x 3)':34s} {t_avg:9.3f} {t_avg / t_cow:7.2f} {avg.steps:8d} "
          f"{'de %.1e, dp %.1f m' % (d[0], d[5]):>22s}")
    print(f"  averaged mean elements against Cowell's running mean at t_end - P/2: e {d[0]:.2e}, "
          f"omega {d[1]:.2e} rad, Omega {d[2]:.2e} rad, i {d[3]:.2e} rad, M {d[4]:.2e} rad, p {d[5]:.2f} m")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 365.25)
