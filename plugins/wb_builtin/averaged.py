"""MAESTRO's averaged mean elements (METH 5, CR-132910 l. 1802-1886, AVSTRT l. 1974-1995;
inventory 3.9) as a case-selectable formulation.

Averaging is not a right-hand side the engine's integrators can step: each rate is a
Gauss-Legendre quadrature of Gauss's equations over a whole revolution of the mean conic,
with the case's force terms evaluated at every node. So this formulation flies itself: the
engine generates the stage's Cowell right-hand side (the total acceleration of the force
terms, every plugin included) and :meth:`Averaged.fly` runs the compiled loop of
:mod:`workbench.kernels.propagators` on it (``workbench.propagation.averaged``, its own
Prince-Dormand RK8(7) with steps of about a day; ``model.integrator`` is not used).

With ``start: osculating`` (MAESTRO's AVSTRT) the initial state is osculating: one
revolution is integrated (Encke, rtol 1e-12) and the elements' time average is the mean
state at half a period; the flight's records are that osculating revolution's up to half a
period, then the mean conic's Cartesian states. With ``start: mean`` the initial state's
elements are taken as the mean elements at departure. One coasting stage, no events, no
partials (level 1 uses finite differences).
"""

from __future__ import annotations

from workbench.errors import WorkbenchError
from workbench.options import Option

from .formulations import Cowell


class Averaged:
    """Averaged mean elements (METH 5) with Gauss-Legendre quadrature of order ``nord`` on
    ``intervals`` sub-intervals of the revolution."""

    description = ("averaged mean elements (MAESTRO METH 5): Gauss-Legendre quadrature of Gauss's equations "
                   "over the mean conic, AVSTRT start-up; flies its own compiled loop (l. 1802-1995)")
    options = (
        Option("nord", int, 6, low=2, high=16, description="Gauss-Legendre order NORD (2-16, MAESTRO default 6)"),
        Option("intervals", int, 3, low=1, high=16,
               description="sub-intervals INT of the revolution (1-16, MAESTRO default 3)"),
        Option("start", str, "osculating", choices=("osculating", "mean"),
               description="osculating: the initial state is osculating (AVSTRT start-up over one revolution); "
                           "mean: its elements are the mean elements"),
        Option("rtol", float, 1e-11, low=1e-15, high=1e-3, description="relative tolerance of the mean elements"),
    )
    cartesian = True  # the generated right-hand side is Cowell's (the loop's source of accelerations)
    supports_costates = False
    error_groups = Cowell.error_groups

    def __init__(self, nord=6, intervals=3, start="osculating", rtol=1e-11):
        self.nord, self.intervals, self.start, self.rtol = nord, intervals, start, rtol

    emit_rates = Cowell.emit_rates

    @staticmethod
    def check_case(case) -> str | None:
        """Why the averaged equations cannot fly ``case`` (None: they can)."""
        if len(case.stages) != 1 or case.stages[0].steering != "none" or case.stages[0].thrust_input != "none":
            return "averaged flies one coasting stage (steering: none, no thrust)"
        if case.events:
            return "averaged locates no events (the mean elements step over revolutions); remove events: or fly cowell"
        return None

    def fly(self, model, inputs, sens=()):
        """One coasting stage by the averaged equations: a Flight of Cartesian records."""
        import numpy as np

        from workbench import propagation as P
        from workbench.kernels import elements as EL

        case = model.case
        if sens:
            raise WorkbenchError("model.formulation: averaged carries no sensitivity columns; level 1 uses finite "
                                 "differences")
        problem = self.check_case(case)
        if problem or model.dynamics[0].structure.thrusting:
            raise WorkbenchError(f"model.formulation: {problem or 'averaged flies one coasting stage (no thrust)'}")
        dyn = P.CaseDynamics(case, model=model, inputs=inputs)
        if self.start == "mean":
            t0, mean0, head = 0.0, np.array(EL.from_cartesian(*map(float, dyn.y0[:6]), dyn.mu)), None
        else:
            arc = []
            t0, mean0 = P.mean_start(case, dyn=dyn, arc=arc)
            head = arc
        if dyn.duration <= t0:
            raise WorkbenchError(f"stage[1].duration: averaging needs more than the start-up's half revolution "
                                 f"({t0:.6g} s)")
        run = P.averaged(case, nord=self.nord, intervals=self.intervals, rtol=self.rtol, mean0=mean0, t0=t0,
                         dyn=dyn)
        t, states = run.t, P.mean_states(run, dyn.mu)
        steps = run.steps
        message = "ok"
        if head is not None:
            ta, sa, na = head
            keep = ta < t0
            t, states = np.concatenate([ta[keep], t]), np.concatenate([sa[keep], states])
            steps += na
            message = f"ok (osculating to t = {t0:.6g} s, mean elements after)"
        evaluations = run.steps * 13 * self.nord * self.intervals
        flight = P.as_flight(model, inputs, t, states, steps, message, evaluations)
        flight.mean_elements = (run.t, run.states)  # (e, omega, Omega, i, M, p) at the mean records
        return flight
