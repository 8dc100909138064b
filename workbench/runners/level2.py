"""Level 2: extremize a criterion Gamma over parameters Z, re-solving level 1 at every Z
(TN D-7543, l. 1139-1181, 1514-1522).

:class:`Level2Problem` is the function optimizer plugins (entry-point group
``workbench.optimizers``) drive: Z (any input quantities or level-1 targets, SI) -> Gamma
(any output quantity, default ``payload_ratio``, NBODY's IBB = 437). Each evaluation

1. estimates the level-1 solution X(Z) by linear extrapolation (l. 1153): from the nearest
   Z solved so far along a secant matrix dX/dZ, which every new solution updates
   (Broyden's rank-one update; for a change of one z_j it is exactly the two-point secant);
2. flies that estimate; while its level-1 error exceeds 0.3 the change of Z is cut back
   (l. 1153): halved toward the point the univariate search moves from, or, for
   optimizers that need Gamma at the Z they ask for, reached through halfway points;
3. solves level 1 from it and reports the solution with its YIELDS line.

Optimizers minimize ``score`` = -Gamma when TOL2 > 0 (maximize) and Gamma when TOL2 < 0.
MAXNUM counts every trajectory of levels 1 and 2 together (l. 1521).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .. import quantities as Q
from ..case.model import Case, Level2Spec
from ..registry import Registry
from .faults import NUMERICAL_FAULTS, PluginFault, fault_text, guarded_plugin_call
from .level1 import IDLE_LIMIT, BudgetExhausted, Cancelled, Evaluation, Stalled
from .points import PointRunner, points_result
from .result import Result, SweepPoint

_TOO_FAR = object()


@dataclass
class Level2Evaluation:
    z: np.ndarray  # SI
    value: float  # Gamma
    score: float  # what optimizers minimize
    x: np.ndarray  # the level-1 solution X
    point: SweepPoint
    level1: Evaluation  # the level-1 evaluation of the solution


@dataclass
class OptimizerOutcome:
    converged: bool
    message: str
    best: Level2Evaluation | None


class Level2Problem:
    """Gamma(Z) with level 1 re-solved at each Z; ``fixed`` are values a sweep holds (SI)."""

    def __init__(self, runner: PointRunner, spec: Level2Spec, fixed: dict | None = None,
                 x_start=None, z_start=None):
        self.runner, self.spec = runner, spec
        self.fixed = dict(fixed or {})
        self.names = [v.quantity for v in spec.vary]
        self.sign = 1.0 if spec.maximize else -1.0
        self.tolerance = abs(spec.tolerance)
        problem = runner.problem
        self._z0 = np.array(z_start if z_start is not None else problem.parameters(self.names), dtype=float)
        self.x_start = np.array(x_start if x_start is not None else problem.x0(), dtype=float)
        self.lower = np.array([-np.inf if v.low is None else v.low for v in spec.vary])
        self.upper = np.array([np.inf if v.high is None else v.high for v in spec.vary])
        self.scales = np.array([abs(z) if z != 0.0 else Q.get(n).scale for z, n in zip(self._z0, self.names)])
        self.D = np.zeros((len(self.x_start), len(self.names)))  # dX/dZ
        self.solved: list[Level2Evaluation] = []
        self.failed: set[tuple] = set()  # Z where level 1 did not converge
        self.best: Level2Evaluation | None = None
        self.worst_score = -math.inf

    # -- the function -----------------------------------------------------------------
    def z0(self) -> np.ndarray:
        return self.clip(self._z0)

    def initial_steps(self) -> np.ndarray:
        """PERT2(i) z_i (l. 1522); the quantity's scale times PERT2 where z_i = 0."""
        return np.array([v.perturbation for v in self.spec.vary]) * self.scales

    def clip(self, z) -> np.ndarray:
        return np.clip(np.asarray(z, dtype=float), self.lower, self.upper)

    def estimate(self, z) -> np.ndarray:
        """X(Z): linear extrapolation from the nearest solved Z along dX/dZ (l. 1153)."""
        near = self._nearest(z)
        if near is None:
            return self.x_start.copy()
        return near.x + self.D @ (z - near.z)

    def evaluate(self, z, toward: Level2Evaluation | None = None, depth: int = 0) -> Level2Evaluation | None:
        """Gamma at Z (None where level 1 does not converge).

        While the estimate's level-1 error exceeds ``max_error`` (0.3, l. 1153) the change of Z
        is cut back: with ``toward`` (the univariate search's current point) Z moves halfway
        back to it; without, the halfway point from the nearest solved Z is solved first and
        Z is tried again. After ``max_cutbacks`` the estimate is iterated whatever its error.
        """
        z = self.clip(z)
        while True:
            if not np.all(np.isfinite(z)):
                return None  # an optimizer's step gone non-finite: no level 1 to solve there
            ev = self._attempt(z, accept=depth >= self.spec.max_cutbacks or not self.solved)
            if ev is not _TOO_FAR:
                return ev
            depth += 1
            if toward is not None:
                z = self.clip(toward.z + 0.5 * (z - toward.z))
                continue
            near = self._nearest(z)
            if self.evaluate(0.5 * (near.z + z), None, depth) is None:
                return None

    def check(self) -> None:
        """A step of the optimizer that evaluates nothing (its increment vanished against Z):
        honour a stop request, count toward the stall limit (:meth:`Level1Problem.check`)."""
        self.runner.problem.check()

    def score(self, z) -> float:
        """The minimized function of scipy optimizers: -Gamma (maximize) or Gamma; a level-1
        failure scores worse than every solution seen."""
        ev = self.evaluate(z)
        if ev is None:
            return self.worst_score + abs(self.worst_score) + 1.0 if math.isfinite(self.worst_score) else 1e30
        return ev.score

    # -- internals ------------------------------------------------------------------------
    def _attempt(self, z, accept: bool):
        for ev in self.solved:  # the search comes back to points it has solved: not flown again
            if np.array_equal(ev.z, z):
                self.check()  # a step that flies nothing: stop requests, the stall limit
                return ev
        if tuple(z) in self.failed:
            self.check()
            return None
        r = self.runner
        x_est = self.estimate(z)
        zvals = dict(zip(self.names, map(float, z)))
        r.start({**self.fixed, **zvals}, label=zvals, first=not self.solved)
        tau = r.probe(x_est)
        if tau > self.spec.max_error and not accept:
            r.note(f"LEVEL 2: initial level-1 error {tau:.4g} > {self.spec.max_error:g} at "
                   f"{_show(zvals)}: the change of Z is cut back (l. 1153)")
            return _TOO_FAR
        pt = r.finish(x_est, kind="level2")
        if pt.converged:
            pt.solution.update(zvals)
        r.keep(pt)
        if not pt.converged:
            self.failed.add(tuple(z))
            return None
        ev = Level2Evaluation(z=np.array(z, dtype=float), value=pt.value, score=-self.sign * pt.value,
                              x=r.solution_x(pt), point=pt, level1=pt.evaluation)
        self._learn(ev)
        self.solved.append(ev)
        self.worst_score = max(self.worst_score, ev.score)
        if self.best is None or ev.score < self.best.score:
            self.best = ev
        return ev

    def _nearest(self, z) -> Level2Evaluation | None:
        if not self.solved:
            return None
        d = [float(np.sum(((e.z - z) / self.scales) ** 2)) for e in self.solved]
        return self.solved[int(np.argmin(d))]

    def _learn(self, ev: Level2Evaluation) -> None:
        """Broyden update of dX/dZ from the nearest earlier solution (scaled Z)."""
        near = self._nearest(ev.z)
        if near is None or not len(ev.x):
            return
        u = (ev.z - near.z) / self.scales
        uu = float(u @ u)
        if uu == 0.0:
            return
        Ds = self.D * self.scales
        Ds += np.outer((ev.x - near.x) - Ds @ u, u) / uu
        self.D = Ds / self.scales


