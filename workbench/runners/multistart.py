"""``costates: auto``: a level-1 problem solved without any costate input.

``level1.start`` (:class:`~workbench.case.model.StartSpec`) chooses the method:

* ``multistart``: ``samples`` normalized random starts (:mod:`.starts`), each solved on the
  exact problem by the starts' solver (``level1.start.solver``, trust-region by default);
  without coast arcs, where the problem splits so, the costates first for the adjoint's
  end conditions alone, then every unknown as the state targets move to the case's
  (:func:`_costates_first`), from the start, then from its sign reflections of the
  primer (:meth:`.starts.CostateStarts.reflections`), then from the start at the orbit's
  rate and its reflections (:meth:`.starts.CostateStarts.at_orbit_rate`);
* ``homotopy``: the smoothing homotopy (:mod:`.homotopy`) from the first start, then from
  the next while none has converged (``samples`` tries at most), in up to four
  formulations (:func:`_homotopy`: nu0 free, nu0 = 1, then both from a weaker or stronger
  engine), and if all four fail, the same from the start's sign reflections of the primer,
  then from the start at the orbit's rate and its reflections;
* ``both``: every start through the homotopy.

The starts of ``multistart`` and ``both`` run on a study executor: any
``concurrent.futures.Executor`` (a process pool by default, ``workers`` processes; a
``dask.distributed`` client's ``get_executor()`` on a cluster), since each start is the
pure function :func:`solve_start` of a picklable :class:`StartTask` (the case and the
start's direction) that builds what it needs itself. The converged starts are ranked by
the criterion; the distinct local optima (criterion and number of switches) are reported
with the starts that found each. The best one is then solved as the case's own level-1
problem (its solver, its costate parameterization, the exact switches), which makes the
result: its records and trajectory are the case's, and ``result.start`` records the method,
which start won, every start's outcome and the optima. When no start converges, the closest
three are tried as the case's own problem before the run ends not converged with the best
trajectory kept.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import time
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field, replace
from types import MappingProxyType

import numpy as np

from ..case.model import Case
from ..engine.flight import FlightModel
from ..registry import Registry, default_registry
from ..report import g
from .faults import NUMERICAL_FAULTS, PluginFault, fault_text
from .grid import START_METHOD
from .homotopy import HomotopyOutcome, continue_smoothing, move_targets
from .level1 import IDLE_LIMIT, BudgetExhausted, Cancelled, Stalled, result_of, solve_case
from .points import PointRunner
from .result import Result, SweepNote
from .scaling import is_costate
from .starts import MULTIPLIER, CostateStarts
from .workers import become_worker


@dataclass
class StartTask:
    """One start: what a worker needs (picklable)."""

    case: Case
    index: int
    direction: np.ndarray  # unit vector of the free direct costates, canonical units
    method: str  # "homotopy" (smoothing homotopy, then the exact switches) or "exact"
    parent: int | None = None  # the study's process (its workers set themselves up, :mod:`.workers`)


@dataclass
class StartOutcome:
    index: int
    status: str  # converged | not-converged | failed
    message: str
    method: str
    inputs: dict = field(default_factory=dict)  # the case's own inputs of the solution (costates, other unknowns)
    criterion: float = math.nan
    final_mass: float = math.nan
    payload_ratio: float = math.nan
    switches: int = 0
    tau: float = math.nan
    runs: int = 0
    trajectories: int = 0
    rhs_evaluations: int = 0
    steps: int = 0
    wall_s: float = 0.0
    homotopy_steps: int = 0
    epsilon: float = math.nan  # the last epsilon of the homotopy
    smoothed_final_mass: float = math.nan  # the final mass of the smoothed solution there, kg
    flight: object = None  # the solution's trajectory (or the best one tried)

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    def to_json(self) -> dict:
        def num(v):
            return v if isinstance(v, (int, float)) and math.isfinite(v) else None
        out = {"index": self.index, "status": self.status, "message": self.message, "method": self.method,
               "criterion": num(self.criterion), "final_mass": num(self.final_mass),
               "payload_ratio": num(self.payload_ratio), "switches": self.switches, "tau": num(self.tau),
               "runs": self.runs, "trajectories": self.trajectories, "wall_s": self.wall_s}
        if self.method == "homotopy":
            out["homotopy"] = {"steps": self.homotopy_steps, "epsilon": num(self.epsilon),
                               "smoothed_final_mass": num(self.smoothed_final_mass)}
        return out


def solve_start(task: StartTask, registry: Registry | None = None, should_stop=None) -> StartOutcome:
    """Solve one start (in a worker or in this process): the homotopy or the exact problem,
    normalized, with coast arcs; the case's own problem without; never raises but
    for a stop request (:class:`Cancelled`) and bad input."""
    if task.parent is not None:
        become_worker(task.parent)
    t0 = time.perf_counter()
    registry = registry or default_registry()
    case = task.case
    spec = case.level1.start
    space = CostateStarts(case, FlightModel(case, registry))
    out = StartOutcome(task.index, "not-converged", "", task.method)
    runners: list[PointRunner] = []
    before = via = ""

    def runner_of(c):
        r = PointRunner(c, registry, None, should_stop, spec.criterion, maxnum=case.level1.maxnum)
        r.problem.min_radius = r.model.environment(dict(c.inputs)).radius or None
        runners.append(r)
        return r

    try:
        if not space.normalized:
            runner = runner_of(space.own_case(spec.solver))
            start = space.case_inputs(runner.model, space.direct_inputs(task.direction), neutral=True)
            runner.problem.set_parameters(start)
            if space.costate_problem() is not None:
                solved = _costates_first(space, spec, runner_of, start, out)
                # the drawn primer may lead the wrong way: Example 2's outward-thrusting
                # starts end their first step at 1.8-4.6 AU, in families that fold before
                # 0.1 AU. Then the same start with the primer's signs reflected, in turn.
                if solved is None:
                    solved, via = _reflected(space, task.direction, out, "the two steps", lambda d: _costates_first(
                        space, spec, runner_of, space.case_inputs(runner.model, space.direct_inputs(d), neutral=True),
                        out))
                runner = runner_of(space.own_case(spec.solver))  # a fresh count of the case's problem
                runner.problem.set_parameters({**start, **(solved or {})})
                # a failed first step: the start as drawn on the case's problem, and why
                before = "" if solved else out.message
        else:
            if task.method == "homotopy":
                start = _homotopy(space, spec, runner_of, task.direction, out)
                # every formulation stalled at a local minimum from this primer: the same
                # start with the primer's signs reflected, in turn (Example 3's starts stall
                # at epsilon = 1 from directions whose reflection converges)
                if start is None:
                    start, via = _reflected(space, task.direction, out, "the homotopy",
                                            lambda d: _homotopy(space, spec, runner_of, d, out))
                if start is None:
                    return _counted(out, runners, t0)
            else:
                start = space.direct_inputs(_flying(space, runner_of(space.normalized_case()), task.direction))
            runner = runner_of(space.normalized_case())
            runner.problem.set_parameters(start)
        x = runner.problem.x0()
        runner.start({}, first=True)
        pt = runner.finish(x)
        best = runner.problem.best
        out.status, out.message = pt.status, pt.message
        if before:
            out.message = f"{pt.message} (from the start as drawn; {before})"
        elif via:
            out.message = f"{pt.message} ({via})"
        out.tau = best.tau if best is not None else math.nan
        out.flight = best.flight if best is not None else None
        if best is not None and math.isfinite(best.tau):
            out.inputs = _case_inputs(space, runner, best.x)
        if pt.converged:
            f = pt.flight
            out.criterion = f.value(spec.criterion)
            out.final_mass, out.payload_ratio, out.switches = f.final_mass, f.payload_ratio, f.switches
    except BudgetExhausted:
        out.message = f"MAXNUM = {case.level1.maxnum} trajectories reached"
    except Stalled:
        out.message = f"stalled: {IDLE_LIMIT} search steps without a new trajectory"
    except PluginFault as exc:
        out.status, out.message = "failed", str(exc)
    except NUMERICAL_FAULTS as exc:
        out.status, out.message = "failed", f"numerical fault ({fault_text(exc)})"
    return _counted(out, runners, t0)


def _reflected(space: CostateStarts, direction, out: StartOutcome, what: str, attempt):
    """``attempt(d)`` (a start's solution or None, ``out.message`` saying why) from each of
    the start's sign reflections of the primer in turn (:meth:`CostateStarts.reflections`);
    then, with ``level1.start.draw: orbit-rate`` and for a start whose primer turns far from
    the orbit's rate, from the start at the orbit's rate (:meth:`CostateStarts.at_orbit_rate`)
    and its reflections (``draw: sphere`` leaves them out: the starts as they were before the
    orbit-rate draw). The messages of the failed ones are kept. Returns (the first solution,
    which try gave it) or (None, "")."""
    tries = [(d, f"reflection {k}", f"the start's reflection {k} of the primer")
             for k, d in enumerate(space.reflections(direction), 1)]
    rated = space.at_orbit_rate(direction) if space.orbit_rate else None
    if rated is not None:
        tries.append((rated, "at the orbit's rate", "the start at the orbit's rate"))
        tries += [(d, f"at the orbit's rate, reflection {k}", f"the start at the orbit's rate, reflection {k} "
                   "of its primer") for k, d in enumerate(space.reflections(rated), 1)]
    for d, label, says in tries:
        before = out.message
        solved = attempt(d)
        out.message = f"{before}; {label}: {out.message}"
        if solved is not None:
            return solved, f"{what} from {says}"
    return None, ""


def _homotopy(space: CostateStarts, spec, runner_of, direction, out: StartOutcome) -> dict | None:
    """The smoothing homotopy from a start, in up to four formulations, each tried when the
    one before fails:

    1. on the sphere of (costates, nu0) with the cost multiplier free (Jiang, Baoyin and
       Li's normalization);
    2. on the sphere of the costates with nu0 = 1 (the throttle then bounded away from 0
       and 1 at epsilon = 1, which suits a strong engine on a long flight better: Example 1);
    3. as 1, with a mission continuation: the first problem flies ``thrust_start`` times
       stage 1's thrust, which returns to the case's along the epsilon path. Weaker (< 1)
       for a strong engine, whose smoothed throttle at epsilon = 1 burns the vehicle out,
       or nearly, from most directions (Example 1 burns 1.7 times its mass at full thrust);
       stronger (> 1) for a weak one, whose smoothed problem at epsilon = 1 reaches the
       target from few directions (Example 3). Not tried with ``thrust_start`` = 1;
    4. as 2, with that mission continuation.

    Returns the exact problem's start (direct costates on its unit sphere, the other
    unknowns), or None with ``out`` saying why."""
    n = len(space.direct)
    message = ""
    thrust = space.thrust_input()
    tries = [(True, None, "nu0 free"), (False, None, "nu0 = 1")]
    if thrust is not None and spec.thrust_start != 1.0:
        tries += [(free, thrust, f"{'nu0 free' if free else 'nu0 = 1'}, thrust from {spec.thrust_start:g} times "
                   "the case's") for free in (True, False)]
    for free, mission, label in tries:
        d = np.array(direction[:n + int(free)], dtype=float)
        d /= np.linalg.norm(d)
        smooth = runner_of(space.normalized_case(spec.smoothing, multiplier=free))
        try:
            if mission is not None:  # the first trajectory flies the weaker engine
                smooth.problem.set_parameters({mission[0]: mission[1] * spec.thrust_start})
            d = _flying(space, smooth, d)
            start = space.direct_inputs(d)
            smooth.problem.set_parameters(start)
            h = continue_smoothing(smooth, spec, mission)
        except BudgetExhausted:  # each formulation has MAXNUM trajectories
            h = HomotopyOutcome("not-converged", f"MAXNUM = {smooth.problem.spec.maxnum} trajectories reached")
        except Stalled:
            h = HomotopyOutcome("not-converged", f"stalled: {IDLE_LIMIT} search steps without a new trajectory")
        out.homotopy_steps, out.epsilon, out.smoothed_final_mass = h.steps, h.epsilon, h.final_mass
        if h.status == "converged":
            values = dict(zip(smooth.problem.names, map(float, h.x)))
            return {**{k: v for k, v in start.items() if k != MULTIPLIER}, **space.exact_start(smooth.model, values),
                    **{k: values[k] for k in space.physical}}
        message += f"{'; ' if message else ''}{label}: {h.message}"
        out.flight = smooth.problem.best.flight if smooth.problem.best else out.flight
    out.message = f"homotopy: {message}"
    return None


def _costates_first(space: CostateStarts, spec, runner_of, start: dict, out: StartOutcome) -> dict | None:
    """Without coast arcs: the start's costates solved first for the adjoint's end conditions
    alone, the other unknowns at the case's guesses (:meth:`CostateStarts.costate_problem`;
    Example 2's psi0 and psi_dot0 for (Lambda/lambda_m)_a = 0: a small problem with a wide
    basin, whose extremal ends wherever it ends), then every unknown as the state targets
    move from that end to the case's (:func:`.homotopy.move_targets`). Returns the case's
    inputs of the solution at the case's targets, or None with ``out.message`` saying why
    (:func:`solve_start` then tries the start's reflections, and at last the start as drawn
    on the case's problem)."""
    first, states = space.costate_problem()
    runner = runner_of(first)
    runner.problem.set_parameters(start)
    try:
        runner.start({}, first=True)
        pt = runner.finish(runner.problem.x0())
        if not pt.converged:
            out.message = f"costates first: {pt.message}"
            return None
        values = {**start, **pt.solution}
        whole = runner_of(space.own_case(spec.solver))
        whole.problem.set_parameters(values)
        ends = {n: float(pt.flight.value(n)) for n in states}
        targets = dict(zip(whole.problem.outputs, map(float, whole.problem.targets)))
        status, message = move_targets(whole, spec, ends, {n: targets[n] for n in states})
    except (BudgetExhausted, Stalled) as exc:
        out.message = f"costates first: {type(exc).__name__}"
        return None
    if status != "converged":
        out.message = f"costates first, then the targets moved: {message}"
        return None
    last = whole.points[-1]
    return {**values, **last.solution}


def _case_inputs(space: CostateStarts, runner: PointRunner, x) -> dict:
    """The case's own inputs (its costate parameterization, its other unknowns) at X of a
    start's problem."""
    values = dict(zip(runner.problem.names, map(float, x)))
    if not space.normalized:  # the case's own problem: its variables, and the costates it holds
        held = {n: v for n, v in runner.problem.base_inputs.items() if is_costate(n)}
        return {**held, **values}
    direct = {n: v for n, v in values.items() if n.startswith("costate.")}
    out = space.case_inputs(runner.model, direct)
    out.update({n: v for n, v in values.items() if not n.startswith("costate.")})
    return out


MAX_COASTING = 8  # the times a start may be moved toward coasting before it counts as failed


def _flying(space: CostateStarts, runner: PointRunner, direction: np.ndarray) -> np.ndarray:
    """The start's direction, or the direction moved toward coasting
    (:meth:`CostateStarts.toward_coasting`) until its first trajectory flies; every trial
    counts against MAXNUM."""
    problem = runner.problem
    trial = direction
    for k in range(MAX_COASTING + 1):
        problem.set_parameters(space.direct_inputs(trial))
        ev = problem.evaluate(problem.x0(), record=False)
        if math.isfinite(ev.tau):
            return trial
        trial = space.toward_coasting(direction, k + 1)
    return direction


def _counted(out: StartOutcome, runners, t0) -> StartOutcome:
    for r in runners:
        p = r.problem
        out.runs += len(p.records)
        out.trajectories += p.trajectories
        out.rhs_evaluations += p.rhs_evaluations
        out.steps += p.steps
    out.wall_s = time.perf_counter() - t0
    return out


# --- the study ------------------------------------------------------------------------------
class _Inline(Executor):
    """Starts solved in this process, in the order submitted (``workers: 1``)."""

    def __init__(self, registry, should_stop):
        self.registry, self.should_stop = registry, should_stop

    def submit(self, fn, *args, **kwargs):
        f = Future()
        try:
            f.set_result(fn(*args, registry=self.registry, should_stop=self.should_stop))
        except Cancelled:
            raise
        except BaseException as exc:  # noqa: BLE001 - delivered through the future, as a pool would
            f.set_exception(exc)
        return f


def default_executor(workers: int, registry, should_stop) -> tuple[Executor, bool]:
    """The study executor of ``workers`` processes (in this process for 1), and whether the
    caller owns it (shuts it down)."""
    if workers <= 1:
        return _Inline(registry, should_stop), False
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(START_METHOD)), True


