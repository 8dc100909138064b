"""The default level-1 solver: Levenberg-Marquardt with a trust region, in scaled variables.

It solves Y(X) = Y-bar as the least-squares problem min 1/2 |r|^2 with the weighted
residuals r = W (Y - Y-bar) of eq. (93) (so |r| = tau; W = diag(1/w), weights of eq. (94))
in the scaled variables z = X / s, s the problem's typical magnitudes
(:meth:`Level1Problem.variable_scales`: canonical length, speed, time and mass of the case,
the costates by their norm in those units). Each iteration takes the step p that
minimizes the linear model |r + J p| within the trust region |p| <= Delta (J = W G diag(s);
Moré's Levenberg-Marquardt step, here by the singular values of J), flies X + s p, and
compares the actual reduction of tau^2 with the predicted one (ratio rho):

* rho > 0.75 with a step on the boundary: Delta doubles, up to ``max_step``;
* rho < 0.25, or a trajectory that fails: Delta shrinks to a quarter of the step;
* the trial becomes the new point when rho > ``accept``.

Every step is capped (|p| <= ``max_step`` in scaled units: one canonical unit by default),
so no iteration flies to X ~ 1e24 as an undamped Newton step can. The iteration stops
converged at tau < TOLER, and otherwise with a message saying why: the trust region shrank
below ``min_step`` (tau's noise floor or a local minimum), the gradient |J^T r| / |r| fell
below ``gradient_tolerance`` (a local minimum of tau that is not a solution), or tau fell by
less than 0.1 % in ``stall_iterations`` accepted steps. MAXNUM and stop requests are the
problem's (every trajectory counts).

With finite-difference partials the trial flies alone; G is formed (n more trajectories)
only once the trial is accepted.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.options import Option


# the runners (and the engine and kernels under them) load when a run needs them, not
# when the loader reads this plugin's options: `workbench validate` stays quick
def SolverOutcome(*args, **kw):
    from workbench.runners.level1 import SolverOutcome as real

    return real(*args, **kw)


def trust_region_step(J: np.ndarray, r: np.ndarray, radius: float, rcond: float = 1e-12):
    """The step p minimizing |r + J p| subject to |p| <= radius (Moré 1978).

    From the SVD J = U S V^T: the Gauss-Newton step p0 = -V S^+ U^T r (least squares, the
    singular values below ``rcond`` S_max dropped) if it fits; otherwise
    p(mu) = -V diag(S / (S^2 + mu)) U^T r with |p(mu)| = radius, mu found by Newton's method
    on 1/|p(mu)| (monotone, converges from the left). Returns (p, predicted |r + J p|^2)."""
    U, S, Vt = np.linalg.svd(J, full_matrices=False)
    b = U.T @ r
    keep = S > rcond * (S[0] if S.size else 0.0)
    S = np.where(keep, S, 0.0)  # the dropped directions take no part in the step
    coef = np.where(keep, b / np.where(keep, S, 1.0), 0.0)
    p = -(Vt.T @ coef)

    def q_of(mu):
        d = S * S + mu
        return np.divide(S * b, d, out=np.zeros_like(d), where=d > 0.0), d

    norm = float(np.linalg.norm(p))
    if norm > radius:
        mu = 0.0
        for _ in range(60):
            q, d = q_of(mu)
            qn = float(np.linalg.norm(q))
            if qn <= 0.0:
                break
            # phi(mu) = 1/|q| - 1/radius rises from phi(0) < 0 through the root, nearly linearly:
            # d|q|/dmu = -sum q_i^2 / d_i / |q|, so dphi/dmu = sum q_i^2 / d_i / |q|^3 > 0
            phi = 1.0 / qn - 1.0 / radius
            if abs(phi) < 1e-10 / radius:
                break
            dphi = float(np.sum(np.divide(q * q, d, out=np.zeros_like(d), where=d > 0.0))) / qn ** 3
            if not dphi > 0.0:
                break
            mu = max(mu - phi / dphi, 0.0)
        p = -(Vt.T @ q_of(mu)[0])
        pn = float(np.linalg.norm(p))
        if pn > radius and pn > 0.0:
            p *= radius / pn
    predicted = float(np.sum((r + J @ p) ** 2))
    return p, predicted


class TrustRegion:
    """Levenberg-Marquardt trust-region solver on the scaled, weighted level-1 problem."""

    description = "Levenberg-Marquardt trust region in scaled variables, capped steps (the default)"
    options = (
        Option("initial_step", float, 0.1, low=1e-8, description="initial trust radius, in scaled units "
               "(canonical units; the costates as a fraction of their norm)"),
        Option("max_step", float, 1.0, low=1e-6, description="largest step, in scaled units"),
        Option("min_step", float, 1e-13, low=0.0, description="the iteration has stalled when the trust "
               "radius falls below this (scaled units)"),
        Option("accept", float, 1e-4, low=0.0, high=0.25, description="least ratio of actual to predicted "
               "reduction of tau^2 for a step to be taken"),
        Option("gradient_tolerance", float, 1e-12, low=0.0, description="stalled at a local minimum when "
               "|J^T r| / |r| falls below this"),
        Option("stall_iterations", int, 25, low=2, description="accepted steps in a row that reduce tau by "
               "less than 0.1 % before the iteration counts as stalled"),
    )

    def __init__(self, initial_step=0.1, max_step=1.0, min_step=1e-13, accept=1e-4, gradient_tolerance=1e-12,
                 stall_iterations=25):
        self.initial_step, self.max_step, self.min_step = initial_step, max_step, min_step
        self.accept, self.gradient_tolerance, self.stall_iterations = accept, gradient_tolerance, stall_iterations

    def solve(self, problem, x0):
        tol = problem.spec.tolerance
        x0 = np.asarray(x0, dtype=float)
        ev = problem.evaluate(x0, partials=True, flag="N")
        if not math.isfinite(ev.tau):
            return SolverOutcome(False, f"the first trajectory failed: {ev.flight.message}", ev)
        s = problem.variable_scales(x0)
        w = problem.weights
        radius = min(self.initial_step, self.max_step)
        slow = iterations = 0
        while True:
            if ev.tau < tol:
                return SolverOutcome(True, f"converged: tau = {ev.tau:.3g} < {tol:g} ({iterations} steps)", ev)
            if ev.G is None:
                ev = problem.evaluate(ev.x, partials=True, flag="N")
                if ev.G is None or not np.all(np.isfinite(ev.G)):
                    return SolverOutcome(False, f"no partial derivatives at the best point (tau = {ev.tau:.3g}): "
                                         f"{ev.flight.message}", ev)
            r = (ev.y - problem.targets) / w
            J = ev.G * s[None, :] / w[:, None]
            if not np.all(np.isfinite(J)):
                return SolverOutcome(False, f"stalled at tau = {ev.tau:.3g}: the partial derivatives are not "
                                     "finite", ev)
            grad = float(np.linalg.norm(J.T @ r))
            if grad <= self.gradient_tolerance * ev.tau:
                return SolverOutcome(False, f"stalled at tau = {ev.tau:.3g}: a local minimum of the error "
                                     f"(|J^T r| / |r| = {grad / ev.tau:.2g}), not a solution; try other costates "
                                     "(costates: auto)", ev)
            try:
                p, predicted = trust_region_step(J, r, radius)
            except np.linalg.LinAlgError:
                return SolverOutcome(False, f"stalled at tau = {ev.tau:.3g}: the SVD of the partials failed", ev)
            pnorm = float(np.linalg.norm(p))
            trial = self._trial(problem, ev.x + s * p)
            iterations += 1
            before = ev.tau ** 2
            pred = before - predicted
            rho = (before - trial.tau ** 2) / pred if math.isfinite(trial.tau) and pred > 0.0 else -math.inf
            if rho < 0.25:
                radius = 0.25 * pnorm
            elif rho > 0.75 and pnorm > 0.99 * radius:
                radius = min(2.0 * radius, self.max_step)
            if rho > self.accept:
                slow = slow + 1 if trial.tau > 0.999 * ev.tau else 0
                ev = trial
                if slow >= self.stall_iterations and ev.tau >= tol:
                    return SolverOutcome(False, f"stalled at tau = {ev.tau:.3g}: tau fell by less than 0.1 % in "
                                         f"{slow} steps (a local minimum of the error, or the integrator's noise "
                                         f"floor above the tolerance {tol:g})", ev)
            if radius < self.min_step and ev.tau >= tol:
                return SolverOutcome(False, f"stalled at tau = {ev.tau:.3g}: the trust region shrank to "
                                     f"{radius:.2g} (scaled units) without reducing the error (the integrator's "
                                     f"noise floor above the tolerance {tol:g}, or a local minimum)", ev)

    @staticmethod
    def _trial(problem, x):
        """Fly a trial point: with its partials when they are integrated (one trajectory),
        alone with finite differences (G follows once the trial is accepted)."""
        if problem.integrated:
            return problem.evaluate(x, partials=True, flag="N")
        trial = problem.evaluate(x, defer=True)
        if trial.record is not None:
            trial.record.flag = "N"
        problem.publish(trial)
        return trial
