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
the number of workers, on the executor or on the order in which they finish.

The points run on a study executor: a local process pool by default (``sweep.workers``
processes, forked on Linux (:data:`START_METHOD`), spawned elsewhere), any
``concurrent.futures.Executor`` given to :func:`run_grid` (a ``dask.distributed`` client's
``get_executor()``), or the Dask cluster whose scheduler address ``sweep.executor`` names
(:mod:`workbench.executors`). Each point is the pure function :func:`solve_grid_point` of two
picklable arguments, the :class:`GridJob` (the case, a registry that is not the installed
one, the plugins the parent has) and the point's :class:`_Task`; the flight model, the
level-1 problem and the compiled dynamics are built once per worker process (and thread)
and cached there, keyed by the job's token. A worker checks that it has the parent's
plugins before it solves anything.

Each point has its own MAXNUM (``level1.maxnum``, or ``level2.maxnum``). Progress is reported
per point (:class:`~.result.SweepPoint` events with ``progress``); the one-line records of
all points are in the result, in grid order.

A point whose solver or integrator raises is a ``failed`` point and the grid goes on. A worker
of the local pool that dies (killed, out of memory) breaks the pool: the grid ends ``failed``
with a message naming the worker, and every point solved before is kept. On a Dask cluster
the scheduler re-runs the points of a dead worker on another one (``allowed-failures``
times), and the result's message names the workers that left the cluster during the grid; a
point the scheduler gives up on is a ``failed`` point naming the dead workers. Workers ignore
Ctrl-C (the parent stops the grid and lets the points being solved finish; a second Ctrl-C
kills them), end on SIGTERM or SIGHUP, and die with the parent.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import signal
import sys
import threading
import time
import uuid
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

import numpy as np

from ..case.model import Case
from ..registry import KINDS, Registry, default_registry
from .faults import NUMERICAL_FAULTS, PluginFault, fault_text
from .level1 import IDLE_LIMIT, BudgetExhausted, Cancelled, Stalled
from .level2 import optimizer_of
from .points import extrapolate, points_result
from .result import Result, SweepNote, SweepPoint
from .sweep import continuation, make_runner, solve_point, z_names
from .workers import become_worker


@dataclass(frozen=True)
class GridJob:
    """What every point of one grid shares (picklable): sent with each point, built once per
    worker process and thread (:func:`_built`)."""

    token: str  # names this grid in the workers' caches
    case: Case
    registry: Registry | None = None  # None: the installed plugins (what the workers load)
    plugins: tuple = ()  # (kind, names) of the parent's registry: a worker must have the same
    parent: int | None = None  # the local pool's parent process (its workers set themselves up)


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


def points_plan(points: list[dict], own: dict, scale: dict) -> tuple[list[tuple], dict]:
    """A study of a list of points (SI by quantity): the tree of warm starts. The root is the
    point nearest the case's own values, and each point's parent its neighbour in the
    minimum spanning tree grown from there (Prim's algorithm; distances in units of each
    quantity's ``scale``, ties to the lower index): a start depends on the points alone."""
    names = list(own)
    P = np.array([[p.get(n, own[n]) / scale[n] for n in names] for p in points], dtype=float).reshape(len(points), -1)
    o = np.array([own[n] / scale[n] for n in names], dtype=float)
    root = int(np.argmin(np.linalg.norm(P - o, axis=1))) if len(points) else 0
    parent = {(root,): None}
    order = [(root,)]
    best = np.linalg.norm(P - P[root], axis=1)
    link = np.full(len(points), root)
    inside = np.zeros(len(points), bool)
    inside[root] = True
    while len(order) < len(points):
        k = int(np.argmin(np.where(inside, np.inf, best)))
        inside[k] = True
        parent[(k,)] = (int(link[k]),)
        order.append((k,))
        d = np.linalg.norm(P - P[k], axis=1)
        closer = ~inside & (d < best)
        best[closer], link[closer] = d[closer], k
    return order, parent


