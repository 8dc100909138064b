"""Level 1: the two-point boundary-value problem Y(X) = Y-bar (eqs. (91)-(98)).

:class:`Level1Problem` turns a case into the function a solver drives: X (the ``vary``
quantities, SI) -> Y (the ``match`` quantities), the weighted error tau of eq. (93) with
the default weights of eq. (94), and the partial-derivative matrix G = dY/dX, either
integrated (sensitivity columns carried through the flight, NBODY's analytic partials)
or by finite differences with adaptive perturbations (eq. (80), l. 706-708).

Every trajectory counts against MAXNUM; the one-line records (runs) are the reference
and trial trajectories; finite-difference perturbations count as trajectories only.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .. import quantities as Q
from ..case.model import Case
from ..engine.flight import Flight, FlightModel
from ..registry import Registry
from .result import Result, RunRecord

TWO_PI = 2.0 * math.pi


@dataclass
class Evaluation:
    x: np.ndarray
    y: np.ndarray
    tau: float
    G: np.ndarray | None
    flight: Flight
    record: RunRecord | None


@dataclass
class SolverOutcome:
    converged: bool
    message: str
    best: Evaluation | None


class BudgetExhausted(Exception):
    """MAXNUM trajectories flown."""


class Cancelled(Exception):
    """should_stop() became true."""


def default_weight(q: Q.Quantity, target: float) -> float:
    """Eq. (94): w = y-bar if y-bar != 0; 1 if y-bar = 0; 360 deg for a zero path angle."""
    if target != 0.0:
        return abs(target)
    return TWO_PI if q.path_angle else 1.0


class Level1Problem:
    def __init__(self, case: Case, model: FlightModel, observer: Callable | None = None,
                 should_stop: Callable[[], bool] | None = None):
        spec = case.level1
        self.case, self.model, self.spec = case, model, spec
        self.names = list(spec.vary)
        self.outputs = [m.quantity for m in spec.match]
        self.targets = np.array([m.target for m in spec.match])
        self.weights = np.array([m.weight if m.weight is not None else default_weight(Q.get(m.quantity), m.target)
                                 for m in spec.match])
        self.observer = observer
        self.should_stop = should_stop or (lambda: False)
        self.base_inputs = dict(case.inputs)
        self.trajectories = 0
        self.rhs_evaluations = 0
        self.steps = 0
        self.records: list[RunRecord] = []
        self.first: Evaluation | None = None
        self.best: Evaluation | None = None
        self.integrated = self._integrated_partials_available()

    # -- the problem as a function ----------------------------------------------------------
    def _integrated_partials_available(self) -> bool:
        if self.spec.partials == "finite-difference":
            return False
        ok = all(Q.get(n).kind == "state" and Q.get(n).code != 0 for n in self.outputs)
        last = f"stage[{len(self.case.stages)}].duration"
        ok = ok and all(not n.endswith(".duration") or n == last for n in self.names)
        if self.spec.partials == "integrated" and not ok:
            from ..errors import WorkbenchError

            raise WorkbenchError("level1.partials: integrated partials need end conditions that are "
                                 "trajectory quantities and no intermediate stage times; use auto")
        return ok

    def x0(self) -> np.ndarray:
        return np.array([self.base_inputs[n] for n in self.names])

    def inputs(self, x) -> dict:
        inp = dict(self.base_inputs)
        inp.update(zip(self.names, map(float, x)))
        return inp

    def tau(self, y) -> float:
        """Eq. (93): sqrt(dY^T W^2 dY), W = diag(1/w)."""
        return float(np.sqrt(np.sum(((self.targets - y) / self.weights) ** 2)))

    def budget_left(self) -> int:
        return self.spec.maxnum - self.trajectories

    def _fly(self, x, sens=()):
        if self.should_stop():
            raise Cancelled()
        if self.budget_left() <= 0:
            raise BudgetExhausted()
        flight = self.model.fly(self.inputs(x), sens)
        self.trajectories += 1
        self.rhs_evaluations += flight.rhs_evaluations
        self.steps += flight.steps
        if not flight.ok:
            y = np.full(len(self.outputs), np.nan)
        else:
            y = np.array([flight.value(n) for n in self.outputs])
        return flight, y

    def evaluate(self, x, partials: bool = False, flag: str = "", record: bool = True) -> Evaluation:
        """Fly X; with ``partials`` also G (integrated, or by finite differences)."""
        x = np.asarray(x, dtype=float)
        G = None
        if partials and self.integrated:
            flight, y = self._fly(x, self.names)
            if flight.ok:
                G = self._integrated_G(flight)
        else:
            flight, y = self._fly(x)
        tau = self.tau(y) if np.all(np.isfinite(y)) else math.inf
        if partials and not self.integrated and math.isfinite(tau):
            G = self._finite_difference_G(x, y, tau)
        rec = None
        if record:
            rec = RunRecord(len(self.records) + 1, flag if partials or flag in ("E", "P") else "",
                            flight.switches, tau, flight.final_t,
                            dict(zip(self.names, map(float, x))), dict(zip(self.outputs, map(float, y))))
            self.records.append(rec)
            if self.observer:
                self.observer(rec)
        ev = Evaluation(x, y, tau, G, flight, rec)
        if self.first is None:
            self.first = ev
        if self.best is None or tau < self.best.tau:
            self.best = ev
        return ev

    def _integrated_G(self, flight: Flight) -> np.ndarray:
        S = flight.sens  # (NY, n): d y_final / d x_j
        return np.array([flight.gradient(n) @ S for n in self.outputs])

    def _finite_difference_G(self, x, y, tau) -> np.ndarray:
        """Eq. (80) with perturbations that adapt to the response (l. 706-708).

        The step of x_j is PERTNR x_j (PERTNR = -1e-4; the quantity's typical scale when
        x_j = 0). A response below 1e-9 in weighted error is noise: the step grows 10 times
        and the trajectory is repeated; a response above max(0.5 tau, 1e-3) is beyond the
        linear range: the step shrinks 5 times. At most three repeats per variable.
        """
        n = len(x)
        G = np.zeros((len(y), n))
        for j in range(n):
            scale = abs(x[j]) if x[j] != 0.0 else Q.get(self.names[j]).scale
            dx = self.spec.perturbation * scale
            for attempt in range(4):
                xp = x.copy()
                xp[j] += dx
                _, yp = self._fly(xp)
                if not np.all(np.isfinite(yp)):
                    dx *= 0.2
                    continue
                G[:, j] = (yp - y) / dx
                resp = float(np.max(np.abs((yp - y) / self.weights)))
                if attempt < 3 and resp < 1e-9:
                    dx *= 10.0
                elif attempt < 3 and resp > max(0.5 * tau, 1e-3):
                    dx *= 0.2
                else:
                    break
        return G


def run_level1(case: Case, registry: Registry, observer=None, should_stop=None) -> Result:
    """Solve the case's level-1 problem with its solver plugin."""
    t0 = time.perf_counter()
    model = FlightModel(case, registry, optimum_angle=case.level1.preset in (3, 5, 7))
    problem = Level1Problem(case, model, observer, should_stop)
    solver = registry.get("solvers", case.level1.solver.name)(**case.level1.solver.options)
    status, message = "failed", ""
    try:
        outcome = solver.solve(problem, problem.x0())
        status = "converged" if outcome.converged else "not-converged"
        message = outcome.message
    except BudgetExhausted:
        status, message = "not-converged", f"MAXNUM = {case.level1.maxnum} trajectories reached"
    except Cancelled:
        status, message = "cancelled", "cancelled; the best trajectory is kept"
    best = problem.best
    result = Result(status=status, message=message, case_name=case.name, case_file=case.file, mode="level1",
                    records=problem.records, trajectories=problem.trajectories,
                    rhs_evaluations=problem.rhs_evaluations, steps=problem.steps,
                    wall_s=time.perf_counter() - t0,
                    first_flight=problem.first.flight if problem.first else None,
                    final_flight=best.flight if best else None,
                    targets=dict(zip(problem.outputs, problem.targets)),
                    setup={"nopt": case.level1.preset, "vary": problem.names, "match": problem.outputs,
                           "targets": list(problem.targets), "weights": list(problem.weights),
                           "perturbation": case.level1.perturbation, "search_step": case.level1.search_step,
                           "partials": "integrated" if problem.integrated else "finite-difference"})
    if best is not None:
        result.solution = dict(zip(problem.names, map(float, best.x)))
        result.achieved = dict(zip(problem.outputs, map(float, best.y)))
        if not message:
            result.message = f"tau = {best.tau:.3g}"
    return result
