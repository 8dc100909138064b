"""Speed of the composed dynamics: the generated right-hand side against hand-inlined
numba, trajectories with and without partials, and the compile cost of a new structure.

Prints, measured in this run (ratios of figures from the same process):

* NBODY Example 1's first trajectory with nbody-rk4 (point mass, primer steering,
  constant power, the kappa switching event): ns per right-hand-side evaluation (the
  generated ``rhs`` called in a compiled loop, and the whole trajectory divided by its
  evaluations), ms per trajectory without and with the four sensitivity columns of its
  level 1, and their ratio (the open-dynamics target: at most 3);
* a five-term geocentric case (point mass, J2-J4, Moon and Sun as third bodies on circular
  orbits, the example plugin's cannonball radiation pressure with its umbra) against a
  hand-inlined numba right-hand side of the same five terms, both called in the same kind
  of compiled loop: ns per evaluation and the ratio (target: within 1.3);
* the cold compile of a new combination (a fresh cache folder, in a subprocess) and the
  warm start of the same case from the disk cache (another subprocess).

Usage: python benchmarks/bench_dynamics.py [repeats]
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit, types

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "plugins" / "example_thirdparty"))

from workbench.case import load_case, loads_case  # noqa: E402
from workbench.engine.flight import FlightModel  # noqa: E402
from workbench.kernels.layout import IV, NY  # noqa: E402
from workbench.kernels.signatures import RHS_T  # noqa: E402

EXAMPLE1 = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"

FIVE_TERMS = """
name: five terms
model:
  dimensions: 3
  integrator: {use: dp87, rtol: 1.0e-10, atol: 1.0e-6}
  forces:
    - {use: point-mass, body: earth}
    - use: oblate-earth
    - {use: third-body, body: earth-moon, mu: 4.9028e12, distance: 3.844e8 m, period: 27.32 d, phase: 30 deg}
    - {use: third-body, body: sun, distance: 1.495978707e11 m, period: 365.25 d, phase: 200 deg,
       inclination: 23.44 deg}
    - {use: cannonball-srp, area: 20 m^2, reflectivity: 1.3, sun_phase: 200 deg, sun_inclination: 23.44 deg,
       shadow_radius: 6378136 m}
vehicle:
  stages:
    - {duration: 5 d, mass: 1000 kg, isp: 1 s, flow_rate: 0 kg/s, steering: none}
initial_state:
  position: [7.0e6 m, 0, 0]
  velocity: [0, 7.2e3 m/s, 1.0e3 m/s]