def run_grid(case: Case, registry: Registry, observer=None, should_stop=None,
             executor: Executor | None = None, points: list[dict] | None = None) -> Result:
    """Solve every point of the case's grid (``sweep.scheme: grid``), or every one of
    ``points`` (SI values by quantity; a quantity a point leaves out keeps the case's value),
    on ``executor`` (default: what ``sweep.executor`` and ``sweep.workers`` say)."""
    t0 = time.perf_counter()
    spec = case.sweep
    should_stop = should_stop or (lambda: False)
    runner = make_runner(case, registry)  # in this process: own values, counts, inline points
    if points is None:
        names = list(spec.quantities)
        axes = [np.asarray(v, dtype=float) for v in spec.values]
        shape = tuple(len(a) for a in axes)
        own = runner.problem.parameters(names)
        root = tuple(int(np.argmin(np.abs(a - v))) for a, v in zip(axes, own))
        order, parent = grid_plan(shape, root)

        def values_of(idx):
            return {n: float(a[i]) for n, a, i in zip(names, axes, idx)}
    else:
        names = list(dict.fromkeys(n for p in points for n in p))
        axes = None
        shape = (len(points),)
        own = runner.problem.parameters(names)
        scale = {n: max(np.ptp([p.get(n, v) for p in points] + [v]), abs(v), 1e-300) for n, v in zip(names, own)}
        order, parent = points_plan(points, dict(zip(names, map(float, own))), scale)

        def values_of(idx):
            return {n: float(points[idx[0]].get(n, v)) for n, v in zip(names, own)}
    children = {idx: [c for c in order if parent[c] == idx] for idx in order}
    zn = z_names(case)
    start = {"values": dict(zip(names, map(float, own))), "x": runner.problem.x0(),
             "z": runner.problem.parameters(zn) if zn else None}
    done: dict[tuple, SweepPoint] = {}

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
        g = parent.get(chain[0]) if base is done[chain[0]] and axes is not None else None
        if g is not None and done[g].converged:
            axis = _line_axis(g, chain[0], idx)
            if axis is not None:
                s = [axes[axis][k[axis]] for k in (g, chain[0], idx)]
                x = extrapolate(s[:2], [runner.solution_x(done[g]), bx], s[2])[0]
                if zn:
                    z = extrapolate(s[:2], [np.array([done[g].solution[n] for n in zn]), bz], s[2])[0]
        return _Task(idx, values_of(idx), x, z, dict(base.parameters), bx, True)

    job = GridJob(uuid.uuid4().hex, case, None if registry is default_registry() else registry,
                  plugin_names(registry))
    status, message = "converged", ""
    executor, closer = _executor_of(executor, spec, len(order), job, runner, registry, should_stop)
    workers_at_start, lost = dask_workers(executor), []
    if isinstance(executor, _Pool):
        job = GridJob(job.token, job.case, job.registry, job.plugins, os.getpid())
    try:
        futures: dict[Future, tuple] = {}
        # the pool's workers as last seen: a broken pool may drop its own table before the
        # error reaches us, and the dead worker's exit code is what the message names
        seen: dict = {}

        def submit(idx):
            try:
                futures[executor.submit(solve_grid_point, job, task_of(idx))] = idx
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
                pt = SweepPoint(0, "point", values_of(idx), "failed", _point_failure(exc))
                pt.grid_index = idx
            done[idx] = pt
            pt.progress = (len(done), len(order))
            if observer:
                observer(pt)
            return idx

        submit(order[0])  # the root of the tree of warm starts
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
        if isinstance(executor, _Pool):
            executor.shutdown(kill=True)
        raise
    else:
        lost = sorted(workers_at_start - dask_workers(executor)) if workers_at_start else []
    finally:
        closer()
    result = _result(runner, case, spec, order, done, status, message, t0, shape)
    if lost:  # the scheduler re-ran their points elsewhere (or failed them: KilledWorker)
        note = (f"{len(lost)} Dask worker(s) left the cluster during the grid ({', '.join(lost)}); "
                "the scheduler re-ran the points they held")
        result.message = f"{result.message}; {note}"
        if observer:
            observer(SweepNote(f"GRID: {note}"))
    if points is not None:
        result.sweep.update(scheme="points", quantities=names)
    return result


