"""The solar-system cases: level-1 solves with integrated and finite-difference partials,
the cost of the ephemeris in the right-hand side, and the search for the Earth-Mars case's
two-body solution.

Prints, measured in this run (ratios against a reference in the same process):

* per case (Examples 1-4, the Earth-Mars n-body rendezvous by its XMASS sweep from the
  two-body solution, the Earth-Jupiter flight with its origin shifts): status, runs,
  trajectories and wall time of one warm solve with integrated partials and with finite
  differences, and their ratio;
* the time per trajectory of the Earth-Mars rendezvous with the three perturbing planets
  from DE421 against the same flight at XMASS = 0 (the same compiled code; XMASS = 0 still
  evaluates the ephemeris) and against a two-body point-mass case, as ratios;
* ``--search``: how the two-body costates of cases/nbody/earth_mars_nbody_rendezvous.yaml
  were found: a primer-vector guess from the ballistic Lambert arc (p(t) = Phi_rr p0 +
  Phi_rv p0', with p0, p(t_f) along the two impulses), its trajectory as the first "known
  solution", and a multidimensional sweep of the targets (eq. (135)) to the ephemeris
  rendezvous.

Usage: python benchmarks/bench_nbody.py [--search]
"""

from __future__ import annotations

import re
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases" / "nbody"
SOLVES = ["example1_jupiter_rendezvous_start.yaml", "example2_solar_probe.yaml", "example3_jupiter_capture.yaml",
          "example4_nuclear_shuttle.yaml", "earth_mars_nbody_rendezvous.yaml", "earth_jupiter_soi_shift.yaml"]


def level1(case, partials):
    """One solve of the case's level 1 (its sweep, for the XMASS homotopy), warm."""
    from types import MappingProxyType

    from workbench.case.model import PluginUse
    from workbench.runners import run

    case = replace(case, level1=replace(case.level1, partials=partials), level2=None)
    if partials == "integrated" and case.integrator.options.get("error_test") == "all":
        # NBODY's RK4 with the partials in its error test cannot start a column that is zero
        # but for lambda_m (kappa0 of Example 3: dlambda_7/dkappa_0 = -1, eq. (78)); the
        # columns stay out of the test (the workbench's default)
        case = replace(case, integrator=PluginUse(case.integrator.name,
                                                  MappingProxyType({**case.integrator.options, "error_test": "state"})))
    run(case)  # warm: compile and caches
    t0 = time.perf_counter()
    r = run(case)
    return r, time.perf_counter() - t0


def solves() -> None:
    from workbench.case import load_case

    print(f"{'case':40s} {'partials':18s} {'status':14s} {'runs':>5s} {'traj':>5s} {'wall s':>8s}")
    for name in SOLVES:
        case = load_case(CASES / name)  # Earth-Mars: the XMASS sweep from the two-body solution
        walls = {}
        for partials in ("integrated", "finite-difference"):
            try:
                r, wall = level1(case, partials)
            except Exception as exc:  # noqa: BLE001 - a benchmark reports and goes on
                print(f"{name:40s} {partials:18s} {type(exc).__name__}: {exc}")
                continue
            walls[partials] = wall
            print(f"{name:40s} {partials:18s} {r.status:14s} {r.runs:5d} {r.trajectories:5d} {wall:8.3f}")
        if len(walls) == 2:
            print(f"{'':40s} finite-difference / integrated wall time: {walls['finite-difference'] / walls['integrated']:.2f}")


def per_trajectory(repeats: int = 20) -> None:
    from workbench.case import load_case
    from workbench.engine.flight import FlightModel

    case = load_case(CASES / "earth_mars_nbody_rendezvous.yaml")
    model = FlightModel(case)

    def timed(inputs):
        model.fly(inputs)
        best = 1e9
        for _ in range(repeats):
            t0 = time.perf_counter()
            f = model.fly(inputs)
            best = min(best, time.perf_counter() - t0)
        return best, f

    full, f1 = timed({**case.inputs, "forces.n-body.xmass": 1.0})
    zero, f0 = timed({**case.inputs, "forces.n-body.xmass": 0.0})
    text = (CASES / "earth_mars_nbody_rendezvous.yaml").read_text()
    text = re.sub(r"    - use: n-body\n(      .*\n)+", "", text)
    text = text[:text.index("sweep:")] + text[text.index("output:"):]
    two_case = load_case_text(text)
    two_model = FlightModel(two_case)
    two_model.fly(dict(two_case.inputs))
    best = 1e9
    for _ in range(repeats):
        t0 = time.perf_counter()
        f2 = two_model.fly(dict(two_case.inputs))
        best = min(best, time.perf_counter() - t0)
    print(f"\nEarth-Mars trajectory: {full * 1e3:.2f} ms with Earth, Mars, Jupiter ({f1.rhs_evaluations} rhs), "
          f"{zero * 1e3:.2f} ms at XMASS 0 ({f0.rhs_evaluations} rhs), {best * 1e3:.2f} ms point mass only "
          f"({f2.rhs_evaluations} rhs)")
    print(f"per rhs evaluation, n-body / point mass: {(full / f1.rhs_evaluations) / (best / f2.rhs_evaluations):.2f}")