def run_starts(tasks: list[StartTask], executor: Executor, should_stop, on_done) -> tuple[list, str]:
    """Submit every task, call ``on_done(outcome)`` as each ends; a stop request cancels the
    starts not yet begun (those running finish). Returns (outcomes, why it stopped early)."""
    futures = {executor.submit(solve_start, t): t for t in tasks}
    outcomes, stopped = [], ""
    try:
        while futures:
            done, _ = wait(list(futures), timeout=0.2, return_when=FIRST_COMPLETED)
            for f in done:
                task = futures.pop(f)
                try:
                    out = f.result()
                except BrokenProcessPool:
                    raise
                except Cancelled:
                    raise
                except Exception as exc:  # noqa: BLE001 - the start failed; the study goes on
                    out = StartOutcome(task.index, "failed", f"the start raised {fault_text(exc)}", task.method)
                outcomes.append(out)
                on_done(out)
            if futures and should_stop():
                for f in [f for f in futures if f.cancel()]:
                    futures.pop(f)
                stopped = "cancelled"
    except BrokenProcessPool:
        stopped = "a worker process died"
        for f, task in futures.items():
            outcomes.append(StartOutcome(task.index, "failed", stopped, task.method))
    return outcomes, stopped


def rank(outcomes: list[StartOutcome], maximize: bool) -> list[StartOutcome]:
    """The converged starts, best criterion first (ties: the lower start index)."""
    ok = [o for o in outcomes if o.converged and math.isfinite(o.criterion)]
    return sorted(ok, key=lambda o: ((-o.criterion if maximize else o.criterion), o.index))


