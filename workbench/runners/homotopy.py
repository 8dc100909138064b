"""The smoothing homotopy: from a poor costate start to the fuel-optimal (bang-bang) solution.

The bang-bang engine of eqs. (47)-(49) makes the shooting function Y(X) kinked wherever a
switch appears or vanishes, and its basin of convergence small. The homotopy solves the
smoothed problem of :mod:`wb_builtin.controls.smoothed` instead (a continuous throttle,
penalty weight epsilon; at epsilon = 1 the throttle is smooth and the problem is close to
an energy-optimal one, whose basin is large), then continues in epsilon toward 0 and ends
with the exact switches:

1. the normalized problem (:mod:`.starts`: all direct costates and the cost multiplier
   nu0 on the unit sphere, or nu0 = 1) with the smoothed throttle at epsilon_start (1 by
   default), from the start;
2. the continuation epsilon(s) = epsilon_start (epsilon_end / epsilon_start)^s, s from 0
   to 1 (uniform steps in log epsilon), by the sweep machinery
   (:func:`.sweep.continuation`): each step's X extrapolated (quadratically, through the
   last three solutions), the step sized for a starting level-1 error of 0.1, cut back
   when the start error exceeds 0.5 or the iteration falters;
3. the exact problem (the primer's switches located as events) from the last smoothed
   solution, its costates scaled back onto their unit sphere (the same ray).

The last smoothed solution and the exact one are both kept: their final masses differ by
the penalty's effect, which vanishes with epsilon (the benchmark and the tests compare them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..case.model import StartSpec, SweepSpec
from .points import PointRunner
from .sweep import continuation

EPSILON = "smoothing.epsilon"


def step_control(spec: StartSpec, names: tuple[str, ...] = (EPSILON,)) -> SweepSpec:
    """The continuation's step control: the automatic sweep's (l. 1202), on s in [0, 1]."""
    return SweepSpec("multidimensional", names, ((spec.epsilon,),) * len(names), target_error=0.1, max_error=0.5,
                     first_step=0.1, max_growth=3.0, max_cutbacks=8, fit_order=2, fit_points=3)


#: the target continuation's least step in s: below it the path has met a fold (the targets
#: cannot move on along this family of solutions: Example 2's prograde starts, whose launch
#: speed falls to escape before the radius falls to 0.1 AU)
FOLD_STEP = 1e-4


def move_targets(runner: PointRunner, spec: StartSpec, start: dict, end: dict) -> tuple[str, str]:
    """Continue ``runner``'s problem (its inputs hold a solution for the targets ``start``)
    with the targets moved in a straight line to ``end`` (by name, SI), s from 0 to 1 with
    the homotopy's step control. Returns (status, message) of :func:`.sweep.continuation`;
    its last point holds the solution for ``end``."""
    def path(s):
        if s >= 1.0:
            return {f"target.{n}": v for n, v in end.items()}
        return {f"target.{n}": start[n] + s * (end[n] - start[n]) for n in end}

    runner.points = []
    return continuation(runner, step_control(spec, tuple(end)), path, 0.0, [1.0], 0.1, homotopy=True,
                        min_step=FOLD_STEP)


def epsilon_at(s: float, start: float, end: float) -> float:
    """epsilon(s) = start (end / start)^s: ``start`` at s = 0, ``end`` at s = 1."""
    return float(start * (end / start) ** min(max(s, 0.0), 1.0))


@dataclass
class HomotopyOutcome:
    status: str  # converged | not-converged | failed
    message: str
    x: np.ndarray | None = None  # the smoothed solution at the last epsilon reached
    epsilon: float = math.nan  # the last epsilon solved
    final_mass: float = math.nan  # of that smoothed solution, kg
    steps: int = 0  # continuation points solved (epsilon = 1 included)
    path: list = field(default_factory=list)  # (epsilon, final mass, runs) per point


def thrust_at(s: float, full: float, fraction: float) -> float:
    """The thrust input along the mission continuation: ``fraction`` times the case's
    ``full`` value at s = 0, the case's at s = 1, geometric between (uniform steps in log
    thrust)."""
    return float(full * fraction ** (1.0 - min(max(s, 0.0), 1.0)))


def continue_smoothing(runner: PointRunner, spec: StartSpec, thrust: tuple[str, float] | None = None
                       ) -> HomotopyOutcome:
    """Steps 1-2 on ``runner`` (a :class:`PointRunner` of the smoothed normalized problem
    whose inputs hold the start): solve at epsilon_start, continue to ``spec.epsilon``.
    With ``thrust`` = (stage 1's thrust input, the case's value) the problem at s = 0 has
    ``spec.thrust_start`` times the case's thrust too, and the thrust returns to the case's
    along the same path (:func:`thrust_at`)."""
    runner.points = []
    end = spec.epsilon

    def path(s):
        values = {EPSILON: epsilon_at(s, spec.epsilon_start, end)}
        if thrust is not None:
            values[thrust[0]] = thrust_at(s, thrust[1], spec.thrust_start)
        return values

    x0 = runner.problem.x0()
    runner.start(path(0.0), first=True)
    first = runner.finish(x0, homotopy=0.0)
    if not first.converged:
        return HomotopyOutcome("not-converged", f"the start problem at epsilon = {spec.epsilon_start:g} did not "
                               f"converge ({first.message})")
    runner.keep(first)
    start = (runner.solution_x(first), first)
    status, message = continuation(runner, step_control(spec), path, 0.0, [1.0], 0.1, homotopy=True, start=start)
    solved = [p for p in runner.points if p.converged]
    out = HomotopyOutcome(status, message, steps=len(solved),
                          path=[(p.parameters[EPSILON], p.final_mass, p.runs) for p in solved])
    if solved:
        last = solved[-1]
        out.x = runner.solution_x(last)
        out.epsilon = last.parameters[EPSILON]
        out.final_mass = last.final_mass
    if status == "converged":
        out.message = f"epsilon {spec.epsilon_start:g} -> {end:g} in {len(solved)} steps"
    return out