def dask_workers(executor) -> set:
    """The addresses of the workers of a Dask client's executor (empty for other executors)."""
    client = getattr(executor, "_client", None)
    if client is None or not hasattr(client, "scheduler_info"):
        return set()
    try:
        return set(client.scheduler_info().get("workers", {}))
    except Exception:  # noqa: BLE001 - a cluster that does not answer: nothing to compare
        return set()


def plugin_names(registry: Registry) -> tuple:
    """(kind, names) of every plugin kind of ``registry``: what a worker must have too."""
    return tuple((kind, tuple(registry.names(kind))) for kind in KINDS)


def _point_failure(exc: BaseException) -> str:
    """Why a point came back with an exception instead of a result."""
    if type(exc).__name__ == "KilledWorker":  # dask.distributed gave up re-running it
        return f"the Dask workers solving it died ({exc}); the point is not solved"
    return f"the point raised {fault_text(exc)}"


def _executor_of(executor, spec, n_points, job, runner, registry, should_stop):
    """(executor, close it) for the grid: the one given (left open), the Dask cluster that
    ``sweep.executor`` names, or the local pool of ``sweep.workers`` (inline for 1)."""
    if executor is not None:
        return executor, lambda: None
    address = getattr(spec, "executor", None)
    if address and address != "processes":
        from ..executors import dask_executor

        return dask_executor(address)
    workers = min(spec.workers or os.cpu_count() or 1, n_points)
    if workers <= 1:
        pool = _Inline(job, runner, registry, should_stop)
    else:
        pool = _pool(workers)
    return pool, pool.shutdown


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
    # the pool may report itself broken before the dead worker is reaped (its exit code not
    # yet known, seen under load): give the workers a moment, at most a second in all
    deadline = time.monotonic() + 1.0
    for p in table.values():
        if p.exitcode is None and time.monotonic() < deadline:
            p.join(max(0.0, min(0.2, deadline - time.monotonic())))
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
# (job token, thread) -> (runner, optimizer): built once per grid in each worker process and
# thread (a Dask worker may run points in several threads; a runner is not shared by two)
_BUILT: dict[tuple, tuple] = {}
_KEEP = 8  # grids remembered per process (a long-lived Dask worker serves many)


def _built(job: GridJob) -> tuple:
    key = (job.token, threading.get_ident())
    got = _BUILT.get(key)
    if got is None:
        registry = job.registry or default_registry()
        if job.plugins:
            missing = [f"{kind} {name}" for kind, names in job.plugins for name in names
                       if name not in registry.names(kind)]
            if missing:
                raise PluginFault(f"the worker on {os.uname().nodename} (pid {os.getpid()}) lacks plugins "
                                  f"the study uses: {', '.join(missing)}; install the same packages there")
        runner = make_runner(job.case, registry)
        optimizer = optimizer_of(registry, job.case.level2) if job.case.level2 else None
        while len(_BUILT) >= _KEEP:
            _BUILT.pop(next(iter(_BUILT)))
        got = _BUILT[key] = (runner, optimizer)
    return got


def solve_grid_point(job: GridJob, task: _Task) -> SweepPoint:
    """Solve one point (a pure function of its picklable arguments, on any executor)."""
    if job.parent is not None:
        become_worker(job.parent)
    runner, optimizer = _built(job)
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
    """Points solved in this process, in the order submitted (workers: 1), by the grid's own
    runner (which sees the stop request)."""

    def __init__(self, job, runner, registry, should_stop):
        runner.problem.should_stop = should_stop
        optimizer = optimizer_of(registry, runner.case.level2) if runner.case.level2 else None
        self.key = (job.token, threading.get_ident())
        _BUILT[self.key] = (runner, optimizer)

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
        _BUILT.pop(self.key, None)


class _Pool(ProcessPoolExecutor):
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


def _pool(workers: int) -> _Pool:
    """The local pool. Its initializer only sets the processes up as workers (signals, dying
    with the parent: an idle worker must too); the points carry everything they need."""
    return _Pool(max_workers=workers, mp_context=multiprocessing.get_context(START_METHOD),
                 initializer=become_worker, initargs=(os.getpid(),))