"""


@njit(types.float64(RHS_T, types.float64[::1], types.float64[::1], types.int64[::1], types.float64,
                    types.int64, types.float64[::1]), cache=True)
def loop_generated(rhs, y, p, d, h, n, w):
    """n steps of classical RK4 on the generated rhs (a first-class function)."""
    m = y.shape[0]
    k1, k2, k3, k4, tmp = np.empty(m), np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    t = 0.0
    for _ in range(n):
        rhs(t, y, p, d, 0, k1, w)
        for i in range(m):
            tmp[i] = y[i] + 0.5 * h * k1[i]
        rhs(t + 0.5 * h, tmp, p, d, 0, k2, w)
        for i in range(m):
            tmp[i] = y[i] + 0.5 * h * k2[i]
        rhs(t + 0.5 * h, tmp, p, d, 0, k3, w)
        for i in range(m):
            tmp[i] = y[i] + h * k3[i]
        rhs(t + h, tmp, p, d, 0, k4, w)
        for i in range(m):
            y[i] += h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0
        t += h
    return t


@njit(cache=True, error_model="numpy")
def rhs_inlined(t, y, q, dy):
    """The five terms written by hand in one function (q: mu, ae, J2, J3, J4, moon mu, rho,
    period, phase, sun mu, rho, period, phase, inclination, P A Cr, lit)."""
    x, yy, z = y[0], y[1], y[2]
    r2 = x * x + yy * yy + z * z
    r = math.sqrt(r2)
    r3 = r2 * r
    mu = q[0]
    ax, ay, az = -mu * x / r3, -mu * yy / r3, -mu * z / r3
    # J2-J4 (eqs. (30)-(31) less the point mass)
    s = z / r
    s2 = s * s
    qq = q[1] / r
    q2 = qq * qq
    bxy = (-1.5 * q[2] * q2 * (5.0 * s2 - 1.0) - 2.5 * q[3] * q2 * qq * (7.0 * s2 - 3.0) * s
           - 4.375 * q[4] * q2 * q2 * (9.0 * s2 * s2 - 6.0 * s2 + 3.0 / 7.0))
    bz = (-1.5 * q[2] * q2 * (5.0 * s2 - 3.0) * s - 0.5 * q[3] * q2 * qq * (35.0 * s2 * s2 - 30.0 * s2 + 3.0)
          - 4.375 * q[4] * q2 * q2 * (9.0 * s2 * s2 - 10.0 * s2 + 15.0 / 7.0) * s)
    k = mu / r2
    ax += -k * bxy * x / r
    ay += -k * bxy * yy / r
    az += -k * bz
    # Moon and Sun on circular orbits: direct and indirect terms
    for b in range(2):
        o = 5 + 4 * b
        mub, rho, per, ph = q[o], q[o + 1], q[o + 2], q[o + 3]
        inc = q[13] if b == 1 else 0.0
        th = ph + 2.0 * math.pi * t / per
        bx, by, bz_ = rho * math.cos(th), rho * math.sin(th) * math.cos(inc), rho * math.sin(th) * math.sin(inc)
        dx, dyv, dz = x - bx, yy - by, z - bz_
        d2 = dx * dx + dyv * dyv + dz * dz
        d3 = d2 * math.sqrt(d2)
        b3 = rho * rho * rho
        ax += -mub * (dx / d3 + bx / b3)
        ay += -mub * (dyv / d3 + by / b3)
        az += -mub * (dz / d3 + bz_ / b3)
        if b == 1:
            sunx, suny, sunz = bx, by, bz_
    # cannonball radiation pressure; in sunlight or not is a flag, as the plugin's discrete
    # state (its event switches it at the located umbra crossings)
    if q[15] != 0.0:
        dx, dyv, dz = x - sunx, yy - suny, z - sunz
        d2 = dx * dx + dyv * dyv + dz * dz
        dn = math.sqrt(d2)
        f = q[14] / y[6] * (1.495978707e11 ** 2) / d2
        ax += f * dx / dn
        ay += f * dyv / dn
        az += f * dz / dn
    for i in range(3):
        dy[i] = y[3 + i]
    dy[3], dy[4], dy[5] = ax, ay, az
    for i in range(6, 17):
        dy[i] = 0.0


@njit(cache=True)
def loop_inlined(y, q, h, n):
    m = y.shape[0]
    k1, k2, k3, k4, tmp = np.empty(m), np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    t = 0.0
    for _ in range(n):
        rhs_inlined(t, y, q, k1)
        for i in range(m):
            tmp[i] = y[i] + 0.5 * h * k1[i]
        rhs_inlined(t + 0.5 * h, tmp, q, k2)
        for i in range(m):
            tmp[i] = y[i] + 0.5 * h * k2[i]
        rhs_inlined(t + 0.5 * h, tmp, q, k3)
        for i in range(m):
            tmp[i] = y[i] + h * k3[i]
        rhs_inlined(t + h, tmp, q, k4)
        for i in range(m):
            y[i] += h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0
        t += h
    return t


def best_of(fn, n):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), sorted(times)[len(times) // 2]


def stage_vectors(case):
    model = FlightModel(case)
    inputs = dict(case.inputs)
    y = model.initial_state(inputs)
    dyn = model.dynamics[0]
    p = dyn.pack(inputs, y)
    d = dyn.discrete()
    dyn.module.initialize(0.0, y, p, d)
    return model, dyn, y, p, d


def example1(repeats):
    case = load_case(EXAMPLE1)
    model, dyn, y0, p, d = stage_vectors(case)
    rhs = dyn.module.compiled("rhs")
    w = np.zeros(dyn.module.WORK)
    n = 20000
    loop_generated(rhs, y0.copy(), p, d, 1e3, 10, w)
    gen, _ = best_of(lambda: loop_generated(rhs, y0.copy(), p, d, 1e3, n, w), 5)
    inputs = dict(case.inputs)
    names = list(case.level1.vary)
    f = model.fly(inputs)
    fs = model.fly(inputs, names)
    traj, traj_med = best_of(lambda: model.fly(inputs), repeats * 4)
    sens, sens_med = best_of(lambda: model.fly(inputs, names), repeats * 4)
    print("NBODY Example 1, first trajectory (nbody-rk4, EREF 1e-4; point mass, primer, constant power)")
    print(f"  generated rhs in a compiled RK4 loop: {gen / (4 * n) * 1e9:.0f} ns per evaluation")
    print(f"  trajectory: best {traj * 1e3:.3f} ms, median {traj_med * 1e3:.3f} ms ({f.steps} steps + "
          f"{f.cutbacks} cutbacks, {f.rhs_evaluations} evaluations, {traj / f.rhs_evaluations * 1e9:.0f} ns "
          "per evaluation with the integrator)")
    print(f"  with the 4 sensitivity columns of its level 1 (error_test: all, as NBODY): best {sens * 1e3:.3f} ms, "
          f"median {sens_med * 1e3:.3f} ms ({fs.steps} steps, {fs.rhs_evaluations} evaluations)")
    same = FlightModel(case.__class__(**{**case.__dict__, "integrator": type(case.integrator)(
        "nbody-rk4", type(case.integrator.options)({"eref": 1e-4}))}))
    same.fly(inputs, names)
    s2, s2_med = best_of(lambda: same.fly(inputs, names), repeats * 4)
    t2, _ = best_of(lambda: same.fly(inputs), repeats * 4)
    f2 = same.fly(inputs, names)
    print(f"  with the columns outside the error test (error_test: state, the default): best {s2 * 1e3:.3f} ms "
          f"({f2.steps} steps, the steps of the flight without partials)")
    print(f"  cost of the four columns: {s2 / t2:.2f} times the state-and-costate trajectory on the same steps "
          f"(target <= 3); {sens / traj:.2f} with NBODY's error test (more steps)")


def five_terms():
    case = loads_case(FIVE_TERMS, "five.yaml")
    model, dyn, y0, p, d = stage_vectors(case)
    rhs = dyn.module.compiled("rhs")
    w = np.zeros(dyn.module.WORK)
    # the same constants for the hand-written function, read back from the packed p
    s = dyn.structure
    pm, ob, moon, sun, srp = s.forces
    q = np.array([p[pm.o], p[ob.o], p[ob.o + 1], p[ob.o + 2], p[ob.o + 3],
                  p[moon.o], p[moon.o + 1], p[moon.o + 2], p[moon.o + 3],
                  p[sun.o], p[sun.o + 1], p[sun.o + 2], p[sun.o + 3], p[sun.o + 4],
                  p[srp.o] * p[srp.o + 1] * p[srp.o + 2], float(d[srp.od])])
    dy_a, dy_b = np.zeros(NY), np.zeros(NY)
    rhs(3600.0, y0, p, d, 0, dy_a, w)
    rhs_inlined(3600.0, y0, q, dy_b)
    agree = np.max(np.abs(dy_a[IV:IV + 3] - dy_b[IV:IV + 3])) / np.linalg.norm(dy_b[IV:IV + 3])
    n = 50000
    loop_generated(rhs, y0.copy(), p, d, 1.0, 10, w)
    loop_inlined(y0.copy(), q, 1.0, 10)
    gen_times, inl_times = [], []
    for _ in range(5):  # alternate, so both see the same machine load
        gen_times.append(best_of(lambda: loop_generated(rhs, y0.copy(), p, d, 1.0, n, w), 1)[0])
        inl_times.append(best_of(lambda: loop_inlined(y0.copy(), q, 1.0, n), 1)[0])
    g, i = min(gen_times) / (4 * n) * 1e9, min(inl_times) / (4 * n) * 1e9
    print("Five terms (point mass, J2-J4, Moon, Sun, cannonball SRP with umbra), geocentric")
    print(f"  generated rhs {g:.0f} ns, hand-inlined {i:.0f} ns per evaluation: ratio {g / i:.2f} (target <= 1.3); "
          f"the two agree to {agree:.1e} in acceleration")


def compile_times():
    code = ("import time, sys; t0 = time.perf_counter();"
            f"sys.path.insert(0, {str(ROOT / 'plugins' / 'example_thirdparty')!r});"
            "from workbench.case import loads_case; from workbench.engine.flight import FlightModel;"
            f"case = loads_case({FIVE_TERMS!r}, 'five.yaml'); m = FlightModel(case); m.fly(dict(case.inputs));"
            "print(time.perf_counter() - t0)")
    def first_flight(**env):
        out = subprocess.run([sys.executable, "-c", code], env=dict(os.environ, **env), capture_output=True,
                             text=True, check=True)
        return float(out.stdout.strip())

    with tempfile.TemporaryDirectory() as mods, tempfile.TemporaryDirectory() as numba_cache:
        scratch = first_flight(WORKBENCH_CACHE_DIR=mods, NUMBA_CACHE_DIR=numba_cache)
    with tempfile.TemporaryDirectory() as mods:
        cold = first_flight(WORKBENCH_CACHE_DIR=mods)
        warm = first_flight(WORKBENCH_CACHE_DIR=mods)
    print("A new combination (the five-term case): its first flight in a new process")
    print(f"  from nothing (every kernel, the integrator and the module compiled): {scratch:.1f} s")
    print(f"  a new combination (the module generated and compiled; the plugins' kernels and the integrator "
          f"from their caches): {cold:.1f} s")
    print(f"  warm (the module from the disk cache): {warm:.2f} s")


def main(repeats: int = 20) -> None:
    example1(repeats)
    five_terms()
    compile_times()


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
