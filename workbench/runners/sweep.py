"""Sweeps: manual, automatic and multidimensional (TN D-7543, l. 1183-1220, 1524-1544).

* **Manual** (NSWEEP, l. 1190-1198): the case, then each point of ``sweep.values`` (or
  ``sweep.points``) in turn; the second starts from the first's solution, the third on from
  a linear extrapolation of X and Z of the two previous solutions in the sweep parameter;
  level 2 runs at each point where the case has one. A point that fails ends the sweep with
  a report; the points before it are kept.
* **Automatic** (l. 1200-1208): the program picks each step of s toward each requested
  value (SVALUE) so that the starting level-1 error is about ``target_error`` (ERRBAR,
  0.1); a step whose starting error exceeds ``max_error`` (0.3) or whose iteration falters
  is shortened and retried. X is extrapolated linearly, or by a least-squares fit of order
  MORDER through MAXPTS points. The requested values get the full output.
* **Multidimensional** (eq. (135), l. 1210-1220): all quantities move together,
  S = S1 + l_s (S2 - S1), 0 <= l_s <= 1, with l_s stepped as s in the automatic sweep.

Level-1 targets are swept as ``target.<q>``; the weights keep their initial values
(inventory sec. 4.1). Every solution is reported with its YIELDS line (l. 1616, 1822).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..case.model import Case, SweepSpec
from ..registry import Registry
from ..report import g, parameters_text, shown, unit_suffix
from .faults import NUMERICAL_FAULTS, PluginFault, fault_text
from .level1 import IDLE_LIMIT, BudgetExhausted, Cancelled, Stalled
from .level2 import optimize, optimizer_of
from .points import PointRunner, extrapolate, points_result
from .result import Result, SweepPoint


def run_sweep(case: Case, registry: Registry, observer=None, should_stop=None) -> Result:
    """Run the case's sweep (a grid goes to :func:`workbench.runners.grid.run_grid`)."""
    spec = case.sweep
    if spec.scheme == "grid":
        from .grid import run_grid

        return run_grid(case, registry, observer, should_stop)
    t0 = time.perf_counter()
    runner = make_runner(case, registry, observer, should_stop)
    scheme = {"manual": manual_sweep, "automatic": automatic_sweep,
              "multidimensional": multidimensional_sweep}[spec.scheme]
    try:
        status, message = scheme(runner, spec, registry)
    except BudgetExhausted:
        status, message = "not-converged", (f"MAXNUM = {runner.problem.spec.maxnum} trajectories reached; "
                                            f"{len(sweep_points(runner))} points kept")
    except Cancelled:
        status, message = "cancelled", f"cancelled; the {len(sweep_points(runner))} points solved are kept"
    except Stalled:
        status, message = "not-converged", (f"the sweep stalled: {IDLE_LIMIT} steps without a new trajectory; "
                                            f"{len(sweep_points(runner))} points kept")
    except PluginFault as exc:
        status, message = "failed", f"{exc}; the {len(sweep_points(runner))} points solved are kept"
    except NUMERICAL_FAULTS as exc:  # e.g. the extrapolation's least squares on a non-finite solution
        status, message = "failed", (f"the sweep stopped on a numerical fault ({fault_text(exc)}); "
                                     f"the {len(sweep_points(runner))} points solved are kept")
    pts = sweep_points(runner)
    last = next((p for p in reversed(pts) if p.converged), None)
    result = points_result(runner, case, "sweep", status, message, t0, last)
    result.sweep = {"scheme": spec.scheme, "quantities": list(spec.quantities), "criterion": spec.criterion,
                    "points": len(pts), "converged_points": sum(p.converged for p in pts)}
    return result


def make_runner(case: Case, registry: Registry, observer=None, should_stop=None) -> PointRunner:
    spec = case.sweep
    return PointRunner(case, registry, observer, should_stop, spec.criterion, spec.falter_runs,
                       maxnum=case.level2.maxnum if case.level2 else None)


def sweep_points(runner: PointRunner) -> list[SweepPoint]:
    return [p for p in runner.points if p.kind == "point"]


def z_names(case: Case) -> list[str]:
    return [v.quantity for v in case.level2.vary] if case.level2 else []


