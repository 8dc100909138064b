"""Built-in force models."""

from __future__ import annotations

from workbench.constants import BODIES, mu_of
from workbench.kernels.layout import P_MU, P_RBODY
from workbench.options import Option


class PointMass:
    """Point-mass gravity of the central body, u = -mu/r (eq. (28)).

    The body's mu comes from NBODY's Table I (reciprocal masses, Sun
    2.959122083e-4 AU^3/day^2), unless ``mu`` is given.
    """

    description = "central-body point-mass gravity, eq. (28); Table I constants"
    options = (
        Option("body", str, "sun", choices=tuple(BODIES), description="central body (Table I)"),
        Option("mu", float, None, "m^3/s^2", low=0.0, description="gravitational parameter; "
               "overrides the body's Table I value"),
    )

    def __init__(self, body: str = "sun", mu: float | None = None):
        self.body = body
        self.mu = mu if mu is not None else mu_of(body)

    def configure(self, p):
        p[P_MU] = self.mu
        p[P_RBODY] = BODIES[self.body][2]