def distinct_optima(ranked: list[StartOutcome], rel: float = 1e-6) -> list[dict]:
    """Distinct local optima among converged starts: the same number of switches and a
    criterion equal to ``rel`` (relative; the solutions differ within the level-1 tolerance)
    are one optimum."""
    optima: list[dict] = []
    for o in ranked:
        for opt in optima:
            if opt["switches"] == o.switches and abs(opt["criterion"] - o.criterion) <= rel * max(abs(o.criterion), 1e-300):
                opt["starts"].append(o.index)
                break
        else:
            optima.append({"criterion": o.criterion, "final_mass": o.final_mass, "payload_ratio": o.payload_ratio,
                           "switches": o.switches, "starts": [o.index], "inputs": dict(o.inputs)})
    return optima


def run_auto(case: Case, registry: Registry | None = None, observer=None, should_stop=None,
             executor: Executor | None = None) -> Result:
    """Solve the case's level-1 problem with ``costates: auto`` (see the module text)."""
    t0 = time.perf_counter()
    registry = registry or default_registry()
    should_stop = should_stop or (lambda: False)
    spec = case.level1.start
    space = CostateStarts(case, FlightModel(case, registry))
    method = {"homotopy": "homotopy", "both": "homotopy", "multistart": "exact"}[spec.method]
    if not space.normalized:
        method = "exact"  # no coast arcs: nothing to smooth (the loader refuses homotopy there)
    directions = space.draw(np.random.default_rng(spec.seed), spec.samples, multiplier=method == "homotopy")
    tasks = [StartTask(case, i + 1, d, method, os.getpid()) for i, d in enumerate(directions)]

    def note(out: StartOutcome):
        if observer is None:
            return
        text = (f"START {out.index} of {len(tasks)}: {out.status}"
                + (f", {spec.criterion} = {g(out.criterion)}, {out.switches} switches" if out.converged else
                   f" ({out.message})")
                + (f"; homotopy {out.homotopy_steps} steps to epsilon = {out.epsilon:.3g}" if out.method == "homotopy"
                   and out.homotopy_steps else "") + f"; {out.trajectories} trajectories, {out.wall_s:.2f} s")
        observer(SweepNote(text))

    outcomes, stopped = [], ""
    if spec.method == "homotopy":  # one start after the other until one converges
        for task in tasks:
            if should_stop():
                stopped = "cancelled"
                break
            try:
                out = solve_start(task, registry, should_stop)
            except Cancelled:
                stopped = "cancelled"
                break
            outcomes.append(out)
            note(out)
            if out.converged:
                break
    else:
        owned = executor is None
        if owned:
            workers = min(spec.workers or os.cpu_count() or 1, len(tasks))
            executor, owned = default_executor(workers, registry, should_stop)
        try:
            outcomes, stopped = run_starts(tasks, executor, should_stop, note)
        except Cancelled:
            stopped = "cancelled"
        finally:
            if owned:
                executor.shutdown(wait=True, cancel_futures=True)
    outcomes.sort(key=lambda o: o.index)
    ranked = rank(outcomes, spec.maximize)
    optima = distinct_optima(ranked, rel=max(1e-6, 10.0 * case.level1.tolerance))
    info = {"method": spec.method, "samples": spec.samples, "seed": spec.seed, "criterion": spec.criterion,
            "solved": len(outcomes), "converged": len(ranked), "won": min(optima[0]["starts"]) if optima else None,
            "optima": [{k: v for k, v in o.items() if k != "inputs"} for o in optima],
            "starts": [o.to_json() for o in outcomes]}
    counts = [sum(getattr(o, k) for o in outcomes) for k in ("trajectories", "rhs_evaluations", "steps")]
    rescued = None
    if not ranked and not stopped:
        rescued = _rescue(space, outcomes, registry, observer, should_stop)
    if rescued is not None:
        won, problem, status, message = rescued
        info["won"] = won.index
        summary = (f"no start converged on its normalized problem; the case's own problem converged from the "
                   f"closest, start {won.index} (tau = {won.tau:.3g} there)")
        result = result_of(problem, space.own_case(), "level1", status, f"{message}; {summary}", t0)
        return _finish(result, case, info, counts)
    if not ranked:
        best = min((o for o in outcomes if o.flight is not None and math.isfinite(o.tau)), key=lambda o: o.tau,
                   default=None)
        why = "cancelled" if stopped == "cancelled" else "not-converged"
        message = (f"none of the {len(outcomes)} starts converged ({stopped or spec.method})"
                   + (f"; the best, start {best.index}, ended at tau = {best.tau:.3g}: {best.message}; its "
                      "trajectory is kept" if best else ""))
        result = Result(status=why, message=message, case_name=case.name, case_file=case.file, mode="level1",
                        trajectories=counts[0], rhs_evaluations=counts[1], steps=counts[2],
                        wall_s=time.perf_counter() - t0, final_flight=best.flight if best else None)
        result.start = info
        return result
    # the best optimum's lowest start: the criterion's last digits differ from start to start
    won = next(o for o in ranked if o.index == min(optima[0]["starts"]))
    # the winner as the case's own problem: its solver, its parameterization, exact switches
    problem, status, message = _solve_own(space, won.inputs, registry, observer, should_stop)
    summary = (f"start {won.index} of {len(tasks)} won ({spec.method}; {spec.criterion} = {g(won.criterion)} on the "
               f"starts' problem); "
               f"{len(ranked)} of {len(outcomes)} starts converged, {len(optima)} distinct "
               f"optim{'um' if len(optima) == 1 else 'a'}" + (f"; {stopped}" if stopped else ""))
    result = result_of(problem, space.own_case(), "level1", status, f"{message}; {summary}", t0)
    return _finish(result, case, info, counts)


