"""MAESTRO's multiconic method (METH 6) as a case-selectable formulation that flies itself
(:mod:`workbench.multiconic`): fixed steps of central conics, the secondary body's pull by
Byrnes and Hooper's straight-line-back, conic-forward device, the other bodies' terms as
step-averaged accelerations and (with ``oblateness``) the central J2 term in sub-steps of
the central conic (:mod:`workbench.multiconic`).

Multiconic is its own force model (MULCON's eq. (1)): the case's force terms must be a
``point-mass`` for the central body, an ``n-body`` term listing the secondary (and any
other bodies, e.g. the Sun) and, for ``oblateness: true``, the ``oblate-earth`` term, whose
J2 and radius it takes; the flight is one coasting stage and ``model.integrator`` is not
used (a fixed step, MAESTRO's compute interval DELT).
"""

from __future__ import annotations

from workbench.errors import WorkbenchError
from workbench.options import Option

from .formulations import Cowell


def bodies_and_j2(case, oblateness: bool):
    """The multiconic's attracting bodies from the case's ``n-body`` term: [(name, mu m^3/s^2)]
    other than the central body, scaled by the term's ``xmass``; and the ``oblate-earth``
    term's (J2, radius m) when ``oblateness`` and the case has one, else None."""
    from workbench.constants import mu_of

    nb = next(f for f in case.forces if f.name == "n-body")
    xmass = float(nb.options.get("xmass", 1.0))
    bodies = [(b, xmass * mu_of(b)) for b in nb.options["bodies"] if b != case.central_body]
    ob = next((f for f in case.forces if f.name == "oblate-earth"), None)
    if not oblateness or ob is None:
        return bodies, None
    from workbench.kernels.oblate_earth import AE, J2

    return bodies, (float(ob.options.get("j2", J2)), float(ob.options.get("radius", AE)))


class Multiconic:
    """Multiconic (METH 6): sums of conics in fixed steps (l. 5172-5264)."""

    description = ("multiconic (MAESTRO METH 6): central conics in fixed steps, the secondary's pull by the "
                   "straight-line-back, conic-forward device, averaged third-body terms, J2 in sub-steps of the conic (l. 5172-5264)")
    options = (
        Option("step", float, 3600.0, "s", low=1.0, description="the fixed step, MAESTRO's compute interval DELT"),
        Option("secondary", str, "moon", description="the close body flown by its own conic (an n-body body)"),
        Option("oblateness", bool, False,
               description="the central body's J2 (the oblate-earth term's) in sub-steps of the central conic (KOBLE)"),
        Option("j2_fraction", float, 0.01, low=1e-4, high=1.0,
               description="the J2 sub-step as a fraction of the local dynamical time sqrt(r^3/mu)"),
    )
    cartesian = True  # the generated right-hand side is Cowell's (unused by the flight: multiconic is its own model)
    supports_costates = False
    error_groups = Cowell.error_groups
    emit_rates = Cowell.emit_rates

    def __init__(self, step=3600.0, secondary="moon", oblateness=False, j2_fraction=0.01):
        self.step, self.secondary, self.oblateness, self.j2_fraction = step, secondary, oblateness, j2_fraction

    @staticmethod
    def check_case(case, form=None) -> str | None:
        """Why the multiconic method cannot fly ``case`` (None: it can)."""
        st = case.stages
        if len(st) != 1 or st[0].steering != "none" or st[0].thrust_input != "none" or case.events:
            return "multiconic flies one coasting stage (steering: none, no thrust, no events)"
        names = [f.name for f in case.forces]
        if set(names) - {"point-mass", "n-body", "oblate-earth"} or "n-body" not in names:
            return (f"multiconic is its own force model (point-mass, n-body with the secondary, oblate-earth for "
                    f"J2); the case has {', '.join(names)}")
        opts = dict(case.formulation.options) if form is None else {"secondary": form.secondary,
                                                                    "oblateness": form.oblateness}
        bodies = next(f for f in case.forces if f.name == "n-body").options["bodies"]
        secondary = opts.get("secondary", "moon")
        if secondary not in bodies or secondary == case.central_body:
            return f"secondary {secondary!r} is not among the n-body term's bodies ({', '.join(bodies)})"
        if opts.get("oblateness") and "oblate-earth" not in names:
            return "oblateness needs the oblate-earth force term (its J2 and radius)"
        return None

    def fly(self, model, inputs, sens=()):
        """One coasting stage by :func:`workbench.multiconic.propagate`."""
        import numpy as np

        from workbench import multiconic, propagation as P

        case = model.case
        problem = self.check_case(case, self)
        if problem or sens or model.dynamics[0].structure.thrusting:
            raise WorkbenchError(f"model.formulation: {problem or 'multiconic flies one coasting stage, no partials'}")
        bodies, j2 = bodies_and_j2(case, self.oblateness)
        dyn = P.CaseDynamics(case, model=model, inputs=inputs)
        epoch = float(inputs.get("epoch", 0.0))
        center = case.central_body

        def ephemeris(body, t):
            s = np.array(model.ephemeris.state(body, center, epoch + t), dtype=float)
            if case.dimensions == 2:
                s[2] = s[5] = 0.0
            return s

        t, states = multiconic.propagate(dyn.mu, dyn.y0, dyn.duration, self.step, bodies, ephemeris,
                                         secondary=self.secondary, j2=j2, j2_fraction=self.j2_fraction)
        n = len(t) - 1
        return P.as_flight(model, inputs, t, states, n, "ok", evaluations=0)