def solve_point(runner: PointRunner, values: dict, x0, z0=None, optimizer=None, first=False,
                **meta) -> SweepPoint:
    """One sweep point at ``values``: level 1 from ``x0``, or level 2 from (``z0``, ``x0``)
    where the case has one (``first``: a start problem). Returns the point, not yet kept."""
    case = runner.case
    if case.level2 is None:
        runner.start(values, first=first)
        return runner.finish(x0, **meta)
    rec0, traj0 = len(runner.problem.records), runner.problem.trajectories
    status, message, l2 = optimize(runner, case.level2, optimizer, fixed=values, x_start=x0, z_start=z0)
    best = l2.best.point if l2.best is not None else None
    evaluated = [e.point for e in l2.solved]
    pt = SweepPoint(index=0, kind="point", parameters=dict(values), status=status if best else "not-converged",
                    message=message, start_error=evaluated[0].start_error if evaluated else math.nan,
                    runs=len(runner.problem.records) - rec0, trajectories=runner.problem.trajectories - traj0,
                    criterion=runner.criterion, **meta)
    if best is not None:
        for key in ("solution", "achieved", "targets", "value", "payload_ratio", "delta_v", "final_mass",
                    "flight", "evaluation"):
            setattr(pt, key, getattr(best, key))
        pt.value = best.flight.value(runner.criterion)
    return pt


def point_z(runner: PointRunner, pt: SweepPoint) -> np.ndarray:
    return np.array([pt.solution[n] for n in z_names(runner.case)], dtype=float)


# --- manual ----------------------------------------------------------------------------
def manual_sweep(runner: PointRunner, spec: SweepSpec, registry: Registry) -> tuple[str, str]:
    """The case, then each later point; X and Z of the third on linearly extrapolated in the
    sweep parameter (NSWEEP) from the two previous solutions (l. 1196)."""
    names = list(spec.quantities)
    k = names.index(spec.parameter)
    problem = runner.problem
    rows = [problem.parameters(names)] + [np.array(v, dtype=float) for v in spec.values]
    case = runner.case
    optimizer = optimizer_of(registry, case.level2) if case.level2 else None
    zn = z_names(case)
    x_est = problem.x0()
    z_est = problem.parameters(zn) if zn else None
    ts, xs, zs = [], [], []
    for i, S in enumerate(rows):
        if ts:
            x_est, _ = extrapolate(ts, xs, S[k], spec.fit_order, spec.fit_points)
            if zn:
                z_est, _ = extrapolate(ts, zs, S[k], spec.fit_order, spec.fit_points)
        values = dict(zip(names, map(float, S)))
        pt = runner.keep(solve_point(runner, values, x_est, z_est, optimizer, first=True, printed=True))
        if not pt.converged:
            return "not-converged", (f"manual sweep stopped at point {i + 1} of {len(rows)} "
                                     f"({parameters_text(values)}): {pt.message}; the {i} points before it "
                                     f"are kept")
        ts.append(S[k])
        xs.append(runner.solution_x(pt))
        zs.append(point_z(runner, pt))
    return "converged", f"{len(rows)} points solved"


# --- automatic and multidimensional ---------------------------------------------------------
def automatic_sweep(runner: PointRunner, spec: SweepSpec, registry: Registry) -> tuple[str, str]:
    """s stepped toward each SVALUE in turn (l. 1200-1208)."""
    q = spec.quantities[0]
    s0 = float(runner.problem.parameters([q])[0])
    stops = [float(v[0]) for v in spec.values]
    base = abs(s0) or max(abs(v - s0) for v in stops) or 1.0  # s2 = 1.01 s1 (l. 1198)
    return continuation(runner, spec, lambda s: {q: s}, s0, stops, spec.first_step * base, homotopy=False)


def multidimensional_sweep(runner: PointRunner, spec: SweepSpec, registry: Registry) -> tuple[str, str]:
    """S = S1 + l_s (S2 - S1), eq. (135), l_s from 0 to 1."""
    names = list(spec.quantities)
    S1 = runner.problem.parameters(names)
    S2 = np.array(spec.values[0], dtype=float)

    def path(ls):
        return dict(zip(names, map(float, S2 if ls >= 1.0 else S1 + ls * (S2 - S1))))

    return continuation(runner, spec, path, 0.0, list(spec.print_at), spec.first_step, homotopy=True)