def _finish(result: Result, case: Case, info: dict, counts) -> Result:
    """The case's result with every start's trajectories counted and the start record (with
    the costate inputs of the result, all of them: what a case would give to fly it)."""
    result.case_file = case.file
    if result.final_flight is not None:
        info["costates"] = {n: v for n, v in result.final_flight.inputs.items() if is_costate(n)}
    result.trajectories += counts[0]
    result.rhs_evaluations += counts[1]
    result.steps += counts[2]
    result.start = info
    return result


RESCUES = 3  # the closest unconverged starts tried as the case's own problem when none converged


def _rescue(space: CostateStarts, outcomes, registry, observer, should_stop):
    """No start converged: the case's own problem (its solver and all its unknowns: for
    Example 3 the optimum vehicle parameters too) from the best points of the
    :data:`RESCUES` starts that came closest. Returns (start, problem, status, message) of the
    first that converges, or None."""
    close = sorted((o for o in outcomes if o.inputs and math.isfinite(o.tau)), key=lambda o: o.tau)[:RESCUES]
    for o in close:
        if should_stop():
            return None
        problem, status, message = _solve_own(space, o.inputs, registry, observer, should_stop)
        if status == "converged":
            return o, problem, status, message
    return None


def _solve_own(space: CostateStarts, inputs: dict, registry, observer, should_stop):
    """The case's own level-1 problem from ``inputs``: (problem, status, message)."""
    own = space.own_case()
    merged = dict(own.inputs)
    merged.update(inputs)
    return solve_case(replace(own, inputs=MappingProxyType(merged)), registry, observer, should_stop)


def resolve_costates(case: Case, registry: Registry | None = None, observer=None, should_stop=None):
    """A level-2 or sweep case with ``costates: auto``: its level-1 start problem solved by
    :func:`run_auto` first, then the case with the solution's costates (and level-1 X) as its
    inputs. Returns (that case, None), or (None, the start problem's result) when it did not
    converge."""
    first = run_auto(replace(case, level2=None, sweep=None), registry, observer, should_stop)
    if first.status != "converged" or first.final_flight is None:
        return None, first
    inputs = dict(case.inputs)
    inputs.update({n: v for n, v in first.final_flight.inputs.items() if is_costate(n)})
    inputs.update(first.solution)
    return replace(case, inputs=MappingProxyType(inputs), level1=replace(case.level1, start=None)), first
