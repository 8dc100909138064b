"""Built-in level-1 solvers: NBODY's hybrid iterator and scipy's root finders."""

from __future__ import annotations

import numpy as np

from workbench.options import Option


# the runners (and the engine and kernels under them) load when a run needs them, not
# when the loader reads this plugin's options: `workbench validate` stays quick
def SolverOutcome(*args, **kw):
    from workbench.runners.level1 import SolverOutcome as real

    return real(*args, **kw)


def univariate_cycle(*args, **kw):
    from workbench.runners.univariate import univariate_cycle as real

    return real(*args, **kw)


class NbodyHybrid:
    """NBODY's hybrid iterator (TN D-7543, eqs. (93)-(98), l. 846-890).

    * Linear correction (damped Newton-Raphson) when tau <= tau* (ERSTAR):
      dX = chi G^-1 (Y-bar - Y), eq. (98); chi is halved on each failure to reduce tau
      and reset to 1 after a success; G is regenerated after every improvement (flag N).
    * Univariate search when tau > tau*, or when linear correction bogs down (``max_cutbacks``
      halvings of chi without improvement): each x_j in turn, the increment grown until
      tau rises after falling, then the next variable; each cycle starts with increments
      reduced by ``search_shrink`` (flag E at the start of each search sequence).
    * The search yields to linear correction when tau < tau* or when it fails to halve
      tau within 15 N trajectories (the 15N rule). Its increments are capped at
      ``max_increment`` typical magnitudes of each variable (beyond NBODY, whose doubling
      had no bound).
    * When both have failed in turn, linear correction runs with chi = 1 and no test as
      a last-ditch effort (flag P).
    """

    description = "NBODY hybrid iterator: univariate search + damped Newton (eqs. 93-98)"
    options = (
        Option("max_cutbacks", int, 8, low=1, description="halvings of chi before linear correction is "
               "judged to have bogged down"),
        Option("search_shrink", float, 0.3, low=1e-3, high=0.99, description="factor on the univariate "
               "increments after each full cycle"),
        Option("last_ditch_runs", int, 6, low=0, description="undamped Newton runs (flag P) before giving up"),
        Option("max_increment", float, 1.0, low=1e-6, description="largest univariate increment, in typical "
               "magnitudes of the variable (the case's canonical units; NBODY's doubling had no cap)"),
    )

    def __init__(self, max_cutbacks=8, search_shrink=0.3, last_ditch_runs=6, max_increment=1.0):
        self.max_cutbacks = max_cutbacks
        self.search_shrink = search_shrink
        self.last_ditch_runs = last_ditch_runs
        self.max_increment = max_increment

    def solve(self, problem, x0):
        tol, erstar = problem.spec.tolerance, problem.spec.erstar
        first = problem.evaluate(x0, partials=True, flag="N")
        ev = first
        if ev.tau == np.inf:
            return SolverOutcome(False, f"the first trajectory failed: {ev.flight.message}", ev)
        steps = np.array([problem.spec.search_step * (abs(v) if v != 0 else
                          problem_scale(problem, j)) for j, v in enumerate(x0)])
        cap = self.max_increment * problem.variable_scales(x0)
        failed_newton = failed_search = False
        while True:
            if ev.tau < tol:
                return SolverOutcome(True, f"converged: tau = {ev.tau:.3g} < {tol:g}", ev)
            if failed_newton and failed_search:
                return self._last_ditch(problem, ev, tol)
            if (ev.tau > erstar and not failed_search) or failed_newton:
                flown = problem.trajectories
                ev, improved_enough = self._search(problem, ev, steps, erstar, cap)
                # a search that could fly nothing new (its increments vanished) has failed too
                failed_search = not improved_enough or problem.trajectories == flown
                failed_newton = False
                if ev.G is None and ev.tau >= tol:
                    ev = problem.evaluate(ev.x, partials=True, flag="N")
                continue
            # tau <= tau*, or the search has just failed above tau*: linear correction
            # (control passes between the schemes, l. 886-888)
            ev, ok = self._newton(problem, ev)
            if not ok:
                failed_newton = True
            else:
                failed_search = False

    def _newton(self, problem, ev):
        """One linear-correction cycle from ``ev`` (which has G): True on improvement."""
        chi = 1.0
        step = _newton_step(ev.G, problem.targets - ev.y)
        if step is None:
            return ev, False  # G is not finite or has no usable least-squares solution
        for _ in range(self.max_cutbacks + 1):
            if problem.integrated:
                trial = problem.evaluate(ev.x + chi * step, partials=True, flag="N")
            else:
                # finite differences: fly the trial alone, and pay for the n perturbation
                # flights only once it has reduced tau (it is then the new reference)
                trial = problem.evaluate(ev.x + chi * step, defer=True)
                if trial.tau < problem.spec.tolerance:
                    problem.publish(trial)  # converged: no G needed
                    return trial, True
                if trial.tau < ev.tau:
                    if trial.record is not None:
                        trial.record.flag = "N"  # it is the reference of the next G
                    problem.publish(trial)
                    trial = problem.evaluate(trial.x, partials=True, flag="N")
                else:
                    problem.publish(trial)
            if trial.tau < ev.tau and trial.G is not None:
                return trial, True
            chi *= 0.5
        return ev, False

    def _search(self, problem, ev, steps, erstar, cap):
        """Univariate search (the routine level 2 shares, l. 1143); returns (best evaluation,
        halved tau within 15N or reached tau*)."""
        start_tau = ev.tau
        budget = 15 * len(ev.x)
        used = [0]

        def trial(x, best):
            t = problem.evaluate(x, flag="E" if used[0] == 0 else "")  # E: start of a search sequence
            used[0] += 1
            return t

        while used[0] < budget:
            tried = used[0]
            ev, reached = univariate_cycle(trial, ev, steps, lambda c, b: c.tau < b.tau,
                                           may_try=lambda: used[0] < budget, done=lambda b: b.tau < erstar,
                                           skipped=problem.check, cap=cap)
            if reached:
                return ev, True
            if used[0] == tried:
                # every increment is lost against X (after a Newton step to X ~ -6e24, say):
                # shrinking them further tries nothing either; the search has failed
                break
            steps *= self.search_shrink
            if ev.tau < 0.5 * start_tau:
                return ev, True
        return ev, ev.tau < 0.5 * start_tau

    def _last_ditch(self, problem, ev, tol):
        best = ev
        for _ in range(self.last_ditch_runs):
            if ev.G is None:
                break
            step = _newton_step(ev.G, problem.targets - ev.y, exact=True)
            if step is None:
                break
            ev = problem.evaluate(ev.x + step, partials=True, flag="P")
            if ev.tau < best.tau:
                best = ev
            if ev.tau < tol:
                return SolverOutcome(True, f"converged in the last-ditch mode: tau = {ev.tau:.3g}", ev)
        return SolverOutcome(False, f"both schemes bogged down; best tau = {best.tau:.3g}", best)


