"""Level 1: the two-point boundary-value problem Y(X) = Y-bar (eqs. (91)-(98)).

:class:`Level1Problem` turns a case into the function a solver drives: X (the ``vary``
quantities, SI) -> Y (the ``match`` quantities), the weighted error tau of eq. (93) with
the default weights of eq. (94), and the partial-derivative matrix G = dY/dX, either
integrated (sensitivity columns carried through the flight, NBODY's analytic partials)
or by finite differences with adaptive perturbations (eq. (80), l. 706-708).

Every trajectory counts against MAXNUM; the one-line records (runs) are the reference
and trial trajectories; finite-difference perturbations count as trajectories only.

Level 2 and the sweeps drive one problem through many points: :meth:`Level1Problem.set_parameters`
changes inputs or targets (the weights keep their initial values, as NBODY's did, inventory
sec. 4.1), :meth:`Level1Problem.begin_point` starts the bookkeeping of a point, and
:func:`solve` runs the solver plugin from a starting X.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .. import quantities as Q
from ..case.model import Case, Level1Spec
from ..engine.flight import Flight, FlightModel
from ..registry import Registry
from .faults import NUMERICAL_FAULTS, PluginFault, RunControl, fault_text, fly_guarded, guarded_plugin_call
from .result import Result, RunRecord
from ..engine.canonical import CanonicalUnits, costate_norm
from .scaling import variable_scales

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


class BudgetExhausted(RunControl):
    """MAXNUM trajectories flown."""


class Cancelled(RunControl):
    """should_stop() became true."""


class Faltered(RunControl):
    """A point's level-1 iteration used its allowance of runs without converging."""


class Stalled(RunControl):
    """:data:`IDLE_LIMIT` search steps in a row without a new trajectory: the iteration no
    longer moves X (its increments are lost against X, or it asks for X it has flown)."""


# Search steps in a row that fly nothing before an iteration counts as stalled. MAXNUM
# bounds the steps that fly; this bounds the others (a univariate search whose increments
# vanish against X = -6e24 tries nothing and would loop forever). Far above the few
# cached re-evaluations an honest solver makes between two trajectories.
IDLE_LIMIT = 1000


# outputs that are functions of the departure state alone (their partials need no
# integration): the normalization of costates: auto
DEPARTURE_OUTPUTS = ("costate_norm",)
# inputs that are parameters of a control law (in p): their partials are differenced
PARAMETER_PREFIXES = ("smoothing.",)


def default_weight(q: Q.Quantity, target: float) -> float:
    """Eq. (94): w = y-bar if y-bar != 0; 1 if y-bar = 0; 360 deg for a zero path angle."""
    if target != 0.0:
        return abs(target)
    return TWO_PI if q.path_angle else 1.0