def _show(values: dict) -> str:
    from ..report import parameters_text

    return parameters_text(values)


def optimize(runner: PointRunner, spec: Level2Spec, optimizer, fixed=None, x_start=None, z_start=None):
    """Run one level-2 optimization: (status, message, Level2Problem).

    A numerical fault inside the optimizer fails the optimization (the Z solved so far are
    kept); any other exception of the optimizer plugin is a :class:`PluginFault` naming it."""
    l2 = Level2Problem(runner, spec, fixed, x_start, z_start)
    name = spec.optimizer.name if spec.optimizer else type(optimizer).__name__
    try:
        outcome = guarded_plugin_call("optimizer", name, optimizer.optimize, l2)
    except NUMERICAL_FAULTS as exc:
        return "failed", f"optimizer plugin {name!r} stopped on a numerical fault ({fault_text(exc)})", l2
    except Stalled:
        return "not-converged", (f"the optimization stalled: {IDLE_LIMIT} steps in a row asked only for Z "
                                 "already solved or failed"), l2
    if not isinstance(outcome, OptimizerOutcome):
        raise PluginFault(f"optimizer plugin {name!r} returned {type(outcome).__name__}, not an OptimizerOutcome")
    return ("converged" if outcome.converged else "not-converged"), outcome.message, l2


def optimizer_of(registry: Registry, spec: Level2Spec):
    return registry.get("optimizers", spec.optimizer.name)(**spec.optimizer.options)


def run_level2(case: Case, registry: Registry, observer=None, should_stop=None) -> Result:
    """Optimize the case's level-2 criterion with its optimizer plugin."""
    t0 = time.perf_counter()
    spec = case.level2
    runner = PointRunner(case, registry, observer, should_stop, criterion=spec.objective,
                         falter=spec.falter_runs, maxnum=spec.maxnum)
    l2 = None
    try:
        status, message, l2 = optimize(runner, spec, optimizer_of(registry, spec))
    except BudgetExhausted:
        status, message = "not-converged", f"MAXNUM = {runner.problem.spec.maxnum} trajectories reached"
    except Cancelled:
        status, message = "cancelled", "cancelled; the solutions so far are kept"
    except PluginFault as exc:
        status, message = "failed", f"{exc}; the solutions so far are kept"
    return points_result(runner, case, "level2", status, message, t0, _best(runner, spec))


def _best(runner: PointRunner, spec: Level2Spec) -> SweepPoint | None:
    """The best converged level-2 point (also after an interruption)."""
    sign = 1.0 if spec.maximize else -1.0
    done = [p for p in runner.points if p.kind == "level2" and p.converged]
    return max(done, key=lambda p: sign * p.value) if done else None