def _newton_step(G, residual, exact=False):
    """dX of eq. (98) with chi = 1: G^-1 (Y-bar - Y); the least-squares step where G is
    singular (unless ``exact``); None where G or the residual is not finite or LAPACK
    fails (SVD not converging), or the step is not finite."""
    if G is None or not (np.all(np.isfinite(G)) and np.all(np.isfinite(residual))):
        return None
    try:
        step = np.linalg.solve(G, residual)
    except np.linalg.LinAlgError:
        if exact:
            return None
        try:
            step = np.linalg.lstsq(G, residual, rcond=None)[0]
        except np.linalg.LinAlgError:
            return None
    return step if np.all(np.isfinite(step)) else None


def problem_scale(problem, j):
    from workbench import quantities as Q

    return Q.get(problem.names[j]).scale


class ScipyRoot:
    """scipy.optimize.root on the weighted residuals W (Y - Y-bar), with the problem's
    partials (integrated or finite-difference) as the Jacobian."""

    description = "scipy.optimize.root (hybr, lm) on the weighted end-condition residuals"
    options = (
        Option("method", str, "hybr", choices=("hybr", "lm"), description="scipy root method"),
    )

    def __init__(self, method="hybr"):
        self.method = method

    def solve(self, problem, x0):
        from scipy.optimize import root

        scale = np.array([abs(v) if v != 0 else problem_scale(problem, j) for j, v in enumerate(x0)])
        tol = problem.spec.tolerance

        class _Done(Exception):
            pass

        def fun(u):
            ev = problem.evaluate(u * scale, partials=True, flag="N")
            if ev.tau < tol:
                raise _Done()
            r = (ev.y - problem.targets) / problem.weights
            J = ev.G * scale[None, :] / problem.weights[:, None]
            return r, J

        try:
            sol = root(fun, x0 / scale, jac=True, method=self.method, options={"xtol": 1e-12})
            msg = sol.message
        except _Done:
            msg = "converged"
        best = problem.best
        ok = best is not None and best.tau < tol
        return SolverOutcome(ok, f"{msg}; tau = {best.tau:.3g}" if best else msg, best)