class Level1Problem:
    """The level-1 function of a case. ``spec`` overrides ``case.level1`` (level 2 and sweeps
    pass one with their MAXNUM; a case without level 1 gets an empty problem, solved by its
    first trajectory)."""

    def __init__(self, case: Case, model: FlightModel, observer: Callable | None = None,
                 should_stop: Callable[[], bool] | None = None, spec: Level1Spec | None = None):
        spec = spec or case.level1 or Level1Spec(preset=0, vary=(), match=())
        self.case, self.model, self.spec = case, model, spec
        self.names = list(spec.vary)
        self.outputs = [m.quantity for m in spec.match]
        self.targets = np.array([m.target for m in spec.match])
        self.weights = np.array([m.weight if m.weight is not None else default_weight(Q.get(m.quantity), m.target)
                                 for m in spec.match])
        self.observer = observer
        self.should_stop = should_stop or (lambda: False)
        self.base_inputs = model.seed_costates(dict(case.inputs), self.names)
        # EPHEM arrival (l. 1503): targets from the ephemeris at epoch + flight time. They move
        # with X (epoch, flight time): Y is reported to the solver as y - (Y-bar(X) - Y-bar_0),
        # so that its error and partials are those of the moving targets against fixed ones
        self.arrival = spec.arrival
        self.moving = [i for i, n in enumerate(self.outputs) if spec.arrival and n in spec.arrival.quantities]
        if self.moving:
            bar = model.arrival_targets(self.base_inputs)
            for i in self.moving:
                self.targets[i] = bar[self.outputs[i]]
            pos = math.sqrt(sum(bar.get(a, 0.0) ** 2 for a in ("x", "y", "z")))
            vel = math.sqrt(sum(bar.get(a, 0.0) ** 2 for a in ("vx", "vy", "vz")))
            for i in self.moving:  # eq. (94)'s spirit for vectors: the body's distance and speed
                if spec.match[i].weight is None:
                    self.weights[i] = vel if self.outputs[i].startswith("v") else pos
        self.trajectories = 0
        self.rhs_evaluations = 0
        self.steps = 0
        self.records: list[RunRecord] = []
        self.first: Evaluation | None = None
        self.best: Evaluation | None = None
        # parameters of the smoothed control live in p, outside the sensitivity columns: their
        # columns of G are differenced while the others are integrated
        self.differenced = [n for n in self.names if n.startswith(PARAMETER_PREFIXES)]
        self.integrated = self._integrated_partials_available()
        self._last: Evaluation | None = None  # the latest evaluation (a repeated X is not flown again)
        self.point_start = 0  # trajectories before the current point
        self.point_limit: int | None = None  # runs (one-line records) allowed for the current point
        self.point_records = 0  # records before the current point
        self._idle = 0  # search steps since the last trajectory (see check)
        self._units = None
        # a flight that passes below this distance from the central body fails (the starts
        # of costates: auto: a random start can dive through the Sun, where Y(X) is chaotic)
        self.min_radius: float | None = None

    # -- points of level 2 and sweeps -----------------------------------------------------
    def set_parameters(self, values) -> None:
        """Set inputs, or level-1 targets ``target.<q>`` (DESIRE, l. 1179), by name (SI).
        The weights keep the values they had at the start (inventory sec. 4.1)."""
        for name, v in values.items():
            if name.startswith(Q.TARGET_PREFIX):
                self.targets[self.outputs.index(name[len(Q.TARGET_PREFIX):])] = float(v)
            else:
                self.base_inputs[name] = float(v)
        self._last = None

    def parameters(self, names) -> np.ndarray:
        """Current values (SI) of inputs or targets by name."""
        out = []
        for name in names:
            if name.startswith(Q.TARGET_PREFIX):
                out.append(self.targets[self.outputs.index(name[len(Q.TARGET_PREFIX):])])
            else:
                out.append(self.base_inputs[name])
        return np.array(out, dtype=float)

    def begin_point(self, limit: int | None = None) -> None:
        """Start a point: forget its first and best trajectories, allow ``limit`` runs."""
        self.first = self.best = None
        self.point_start = self.trajectories
        self.point_records = len(self.records)
        self.point_limit = limit

    def point_trajectories(self) -> int:
        return self.trajectories - self.point_start

    # -- the problem as a function ----------------------------------------------------------
    def _integrated_partials_available(self) -> bool:
        """Integrated partials (the variational equations with their jumps) serve every end
        condition that is a trajectory quantity of the final state and every unknown that
        enters the initial state, a stage entry or the last stage's duration; the composed
        Jacobian covers every force term (analytic where the plugin gives it, compiled
        differences of its acceleration otherwise)."""
        if self.spec.partials == "finite-difference":
            return False
        single = len(self.case.stages) == 1
        # end values: state quantities of the final state, and (single-stage flights) the
        # vehicle quantities of the two ends (mass budget, transversality conditions (70)),
        # and functions of the departure state alone (costate_norm)
        ok = all((Q.get(n).kind == "state" and not Q.get(n).time_like) or (Q.get(n).kind == "vehicle" and single)
                 or n in DEPARTURE_OUTPUTS for n in self.outputs)
        last = f"stage[{len(self.case.stages)}].duration"
        ok = ok and all(not n.endswith(".duration") or n == last for n in self.names)
        # a control law's parameters (smoothing.*) are differenced beside the integrated columns
        ok = ok and len(self.differenced) < len(self.names)
        # the parameters of force terms live in p, outside the sensitivity columns; the
        # capture's inputs act after the flight (eq. (62)) and enter through the end values
        ok = ok and not any(n.startswith("forces.") for n in self.names)
        ok = ok and (single or not any(n.startswith("capture.") for n in self.names))
        # orbit elements integrate no variational equations (non-variational problems, l. 1019)
        ok = ok and getattr(self.model.composer.formulation, "cartesian", True)
        # the epoch also moves the planets of the force terms: each must give its epoch derivative
        ok = ok and ("epoch" not in self.names or all(
            getattr(c.kernels, "time_partial", None) is not None or "t" not in c.kernels.depends
            for sd in self.model.dynamics for c in (pl.c for pl in sd.structure.forces)))
        if self.spec.partials == "integrated" and not ok:
            from ..errors import WorkbenchError

            raise WorkbenchError("level1.partials: integrated partials need end conditions that are "
                                 "trajectory quantities of the final state and unknowns that enter the "
                                 "initial state, a stage entry or the last stage's duration; use auto")
        return ok

    def x0(self) -> np.ndarray:
        return np.array([self.base_inputs[n] for n in self.names])

    def inputs(self, x) -> dict:
        inp = dict(self.base_inputs)
        inp.update(zip(self.names, map(float, x)))
        return inp

    def units(self):
        """The case's canonical units (:class:`~.scaling.CanonicalUnits`), from its departure."""
        if self._units is None:
            self._units = CanonicalUnits.of(self.model, self.base_inputs)
        return self._units

    def variable_scales(self, x) -> np.ndarray:
        """Typical magnitudes of the variables at X (SI; :func:`~.scaling.variable_scales`):
        what a solver divides X by to work on variables of order one."""
        return variable_scales(self.units(), self.names, x, self.base_inputs)

    def tau(self, y) -> float:
        """Eq. (93): sqrt(dY^T W^2 dY), W = diag(1/w)."""
        return float(np.sqrt(np.sum(((self.targets - y) / self.weights) ** 2)))

    def budget_left(self) -> int:
        return self.spec.maxnum - self.trajectories

    def check(self) -> None:
        """A search step that flies no trajectory: honour a stop request, and end an
        iteration that has made :data:`IDLE_LIMIT` such steps in a row (:class:`Stalled`)."""
        if self.should_stop():
            raise Cancelled()
        self._idle += 1
        if self._idle > IDLE_LIMIT:
            raise Stalled()

    def _fly(self, x, sens=()):
        if self.should_stop():
            raise Cancelled()
        if self.budget_left() <= 0:
            raise BudgetExhausted()
        self._idle = 0
        flight = fly_guarded(self.model, self.inputs(x), sens)
        self.trajectories += 1
        self.rhs_evaluations += flight.rhs_evaluations
        self.steps += flight.steps
        y = np.full(len(self.outputs), np.nan)
        if flight.ok and self.min_radius is not None:
            r = np.sqrt(np.sum(flight.y[:, :3] ** 2, axis=1))
            if np.min(r) < self.min_radius:
                i = int(np.argmin(r))
                flight.ok, flight.message = False, (f"the trajectory passes {r[i]:.4g} m from the central body's "
                                                    f"centre (t = {flight.t[i]:.6g} s), inside its radius")
        if flight.ok:
            try:
                y = np.array([flight.value(n) for n in self.outputs])
            except NUMERICAL_FAULTS as exc:  # an end value that cannot be formed: a failed flight
                flight.ok, flight.message = False, f"numerical fault in the end values ({fault_text(exc)})"
        flight.achieved = y
        if self.moving and flight.ok:
            bar = self._moving_targets(flight, self.inputs(x))
            y = y.copy()
            for i in self.moving:
                y[i] += self.targets[i] - bar[self.outputs[i]]
        return flight, y

    def _moving_targets(self, flight, inputs, epoch_shift=0.0, time_shift=0.0) -> dict:
        """The EPHEM targets of a flight (about its final centre, at its final time)."""
        shifted = dict(inputs)
        shifted["epoch"] = inputs["epoch"] + epoch_shift
        return self.model.arrival_targets(shifted, flight.final_center or None, flight.final_t + time_shift)

    def reported(self, ev: Evaluation) -> tuple[dict, dict]:
        """(achieved, targets) of an evaluation as reports show them: the values reached and,
        with EPHEM's moving targets, the targets of that flight (not the fixed ones the solver
        is handed)."""
        achieved = dict(zip(self.outputs, map(float, getattr(ev.flight, "achieved", ev.y))))
        targets = dict(zip(self.outputs, map(float, self.targets)))
        if self.moving and ev.flight.ok:
            targets.update(self._moving_targets(ev.flight, ev.flight.inputs))
        return achieved, targets

    def _moving_partials(self, flight) -> np.ndarray:
        """dY-bar/dX of the moving targets: through the epoch and the flight time only."""
        D = np.zeros((len(self.outputs), len(self.names)))
        inputs = flight.inputs
        for j, name in enumerate(self.names):
            if name == "epoch":
                shift = ("epoch_shift",)
            elif name.endswith(".duration"):
                shift = ("time_shift",)
            else:
                continue
            h = 60.0  # s
            plus = self._moving_targets(flight, inputs, **{shift[0]: h})
            minus = self._moving_targets(flight, inputs, **{shift[0]: -h})
            for i in self.moving:
                D[i, j] = (plus[self.outputs[i]] - minus[self.outputs[i]]) / (2 * h)
        return D

    def evaluate(self, x, partials: bool = False, flag: str = "", record: bool = True,
                 defer: bool = False) -> Evaluation:
        """Fly X; with ``partials`` also G (integrated, or by finite differences).

        The X of the latest evaluation is not flown again: a sweep's or level 2's probe of a
        starting estimate is the solver's first trajectory."""
        x = np.asarray(x, dtype=float)
        last = self._last
        if last is not None and np.array_equal(last.x, x):
            if partials and last.G is None and not self.integrated and math.isfinite(last.tau):
                last.G = self._finite_difference_G(x, last.y, last.tau)
            if not partials or last.G is not None:
                self.check()  # nothing flown: a stop request and the stall limit still apply
                self._note(last)
                return last
        if record and self.point_limit is not None and len(self.records) - self.point_records >= self.point_limit:
            raise Faltered()
        G = None
        if partials and self.integrated:
            flight, y = self._fly(x, [n for n in self.names if n not in self.differenced])
            if flight.ok:
                G = self._integrated_G(flight, x)
        else:
            flight, y = self._fly(x)
        tau = self.tau(y) if np.all(np.isfinite(y)) else math.inf
        if G is not None and self.differenced and math.isfinite(tau):
            cols = [self.names.index(n) for n in self.differenced]
            G[:, cols] = self._finite_difference_G(x, y, tau, cols)[:, cols]
        if partials and not self.integrated and math.isfinite(tau):
            G = self._finite_difference_G(x, y, tau)
        rec = None
        if record:
            shown = getattr(flight, "achieved", y)  # the values reached (moving targets: not y - shift)
            rec = RunRecord(len(self.records) + 1, flag if partials or flag in ("E", "P") else "",
                            flight.switches, tau, flight.final_t,
                            dict(zip(self.names, map(float, x))), dict(zip(self.outputs, map(float, shown))),
                            self.trajectories, tuple(flight.shifts))
            self.records.append(rec)
            if self.observer and not defer:
                self.observer(rec)
        ev = Evaluation(x, y, tau, G, flight, rec)
        self._last = ev
        self._note(ev)
        return ev

    def publish(self, ev: Evaluation) -> None:
        """Send a record evaluated with ``defer=True`` to the observer (once its flag is known)."""
        if self.observer and ev.record is not None:
            self.observer(ev.record)

    def _note(self, ev: Evaluation) -> None:
        if self.first is None:
            self.first = ev
        if self.best is None or ev.tau < self.best.tau:
            self.best = ev

    def _integrated_G(self, flight: Flight, x) -> np.ndarray:
        """G from the sensitivity columns: the gradients of the end conditions on the final
        state, and for the vehicle quantities (eqs. (70a)-(70d)) and the capture's modified
        arrival velocity (eq. (62), the jump of eq. (86)) the chain through both ends of the
        trajectory and the inputs (:meth:`FlightModel.chain_partials`). The columns of the
        :attr:`differenced` names (not flown as columns) are left 0 for the caller to fill."""
        cols = [self.names.index(n) for n in flight.sens_names]
        S = np.zeros((flight.sens.shape[0], len(self.names)))
        S[:, cols] = flight.sens  # d y_final / d x_j
        capture_x = any(n.startswith("capture.") for n in self.names)
        chained = [n for n in self.outputs if Q.get(n).kind == "vehicle" or (capture_x and flight.arrival_speed)]
        C = {}
        if chained:
            for n, row in zip(chained, self.model.chain_partials(flight, chained)):
                C[n] = np.zeros(len(self.names))
                C[n][cols] = row
        G = np.array([self._departure_row(n, x) if n in DEPARTURE_OUTPUTS else C[n] if n in C
                      else flight.gradient(n) @ S for n in self.outputs])
        if self.moving:
            G -= self._moving_partials(flight)
        return G

    def _departure_row(self, name: str, x) -> np.ndarray:
        """d(output)/dX of an output that is a function of the departure state alone
        (:data:`DEPARTURE_OUTPUTS`): central differences of the initial state, no integration."""
        mu = self.model.environment(self.model._complete(self.inputs(x))).mu

        def value(xv):
            inputs = self.inputs(xv)
            y0 = self.model.initial_state(inputs)
            return costate_norm(CanonicalUnits.at(y0, mu), y0, inputs.get("smoothing.multiplier", 0.0))

        h = 1e-6 * self.variable_scales(x)
        row = np.empty(len(x))
        for j in range(len(x)):
            xp, xm = x.copy(), x.copy()
            xp[j] += h[j]
            xm[j] -= h[j]
            row[j] = (value(xp) - value(xm)) / (2.0 * h[j])
        return row

    def _finite_difference_G(self, x, y, tau, columns=None) -> np.ndarray:
        """Eq. (80) with perturbations that adapt to the response (l. 706-708).

        The step of x_j is PERTNR x_j (PERTNR = -1e-4; the quantity's typical scale when
        x_j = 0). A response below 1e-7 in weighted error is lost in the integration noise
        (with an adaptive step the end values jump by about EREF times the truncation
        error whenever the step sequence changes): the step grows 10 times and the
        trajectory is repeated. A response above max(tau, 0.02) is beyond the linear range:
        the step shrinks 5 times. At most three repeats per variable.
        """
        n = len(x)
        G = np.zeros((len(y), n))
        for j in (range(n) if columns is None else columns):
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
                if attempt < 3 and resp < 1e-7:
                    dx *= 10.0
                elif attempt < 3 and resp > max(tau, 0.02):
                    dx *= 0.2
                else:
                    break
        return G


