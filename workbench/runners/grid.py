"""Grids (beyond NBODY): every combination of axis values (e.g. Isp x flight time) solved as
an independent point, in a local process pool by default.

Each point is warm-started from a converged neighbour: the points form a tree rooted at the
grid point nearest the case's own values, each point's parent one step closer to the root
along the first axis where they differ. A point starts from its parent's solution, or from
the linear extrapolation through its grandparent and parent when the three lie on one axis
(as the manual sweep's third point, l. 1196); from its nearest converged ancestor when the
parent failed; from the case's own X at the root. A start whose level-1 error exceeds
``max_error`` is carried there from the ancestor by the multidimensional continuation of
eq. (135) (step control as in the automatic sweep), as is one whose iteration falters.
The start of every point depends only on its ancestors, so the results do not depend on
the number of workers or on the order in which they finish. Workers are forked on Linux
(:data:`START_METHOD`), spawned elsewhere (the case is pickled to them).

Each point has its own MAXNUM (``level1.maxnum``, or ``level2.maxnum``). Progress is reported
per point (:class:`~.result.SweepPoint` events with ``progress``); the one-line records of
all points are in the result, in grid order.

A point whose solver or integrator raises is a ``failed`` point and the grid goes on. A worker
that dies (killed, out of memory) breaks the pool: the grid ends ``failed`` with a message
naming the worker and the point, and every point solved before is kept. Workers ignore
Ctrl-C (the parent stops the grid and lets the points being solved finish; a second Ctrl-C
kills them), end on SIGTERM or SIGHUP, and die with the parent.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import signal
import sys
import time
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

import numpy as np

from ..case.model import Case
from ..registry import Registry, default_registry
from .faults import NUMERICAL_FAULTS, PluginFault, fault_text
from .level1 import IDLE_LIMIT, BudgetExhausted, Cancelled, Stalled
from .level2 import optimizer_of
from .points import extrapolate, points_result
from .result import Result, SweepPoint
from .sweep import continuation, make_runner, solve_point, z_names
from .workers import become_worker


@dataclass
class _Task:
    """What a worker needs to solve one grid point."""

    index: tuple
    values: dict  # SI
    x: np.ndarray  # starting X
    z: np.ndarray | None  # starting Z (level 2)
    base_values: dict  # where the continuation starts if the start is too far off
    base_x: np.ndarray
    base_solved: bool  # False: the base is the case itself, solved first if needed


def grid_plan(shape: tuple, root: tuple) -> tuple[list[tuple], dict]:
    """The points in breadth-first order from ``root`` and each point's parent (one step
    toward the root along the first axis where it differs from the root)."""
    parent = {}
    for idx in np.ndindex(*shape):
        for axis, (i, r) in enumerate(zip(idx, root)):
            if i != r:
                parent[idx] = idx[:axis] + (i - 1 if i > r else i + 1,) + idx[axis + 1:]
                break
        else:
            parent[idx] = None
    order = sorted(parent, key=lambda idx: (sum(abs(i - r) for i, r in zip(idx, root)), idx))
    return order, parent


def run_grid(case: Case, registry: Registry, observer=None, should_stop=None) -> Result:
    """Solve every point of the case's grid (``sweep.scheme: grid``)."""
    t0 = time.perf_counter()
    spec = case.sweep
    should_stop = should_stop or (lambda: False)
    names = list(spec.quantities)
    axes = [np.asarray(v, dtype=float) for v in spec.values]
    shape = tuple(len(a) for a in axes)
    runner = make_runner(case, registry)  # in this process: own values, counts, inline points
    own = runner.problem.parameters(names)
    root = tuple(int(np.argmin(np.abs(a - v))) for a, v in zip(axes, own))
    order, parent = grid_plan(shape, root)
    children = {idx: [c for c in order if parent[c] == idx] for idx in order}
    zn = z_names(case)
    start = {"values": dict(zip(names, map(float, own))), "x": runner.problem.x0(),
             "z": runner.problem.parameters(zn) if zn else None}
    done: dict[tuple, SweepPoint] = {}

    def values_of(idx):
        return {n: float(a[i]) for n, a, i in zip(names, axes, idx)}

    def task_of(idx) -> _Task:
        chain, p = [], parent[idx]
        while p is not None:
            chain.append(p)
            p = parent[p]
        base = next((done[a] for a in chain if done[a].converged), None)
        if base is None:
            return _Task(idx, values_of(idx), start["x"], start["z"], start["values"], start["x"], False)
        bx = runner.solution_x(base)
        bz = np.array([base.solution[n] for n in zn]) if zn else None
        x, z = bx, bz
        g = parent.get(chain[0]) if base is done[chain[0]] else None
        if g is not None and done[g].converged:
            axis = _line_axis(g, chain[0], idx)
            if axis is not None:
                s = [axes[axis][k[axis]] for k in (g, chain[0], idx)]
                x = extrapolate(s[:2], [runner.solution_x(done[g]), bx], s[2])[0]
                if zn:
                    z = extrapolate(s[:2], [np.array([done[g].solution[n] for n in zn]), bz], s[2])[0]
        return _Task(idx, values_of(idx), x, z, dict(base.parameters), bx, True)

    workers = min(spec.workers or os.cpu_count() or 1, len(order))
    status, message = "converged", ""
    executor = _Inline(runner, registry, should_stop) if workers <= 1 else _pool(case, registry, workers)
    try:
        futures: dict[Future, tuple] = {}
        # the pool's workers as last seen: a broken pool may drop its own table before the
        # error reaches us, and the dead worker's exit code is what the message names
        seen: dict = {}

        def submit(idx):
            try:
                futures[executor.submit(_solve_task, executor.token, task_of(idx))] = idx
            except BrokenProcessPool as exc:  # a worker died since the last result came back
                raise _WorkerDied(_dead_workers(executor, seen)) from exc
            seen.update(getattr(executor, "_processes", None) or {})

        def collect(f):
            idx = futures.pop(f)
            try:
                pt = f.result()
            except BrokenProcessPool as exc:
                raise _WorkerDied(_dead_workers(executor, seen)) from exc
            except (Cancelled, KeyboardInterrupt):
                raise
            except Exception as exc:  # noqa: BLE001 - the point failed; the grid goes on
                pt = SweepPoint(0, "point", values_of(idx), "failed", f"the point raised {fault_text(exc)}")
                pt.grid_index = idx
            done[idx] = pt
            pt.progress = (len(done), len(order))
            if observer:
                observer(pt)
            return idx

        submit(root)
        while futures:
            finished, _ = wait(list(futures), timeout=0.2, return_when=FIRST_COMPLETED)
            for f in sorted(finished, key=lambda f: order.index(futures[f])):
                for c in children[collect(f)]:
                    submit(c)
            if futures and should_stop():
                running = [f for f in futures if not f.cancel()]
                for f in running:  # points already being solved are finished and kept
                    collect(f)
                raise Cancelled()
    except Cancelled:
        status, message = "cancelled", f"cancelled; the {len(done)} points solved are kept"
    except BudgetExhausted:
        status, message = "not-converged", "MAXNUM reached"
    except _WorkerDied as dead:
        for f in [f for f in futures if f.done() and not f.cancelled() and f.exception() is None]:
            try:
                collect(f)  # results that came back before the pool broke
            except _WorkerDied:
                pass
        status, message = "failed", (f"{dead.text}; the grid ended there: the {len(done)} points solved "
                                     f"are kept, {len(order) - len(done)} not solved")
    except NUMERICAL_FAULTS as exc:  # e.g. extrapolating a start from a non-finite solution
        status, message = "failed", (f"the grid stopped on a numerical fault ({fault_text(exc)}); "
                                     f"the {len(done)} points solved are kept")
    except BaseException:  # a second Ctrl-C: stop the workers at once, not after their points
        executor.shutdown(kill=True)
        raise
    finally:
        executor.shutdown()
    return _result(runner, case, spec, order, done, status, message, t0, shape)