def load_case_text(text):
    from workbench.case import loads_case

    return loads_case(text, "bench.yaml")


def search() -> None:
    """The two-body costates of the Earth-Mars case, from nothing but the ephemeris."""
    from scipy.optimize import fsolve

    from workbench.constants import G0
    from workbench.engine.flight import FlightModel
    from workbench.runners import run

    text = (CASES / "earth_mars_nbody_rendezvous.yaml").read_text()
    base = text[:text.index("level1:")]
    case = load_case_text(text)
    model = FlightModel(case)
    inputs = dict(case.inputs)
    y0 = model.initial_state(inputs)
    tgt = model.arrival_targets(inputs)
    r2, v2 = np.array([tgt[a] for a in "xyz"]), np.array([tgt["v" + a] for a in "xyz"])
    # the ballistic Lambert arc between the two ephemeris points, and its state transition matrix
    ball = re.sub(r"      thrust_to_weight: .*\n", "", base).replace("      steering: optimal\n      coast: true\n",
                                                                     "      steering: none\n")
    ball = ball.replace("  ephemeris: {body: earth, distance: 9.25e8 m, speed: 2000 m/s}   # EPHEM = T, departure planet",
                        "  position: [%r, %r, %r]\n  velocity: [%r, %r, %r]" % tuple(map(float, y0[:6])))
    ball = re.sub(r"costates:.*?\n\n", "", ball, flags=re.S)
    bcase = load_case_text(ball)
    bmodel = FlightModel(bcase)
    names = ["initial.vx", "initial.vy", "initial.vz"]

    def end(v):
        return bmodel.fly({**bcase.inputs, **dict(zip(names, v))}).final_y

    v = fsolve(lambda v: (end(v)[:3] - r2) / 1e9, y0[3:6], xtol=1e-12)
    f = bmodel.fly({**bcase.inputs, **dict(zip(names, v))}, sens=["initial.x", "initial.y", "initial.z"] + names)
    dv1, dv2 = v - y0[3:6], v2 - f.final_y[3:6]
    u1, u2 = dv1 / np.linalg.norm(dv1), dv2 / np.linalg.norm(dv2)
    p0dot = np.linalg.solve(f.sens[0:3, 3:6], u2 - f.sens[0:3, 0:3] @ u1)
    print(f"\nLambert arc: dv1 = {np.linalg.norm(dv1):.1f} m/s, dv2 = {np.linalg.norm(dv2):.1f} m/s")
    # the guess (lambda_m = 70 burns where the primer exceeds about 2.4) and its end state
    guess = re.sub(r"  lambda_v: .*\n", "  lambda_v: [%r, %r, %r]\n" % tuple(map(float, u1)), base)
    guess = re.sub(r"  lambda_r: .*\n", "  lambda_r: [%r, %r, %r]\n" % tuple(map(float, -p0dot)), guess)
    gcase = load_case_text(guess)
    fl = FlightModel(gcase).fly(dict(gcase.inputs))
    y = dict(zip(("x", "y", "z", "vx", "vy", "vz"), map(float, fl.final_y[:6])))
    wpos, wvel = float(np.linalg.norm(r2)), float(np.linalg.norm(v2))
    sweep = guess + "level1:\n  preset: cartesian-rendezvous\n  maxnum: 2000\n  match:\n"
    for n in ("vx", "vy", "vz", "x", "y", "z"):
        sweep += f"    {n}: {{target: {y[n]!r}, weight: {wvel if n.startswith('v') else wpos!r}}}\n"
    sweep += "sweep:\n  scheme: multidimensional\n  to:\n" + "".join(
        f"    target.{n}: {float(tgt[n])!r}\n" for n in ("vx", "vy", "vz", "x", "y", "z"))
    t0 = time.perf_counter()
    r = run(load_case_text(sweep))
    print(f"multidimensional target sweep: {r.status}, {len(r.points)} points, {r.trajectories} trajectories, "
          f"{time.perf_counter() - t0:.1f} s; final mass {r.final_flight.final_mass:.3f} kg")
    print("two-body costates:", {k: float(f"{v:.10g}") for k, v in r.solution.items()})
    print(f"(c = {gcase.inputs['stage[1].isp'] * G0:.1f} m/s)")


if __name__ == "__main__":
    if "--search" in sys.argv:
        search()
    else:
        solves()
        per_trajectory()
