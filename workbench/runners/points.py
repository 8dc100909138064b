"""Points of level 2, sweeps and grids: one level-1 problem re-solved at many parameter values.

:class:`PointRunner` holds the case's flight model, its :class:`~.level1.Level1Problem` and
solver plugin, and turns each re-solution into a :class:`~.result.SweepPoint`:
:meth:`PointRunner.start` sets the point's inputs or targets, :meth:`PointRunner.probe` flies
the starting estimate (its level-1 error tau, eq. (93), is what the automatic sweep and
level 2 judge a step by, l. 1153, 1202), :meth:`PointRunner.finish` runs the solver from it
(the probe is the solver's first trajectory, not flown twice).

:func:`extrapolate` estimates X (or Z) at a new value of the sweep parameter from previous
solutions: linear through the last two (l. 1196), or a least-squares polynomial of order
MORDER through the last MAXPTS (l. 1204-1208).
"""

from __future__ import annotations

import math

import numpy as np

from .level1 import build, result_of, solve
from .result import Result, SweepNote, SweepPoint


def extrapolate(ts, xs, t: float, order: int = 1, points: int = 2) -> tuple[np.ndarray, int]:
    """X at ``t`` from solutions X_k at t_k (oldest first).

    A least-squares polynomial of order ``order`` (MORDER) through the last ``points``
    (MAXPTS) solutions, evaluated at t; with one solution (or order 0) that solution. Returns
    (estimate, p): p = polynomial order + 1 is the order of the estimate's error in the step
    (an error ~ dt**p), which the automatic sweep uses to size the next step.
    """
    T = np.asarray(ts, dtype=float)
    X = np.asarray(xs, dtype=float)
    keep = np.r_[T[:-1] != T[-1], True]  # a repeated t: the latest solution only
    T, X = T[keep][-points:], X[keep][-points:]
    n = min(order, len(T) - 1)
    if n <= 0:
        return X[-1].copy(), 1
    h = T[-1] - T[-2]
    V = np.vander((T - T[-1]) / h, n + 1)
    coef = np.linalg.lstsq(V, X.reshape(len(T), -1), rcond=None)[0]
    est = np.vander(np.array([(t - T[-1]) / h]), n + 1) @ coef
    return est[0].reshape(X.shape[1:]), n + 1


def default_falter(n: int) -> int:
    """Runs (one-line records) a point's level-1 iteration may use before it counts as
    faltering (the automatic sweep then shortens its step, l. 1202)."""
    return max(10, 2 * (n + 1))


class PointRunner:
    """A case's level-1 problem re-solved at point after point (sweeps, grids, level 2).

    ``criterion`` is the C(IBB) of the YIELDS lines (l. 1616); ``falter`` the runs a
    point of a sweep step or a change of Z may use (None: :func:`default_falter`); a start
    problem, which nothing can replace, iterates up to MAXNUM unless ``falter`` is given.
    Every trajectory of every point counts against one MAXNUM (``maxnum``, default
    ``level1.maxnum``), as in NBODY (l. 1521).
    """

    def __init__(self, case, registry, observer=None, should_stop=None, criterion: str = "payload_ratio",
                 falter: int | None = None, maxnum: int | None = None):
        self.case = case
        self.model, self.problem, self.solver = build(case, registry, observer, should_stop, maxnum)
        self.observer = observer
        self.criterion = criterion
        self.falter = falter or default_falter(len(self.problem.names))
        self.start_falter = falter  # None: a start problem has only MAXNUM
        self.points: list[SweepPoint] = []
        self.first = None  # the first evaluation of the whole run
        self._label: dict = {}
        self._rec0 = 0

    # -- one point ---------------------------------------------------------------------
    def start(self, values: dict, label: dict | None = None, first: bool = False) -> None:
        """Set the point's quantities (SI by name) and start its bookkeeping; ``label`` is what
        the point reports as its parameters (default ``values``); ``first``: a start problem."""
        self.problem.set_parameters(values)
        self.problem.begin_point(self.start_falter if first else self.falter)
        self._label = dict(values if label is None else label)
        self._rec0 = len(self.problem.records)

    def probe(self, x) -> float:
        """Fly the starting estimate (with G where it is integrated, so the solver reuses it):
        the point's initial level-1 error tau."""
        ev = self.problem.evaluate(x, partials=self.problem.integrated, flag="N")
        if self.first is None:
            self.first = ev
        return ev.tau

    def finish(self, x0, kind: str = "point", **meta) -> SweepPoint:
        """Solve level 1 from ``x0`` and describe the point (not yet kept: see :meth:`keep`)."""
        status, message = solve(self.problem, self.solver, x0)
        if self.first is None:
            self.first = self.problem.first
        return self.describe(status, message, kind, **meta)

    def describe(self, status: str, message: str, kind: str = "point", **meta) -> SweepPoint:
        p = self.problem
        best, first = p.best, p.first
        pt = SweepPoint(index=len(self.points), kind=kind, parameters=dict(self._label), status=status,
                        message=message, start_error=first.tau if first else math.nan,
                        runs=len(p.records) - self._rec0, trajectories=p.point_trajectories(),
                        targets=dict(zip(p.outputs, map(float, p.targets))), criterion=self.criterion, **meta)
        if best is not None and status == "converged":
            f = best.flight
            pt.solution = dict(zip(p.names, map(float, best.x)))
            pt.achieved, pt.targets = p.reported(best)
            pt.value = f.value(self.criterion)
            pt.payload_ratio, pt.delta_v, pt.final_mass = f.payload_ratio, f.delta_v, f.final_mass
            pt.flight = f
            pt.evaluation = best
        return pt

    def keep(self, pt: SweepPoint) -> SweepPoint:
        """Add a point to the results and report it (its YIELDS line)."""
        pt.index = len(self.points)
        self.points.append(pt)
        self.emit(pt)
        return pt

    def emit(self, event) -> None:
        if self.observer:
            self.observer(event)

    def note(self, text: str) -> None:
        self.emit(SweepNote(text))

    def solution_x(self, pt: SweepPoint) -> np.ndarray:
        """The level-1 solution X of a point as an array (the problem's variable order)."""
        return np.array([pt.solution[n] for n in self.problem.names], dtype=float)

    def reset(self) -> None:
        """Forget counts and records (a worker process between grid points)."""
        p = self.problem
        p.trajectories = p.rhs_evaluations = p.steps = 0
        p.records = []
        p.first = p.best = None
        self.points = []
        self.first = None


def points_result(runner: PointRunner, case, mode: str, status: str, message: str, t0: float,
                  best: SweepPoint | None, keep_best: bool = True) -> Result:
    """The results contract of a run of points: the trajectory, solution (X and Z), achieved
    Y and criterion of ``best`` (level 2's optimum, a sweep's last point); every point in
    ``points``. Without a solved point (the start failed, or was interrupted) the best
    trajectory of the latest point is kept, as level 1 keeps its best (``keep_best``
    False: none, for a grid, whose points are independent)."""
    fallback = best is None or best.evaluation is None
    result = result_of(runner.problem, case, mode, status, message, t0,
                       best=None if fallback else best.evaluation, first=runner.first)
    if fallback:
        if not keep_best or runner.problem.best is None:
            result.final_flight = None
            result.solution, result.achieved = {}, {}
    else:
        result.solution = dict(best.solution)
        result.achieved = dict(best.achieved)
        result.targets = dict(best.targets)
        result.criterion = {"name": best.criterion, "value": best.value}
    result.points = list(runner.points)
    return result