class _WorkerDied(Exception):
    """A worker process of the pool died (killed, out of memory, a crash in compiled code);
    every point not yet returned is lost with the pool."""

    def __init__(self, text):
        super().__init__(text)
        self.text = text


def _dead_workers(executor, seen=None) -> str:
    """Which workers died and how, as far as the pool tells (its process table is private;
    ``seen`` holds the workers of earlier looks at it)."""
    table = dict(seen or {})
    table.update(getattr(executor, "_processes", None) or {})
    codes = [(pid, p.exitcode) for pid, p in table.items() if p.exitcode not in (None, 0)]
    if not codes:
        return "a worker process died"
    # a broken pool terminates (SIGTERM) the workers still alive: they are not the cause
    first = [(pid, code) for pid, code in codes if code != -signal.SIGTERM]
    codes = first or codes
    parts = []
    for pid, code in codes:
        how = f"killed by {signal.Signals(-code).name}" if code < 0 and -code in signal.valid_signals() \
            else f"exit status {code}"
        parts.append(f"pid {pid}, {how}")
    return f"a worker process died ({'; '.join(parts)})"


def _line_axis(g, p, c):
    """The axis along which g, p, c lie in a row (g -> p -> c), else None."""
    d1 = [k for k in range(len(c)) if g[k] != p[k]]
    d2 = [k for k in range(len(c)) if p[k] != c[k]]
    return d1[0] if len(d1) == 1 and d1 == d2 and (p[d1[0]] - g[d1[0]]) * (c[d1[0]] - p[d1[0]]) > 0 else None