def build(case: Case, registry: Registry, observer=None, should_stop=None,
          maxnum: int | None = None):
    """The flight model, the level-1 problem (MAXNUM ``maxnum`` if given) and the solver plugin."""
    spec = case.level1 or Level1Spec(preset=0, vary=(), match=())
    if maxnum is not None:
        from dataclasses import replace

        spec = replace(spec, maxnum=maxnum)
    model = FlightModel(case, registry, optimum_angle=spec.preset in (3, 5, 7))
    problem = Level1Problem(case, model, observer, should_stop, spec=spec)
    solver = registry.get("solvers", spec.solver.name)(**spec.solver.options)
    return model, problem, solver


def solve(problem: Level1Problem, solver, x0) -> tuple[str, str]:
    """Run the solver from ``x0``: ("converged" | "not-converged" | "failed", message).

    A point that falters (:meth:`Level1Problem.begin_point` limit) or stalls (:class:`Stalled`)
    is not converged; a numerical fault inside the solver (a LAPACK error on a singular G)
    fails it, with the best trajectory kept. MAXNUM (:class:`BudgetExhausted`), cancellation
    (:class:`Cancelled`) and a solver that raises anything else (:class:`PluginFault`,
    named by the plugin) propagate."""
    if not problem.names:  # nothing to iterate: the trajectory is the solution
        ev = problem.evaluate(np.asarray(x0, dtype=float))
        if not ev.flight.ok:
            return "failed", f"the trajectory failed: {ev.flight.message}"
        return "converged", "single trajectory"
    name = problem.spec.solver.name if problem.spec.solver else type(solver).__name__
    try:
        outcome = guarded_plugin_call("solver", name, solver.solve, problem, np.asarray(x0, dtype=float))
    except Faltered:
        best = problem.best
        return "not-converged", (f"the iteration faltered: {problem.point_limit} runs, "
                                 f"best tau = {best.tau:.3g}" if best else "the iteration faltered")
    except Stalled:
        return "not-converged", (f"the iteration stalled: {IDLE_LIMIT} search steps without a new "
                                 f"trajectory (X no longer moves){_best_tau(problem)}")
    except NUMERICAL_FAULTS as exc:
        return "failed", (f"solver plugin {name!r} stopped on a numerical fault ({fault_text(exc)})"
                          f"{_best_tau(problem)}")
    if not isinstance(outcome, SolverOutcome):
        raise PluginFault(f"solver plugin {name!r} returned {type(outcome).__name__}, not a SolverOutcome")
    return ("converged" if outcome.converged else "not-converged"), outcome.message