def continuation(runner: PointRunner, spec: SweepSpec, path, t0: float, stops, first_step: float,
                 homotopy: bool, start=None, min_step: float = 0.0) -> tuple[str, str]:
    """Step the parameter t from ``t0`` through each of ``stops``; ``path(t)`` gives the
    quantities to set. ``start`` = (X, point) of a solution at t0 already known; otherwise the
    problem at t0 is solved first from the case's X. A step shorter than ``min_step`` (in t)
    ends the continuation not converged: the path has met a fold, where the solutions turn
    back, or crawls toward one.

    Step control (l. 1202): after a point solved from a starting error tau with an
    extrapolation whose error is ~dt**p, the next step is dt (ERRBAR / tau)**(1/p), at most
    ``max_growth`` times the last (a step that would end within a quarter step of the next
    requested value goes to the value); a step whose starting error exceeds ``max_error`` is
    cut to dt (ERRBAR / tau)**(1/p) (between 0.1 and 0.5 of it), one whose iteration falters
    to half.
    """
    def meta(t, printed):
        return {"homotopy": t if homotopy else None, "printed": printed}

    if start is None:
        runner.start(path(t0), first=True)
        pt = runner.keep(runner.finish(runner.problem.x0(), **meta(t0, t0 in stops)))
        if not pt.converged:
            return "not-converged", f"the start problem did not converge ({pt.message}); nothing swept"
        start = (runner.solution_x(pt), pt)
    ts, xs = [t0], [start[0]]
    t, dt = t0, first_step
    for stop in stops:
        cutbacks = 0
        while t != stop:
            planned = math.copysign(abs(dt), stop - t)
            t_new = t + planned
            # at or past the value, or within a quarter step of it: go to the value
            clipped = (t_new - stop) * planned >= -0.25 * planned * planned
            if clipped:
                t_new = stop
            if abs(t_new - t) < min_step:
                return "not-converged", (f"sweep stopped at {_where(path(t), t, homotopy)}: the step fell below "
                                         f"{min_step:g}; the {len(ts)} points before are kept")
            x_est, p = extrapolate(ts, xs, t_new, spec.fit_order, spec.fit_points)
            runner.start(path(t_new))
            tau = runner.probe(x_est)
            pt = runner.finish(x_est, **meta(t_new, clipped)) if tau <= spec.max_error else None
            if pt is None or not pt.converged:
                cutbacks += 1
                where = _where(path(t_new), t_new, homotopy)
                if pt is None:
                    reason = f"starting error {tau:.4g} > {spec.max_error:g}"
                    ratio = (spec.target_error / tau) ** (1.0 / p) if math.isfinite(tau) else 0.0
                    factor = min(0.5, max(0.1, ratio))
                else:
                    reason, factor = f"level 1 did not converge ({pt.message})", 0.5
                if cutbacks > spec.max_cutbacks:
                    return "not-converged", (f"sweep stopped at {where}: {reason} after {spec.max_cutbacks} "
                                             f"step cutbacks; the {len(ts)} points before are kept")
                dt = (t_new - t) * factor
                runner.note(f"SWEEP: {where}: {reason}; step cut back to {_step(path, t, dt, homotopy)}")
                continue
            runner.keep(pt)
            step = abs(t_new - t)
            growth = min(spec.max_growth, max(0.25, (spec.target_error / max(tau, 1e-12)) ** (1.0 / p)))
            dt = max(growth * step, abs(planned) if clipped else 0.0)
            ts.append(t_new)
            xs.append(runner.solution_x(pt))
            t, cutbacks = t_new, 0
    n = len(sweep_points(runner))
    return "converged", f"{n} points, every requested value reached"


def _where(values: dict, t: float, homotopy: bool) -> str:
    return f"l_s = {t:.6g}" if homotopy else parameters_text(values)


def _step(path, t: float, dt: float, homotopy: bool) -> str:
    """A step of the sweep parameter in display units (l_s is a pure number)."""
    if homotopy:
        return f"{abs(dt):.4g} in l_s"
    (name, _), = path(t).items()
    return f"{g(shown(name, abs(dt)))}{unit_suffix(name)}"