def _result(runner, case, spec, order, done, status, message, t0, shape) -> Result:
    flat = sorted(done, key=lambda idx: np.ravel_multi_index(idx, shape))
    points, records = [], []
    trajectories = rhs = steps = 0
    for idx in flat:
        pt = done[idx]
        pt.index = int(np.ravel_multi_index(idx, shape))
        for rec in pt.records:
            rec.run = len(records) + 1
            records.append(rec)
        trajectories += pt.trajectories
        rhs += pt.rhs_evaluations
        steps += pt.steps
        points.append(pt)
    runner.points = points
    ok = sum(p.converged for p in points)
    if status == "converged" and ok < len(order):
        status = "not-converged"
    message = message or f"{ok} of {len(order)} points converged"
    p = runner.problem
    p.records, p.trajectories, p.rhs_evaluations, p.steps = records, trajectories, rhs, steps
    runner.first = None
    result = points_result(runner, case, "sweep", status, message, t0, None, keep_best=False)
    result.first_flight = None
    result.sweep = {"scheme": "grid", "quantities": list(spec.quantities), "criterion": spec.criterion,
                    "shape": list(shape), "points": len(order), "solved_points": len(points),
                    "converged_points": ok}
    return result


# --- executing a point, here or in a worker process ------------------------------------------
_WORKER = {}