def _best_tau(problem: Level1Problem) -> str:
    best = problem.best
    return f"; best tau = {best.tau:.3g}, its trajectory is kept" if best is not None else ""


def result_of(problem: Level1Problem, case: Case, mode: str, status: str, message: str, t0: float,
              best: Evaluation | None = None, first: Evaluation | None = None) -> Result:
    """The results contract of a level-1 problem's run (records, counts, best trajectory)."""
    best = best if best is not None else problem.best
    first = first if first is not None else problem.first
    spec = problem.spec
    result = Result(status=status, message=message, case_name=case.name, case_file=case.file, mode=mode,
                    records=problem.records, trajectories=problem.trajectories,
                    rhs_evaluations=problem.rhs_evaluations, steps=problem.steps,
                    wall_s=time.perf_counter() - t0,
                    first_flight=first.flight if first else None,
                    final_flight=best.flight if best else None,
                    targets=dict(zip(problem.outputs, problem.targets)),
                    setup={"nopt": spec.preset, "vary": problem.names, "match": problem.outputs,
                           "targets": list(problem.targets), "weights": list(problem.weights),
                           "perturbation": spec.perturbation, "search_step": spec.search_step,
                           "partials": "integrated" if problem.integrated else "finite-difference"}
                    if problem.names else {})
    if best is not None:
        result.solution = dict(zip(problem.names, map(float, best.x)))
        result.achieved, result.targets = problem.reported(best)
        if problem.moving and result.setup:  # DESIRE as the solution's flight has it (EPHEM, l. 1503)
            result.setup["targets"] = [result.targets[n] for n in problem.outputs]
        if not message:
            result.message = f"tau = {best.tau:.3g}"
    return result


def run_level1(case: Case, registry: Registry, observer=None, should_stop=None) -> Result:
    """Solve the case's level-1 problem with its solver plugin (from normalized starts with
    ``costates: auto``, :mod:`.multistart`)."""
    if case.level1.start is not None:
        from .multistart import run_auto

        return run_auto(case, registry, observer, should_stop)
    t0 = time.perf_counter()
    problem, status, message = solve_case(case, registry, observer, should_stop)
    return result_of(problem, case, "level1", status, message, t0)


def solve_case(case: Case, registry: Registry, observer=None, should_stop=None):
    """Build and solve a case's level-1 problem from its own X: (problem, status, message);
    MAXNUM, a stop request and a plugin's fault end as a status."""
    _, problem, solver = build(case, registry, observer, should_stop)
    try:
        status, message = solve(problem, solver, problem.x0())
    except BudgetExhausted:
        status, message = "not-converged", f"MAXNUM = {case.level1.maxnum} trajectories reached"
    except Cancelled:
        status, message = "cancelled", "cancelled; the best trajectory is kept"
    except PluginFault as exc:
        status, message = "failed", f"{exc}{_best_tau(problem)}"
    return problem, status, message
