"""A Levenberg-Marquardt level-1 solver, written against the public plugin interface only.

It shows everything a solver plugin needs: class data ``description`` and ``options``
(validated from the case file by the workbench), a constructor taking the options as
keywords, and ``solve(problem, x0)`` driving ``problem.evaluate``. The problem gives the
weighted error tau (NBODY eq. (93)), the end-condition values ``y``, the targets and
weights, and the partial-derivative matrix ``G`` (integrated or finite-difference,
chosen by the workbench); it also counts trajectories against MAXNUM and stops on
cancel, so the solver needs no bookkeeping of its own.
"""

from __future__ import annotations

import numpy as np

import workbench.plugin as wb
from workbench.plugin import Option

plugin_api = "1.0"  # the workbench.plugin version this is written for (the registry checks it)


class LevenbergMarquardt:
    description = "Levenberg-Marquardt on the weighted residuals (example third-party plugin)"
    options = (
        Option("mu0", float, 1e-3, low=0.0, description="initial Marquardt damping (times diag(J^T J))"),
        Option("max_iterations", int, 50, low=1, description="outer iterations"),
    )

    def __init__(self, mu0: float = 1e-3, max_iterations: int = 50):
        self.mu0, self.max_iterations = mu0, max_iterations

    def solve(self, problem, x0):
        ev = problem.evaluate(x0, partials=True, flag="N")
        w = problem.weights
        mu = self.mu0
        for _ in range(self.max_iterations):
            if ev.tau < problem.spec.tolerance:
                return wb.SolverOutcome(True, f"converged: tau = {ev.tau:.3g}", ev)
            J = ev.G / w[:, None]
            r = (problem.targets - ev.y) / w
            JtJ = J.T @ J
            while True:
                step = np.linalg.solve(JtJ + mu * np.diag(np.diag(JtJ)), J.T @ r)
                trial = problem.evaluate(ev.x + step, partials=True, flag="N")
                if trial.tau < ev.tau:
                    ev, mu = trial, mu / 3.0
                    break
                mu *= 4.0
                if mu > 1e8:
                    return wb.SolverOutcome(False, f"damping grew without improvement; tau = {ev.tau:.3g}", ev)
        return wb.SolverOutcome(ev.tau < problem.spec.tolerance, f"iteration limit; tau = {ev.tau:.3g}", ev)