def _solve_task(token, task: _Task) -> SweepPoint:
    runner, optimizer = _WORKER[token]
    runner.reset()
    case, spec = runner.case, runner.case.sweep
    tau0 = math.nan
    try:
        if case.level2 is None:
            runner.start(task.values, first=not task.base_solved)
            tau0 = runner.probe(task.x)
            pt = runner.finish(task.x) if tau0 <= spec.max_error else None
            if pt is None or (not pt.converged and task.base_solved):  # too far, or faltered
                pt = _continue(runner, spec, task)
        else:
            pt = solve_point(runner, task.values, task.x, task.z, optimizer)
    except BudgetExhausted:
        pt = SweepPoint(0, "point", dict(task.values), "not-converged",
                        f"MAXNUM = {runner.problem.spec.maxnum} trajectories reached at this point")
    except Stalled:
        pt = SweepPoint(0, "point", dict(task.values), "not-converged",
                        f"the point stalled: {IDLE_LIMIT} steps without a new trajectory")
    except PluginFault as exc:
        pt = SweepPoint(0, "point", dict(task.values), "failed", str(exc))
    except NUMERICAL_FAULTS as exc:  # outside the solver (the extrapolation of a continuation)
        pt = SweepPoint(0, "point", dict(task.values), "failed", f"numerical fault ({fault_text(exc)})")
    p = runner.problem
    pt.parameters, pt.homotopy, pt.printed, pt.grid_index = dict(task.values), None, False, tuple(task.index)
    pt.start_error = tau0 if math.isfinite(tau0) else pt.start_error
    pt.records, pt.runs, pt.trajectories = list(p.records), len(p.records), p.trajectories
    pt.rhs_evaluations, pt.steps = p.rhs_evaluations, p.steps
    return pt


def _continue(runner, spec, task: _Task) -> SweepPoint:
    """Carry the solution from the task's base to its point along eq. (135)."""
    names = list(task.values)
    B = np.array([task.base_values[n] for n in names])
    V = np.array([task.values[n] for n in names])
    base_x = task.base_x
    if not task.base_solved:
        runner.start(task.base_values, first=True)
        pt0 = runner.finish(base_x)
        if not pt0.converged:
            return SweepPoint(0, "point", dict(task.values), "not-converged",
                              f"the case's own problem did not converge ({pt0.message})")
        base_x = runner.solution_x(pt0)

    def path(ls):
        return dict(zip(names, map(float, V if ls >= 1.0 else B + ls * (V - B))))

    status, message = continuation(runner, spec, path, 0.0, [1.0], 0.5, homotopy=True, start=(base_x, None))
    last = runner.points[-1] if runner.points else None
    if status == "converged" and last is not None:
        return last
    return SweepPoint(0, "point", dict(task.values), "not-converged", message)


class _Inline:
    """Points solved in this process, in the order submitted (workers: 1)."""

    token = "inline"

    def __init__(self, runner, registry, should_stop):
        runner.problem.should_stop = should_stop
        optimizer = optimizer_of(registry, runner.case.level2) if runner.case.level2 else None
        _WORKER[self.token] = (runner, optimizer)

    def submit(self, fn, *args):
        f = Future()
        try:
            f.set_result(fn(*args))
        except Cancelled:
            raise
        except BaseException as exc:  # noqa: BLE001 - delivered through the future, as a pool would
            f.set_exception(exc)
        return f

    def shutdown(self, kill=False):
        _WORKER.pop(self.token, None)


class _Pool(ProcessPoolExecutor):
    token = "pool"

    def shutdown(self, wait=True, kill=False, **kw):
        """Cancel the points not started; ``kill``: end the workers now (a second Ctrl-C)
        instead of letting them finish their points."""
        if kill:
            for proc in list(dict(getattr(self, "_processes", None) or {}).values()):
                if proc.is_alive():
                    proc.kill()
        super().shutdown(wait=wait, cancel_futures=True)


# the pool's start method: "fork" on Linux shares the compiled kernels with the workers;
# elsewhere ("spawn") each worker imports the workbench and loads the kernels' disk cache
START_METHOD = "fork" if sys.platform.startswith("linux") else "spawn"


def _pool(case: Case, registry: Registry, workers: int) -> _Pool:
    method = START_METHOD
    reg = None if registry is default_registry() else registry
    return _Pool(max_workers=workers, mp_context=multiprocessing.get_context(method),
                 initializer=_init_worker, initargs=(case, reg, os.getpid()))


def _init_worker(case: Case, registry: Registry | None, parent: int) -> None:
    become_worker(parent)
    registry = registry or default_registry()
    runner = make_runner(case, registry)
    optimizer = optimizer_of(registry, case.level2) if case.level2 else None
    _WORKER[_Pool.token] = (runner, optimizer)
