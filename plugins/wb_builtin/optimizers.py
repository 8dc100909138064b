"""Built-in level-2 optimizers: NBODY's univariate scheme and scipy.optimize.minimize.

An optimizer gets a :class:`workbench.runners.level2.Level2Problem` ``l2`` and returns a
:class:`workbench.runners.level2.OptimizerOutcome`. It evaluates ``l2.evaluate(z)``
(a :class:`~workbench.runners.level2.Level2Evaluation` with ``value`` = Gamma and ``score``,
the minimized form, or None where level 1 fails) or ``l2.score(z)``; MAXNUM and
cancellation end it by exceptions that the runner handles.
"""

from __future__ import annotations

import numpy as np

from workbench.options import Option


# the runners (and the engine and kernels under them) load when a run needs them, not
# when the loader reads this plugin's options: `workbench validate` stays quick
def OptimizerOutcome(*args, **kw):
    from workbench.runners.level2 import OptimizerOutcome as real

    return real(*args, **kw)


def univariate_cycle(*args, **kw):
    from workbench.runners.univariate import univariate_cycle as real

    return real(*args, **kw)


class NbodyUnivariate:
    """NBODY's level-2 optimizer (TN D-7543, l. 1139-1153): the univariate search of level 1
    (the same routine, :func:`workbench.runners.univariate.univariate_cycle`) over Z.

    Each z_i in turn is moved by its increment (initially PERT2 z_i), the increment doubled
    while Gamma improves and reversed once if the first move is worse; level 1 is re-solved at
    every change of Z from the linear extrapolation X(Z), a change being cut back while it
    gives an initial level-1 error above 0.3 (l. 1153). After each complete cycle over Z the
    criterion is compared with the previous cycle's, and the optimization ends when
    |(Gamma_{i+1} - Gamma_i) / Gamma_{i+1}| < |TOL2| (eq. (134)).

    A cycle that improves nothing while its increments are still coarser than the initial
    PERT2 z_i is not compared (eq. (134) would read it as convergence although the optimum
    was only stepped over): the next cycle starts from the halved increments, so PERT2 sets
    the resolution in Z to which the optimum is located.
    """

    description = "NBODY univariate search over Z with convergence eq. (134)"
    options = (
        Option("max_cycles", int, 60, low=1, description="complete cycles over Z before giving up"),
        Option("search_shrink", float, 1.0, low=1e-3, high=1.0, description="factor on the increments "
               "after each cycle (1: only the halving of the search itself)"),
    )

    def __init__(self, max_cycles=60, search_shrink=1.0):
        self.max_cycles = max_cycles
        self.search_shrink = search_shrink

    def optimize(self, l2):
        best = l2.evaluate(l2.z0())
        if best is None:
            return OptimizerOutcome(False, "level 1 did not converge at the initial Z", None)
        steps = l2.initial_steps()
        previous = None
        resolution = np.abs(l2.initial_steps())
        for cycle in range(1, self.max_cycles + 1):
            before = best
            best, _ = univariate_cycle(lambda z, b: l2.evaluate(z, toward=b), best, steps,
                                       lambda c, b: c.score < b.score, point=lambda e: e.z, skipped=l2.check)
            if best is before and np.any(np.abs(steps) > resolution):
                steps *= self.search_shrink
                continue  # stepped over the optimum: refine before comparing
            if previous is not None:
                change = abs((best.value - previous) / best.value) if best.value else abs(best.value - previous)
                if change < l2.tolerance:  # eq. (134)
                    return OptimizerOutcome(True, f"converged after {cycle} cycles: |dGamma/Gamma| = "
                                            f"{change:.3g} < {l2.tolerance:g} (eq. 134)", best)
            previous = best.value
            steps *= self.search_shrink
        return OptimizerOutcome(False, f"{self.max_cycles} cycles without meeting eq. (134)", best)


class ScipyMinimize:
    """scipy.optimize.minimize on the level-2 score (-Gamma to maximize, Gamma to minimize),
    Z scaled by its initial values, with the bounds of ``level2.vary``. Gamma is asked for at
    the Z scipy chooses: a Z too far for the extrapolated level-1 start is reached through
    halfway points. The minimized function is the score over |Gamma(Z0)| (scipy's methods
    want magnitudes near 1); TOL2 is the tolerance on it, ``xtol`` the one on Z/|Z0|."""

    description = "scipy.optimize.minimize (Nelder-Mead, Powell, SLSQP with bounds) over Z"
    options = (
        Option("method", str, "Nelder-Mead", choices=("Nelder-Mead", "Powell", "SLSQP"),
               description="scipy minimize method"),
        Option("xtol", float, 1e-4, low=0.0, description="tolerance on Z relative to its initial values"),
        Option("maxiter", int, 200, low=1, description="iterations of the method"),
        Option("step", float, 1e-3, low=1e-12, description="SLSQP finite-difference step, relative to Z0 "
               "(large enough to rise above the level-1 tolerance)"),
    )

    def __init__(self, method="Nelder-Mead", xtol=1e-4, maxiter=200, step=1e-3):
        self.method, self.xtol, self.maxiter, self.step = method, xtol, maxiter, step

    def optimize(self, l2):
        from scipy.optimize import minimize

        first = l2.evaluate(l2.z0())
        if first is None:
            return OptimizerOutcome(False, "level 1 did not converge at the initial Z", None)
        scale = l2.scales
        norm = abs(first.value) or 1.0
        bounds = None
        if np.isfinite(l2.lower).any() or np.isfinite(l2.upper).any():
            bounds = [(lo / s if np.isfinite(lo) else None, hi / s if np.isfinite(hi) else None)
                      for lo, hi, s in zip(l2.lower, l2.upper, scale)]
        options = {"maxiter": self.maxiter}
        if self.method == "Nelder-Mead":
            options.update(xatol=self.xtol, fatol=l2.tolerance)
        elif self.method == "Powell":
            options.update(xtol=self.xtol, ftol=l2.tolerance)
        else:
            options.update(ftol=l2.tolerance, eps=self.step)
        res = minimize(lambda u: l2.score(u * scale) / norm, l2.z0() / scale, method=self.method,
                       bounds=bounds, options=options)
        return OptimizerOutcome(bool(res.success), f"scipy {self.method}: {res.message}", l2.best)
