"""Point-mass gravity of the central body, u = -mu/r (TN D-7543, eq. (28)).

Kernels: the acceleration ``-mu R / r^3``; its Jacobian, the gravity gradient
``da/dR = mu/r^3 (3 R R^T / r^2 - I)``; the adjoint fast path
``(da/dR)^T Lambda = mu/r^3 (3 (Lambda.R) R / r^2 - Lambda)`` (so that the costate
equation is eq. (46b)); and the Hessian of Lambda . a,
``d/dR_k [(da/dR)^T Lambda]_i = 3 mu (L_k R_i + L_i R_k + (L.R) delta_ik) / r^5
- 15 mu (L.R) R_i R_k / r^7``.
"""

from __future__ import annotations

import math

from workbench.constants import BODIES, mu_of
from workbench.kernels.gravity import add_gradient, add_hessian, gradient_times
from workbench.plugin import ForceKernels, ForceTerm, Option, kernel


@kernel
def acceleration(t, y, u, p, o, d, od):
    mu = p[o]
    x, yy, z = y[0], y[1], y[2]
    r2 = x * x + yy * yy + z * z
    r3 = r2 * math.sqrt(r2)
    return -mu * x / r3, -mu * yy / r3, -mu * z / r3


@kernel
def vjp(t, y, u, L, p, o, d, od):
    v = gradient_times(p[o], y[0], y[1], y[2], L)
    return v[0], v[1], v[2], 0.0, 0.0, 0.0, 0.0


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    add_gradient(p[o], y[0], y[1], y[2], J)


@kernel
def hessian(t, y, u, L, p, o, d, od, H):
    add_hessian(p[o], y[0], y[1], y[2], L, H)


class PointMass(ForceTerm):
    """Point-mass gravity of the central body, eq. (28); Table I constants.

    The body's mu comes from NBODY's Table I (reciprocal masses, Sun 2.959122083e-4
    AU^3/day^2), unless ``mu`` is given. It defines the central body of the case (mu and
    the reference radius of the altitude) and stays in NBODY's reduced adjoints.
    """

    description = "central-body point-mass gravity, eq. (28); Table I constants"
    options = (
        Option("body", str, "sun", choices=tuple(BODIES), description="central body (Table I)"),
        Option("mu", float, None, "m^3/s^2", low=0.0, description="gravitational parameter; "
               "overrides the body's Table I value"),
    )
    kernels = ForceKernels(acceleration, jacobian, hessian, vjp, depends=("r",))
    nbody_adjoint = True
    central = True

    def __init__(self, body: str = "sun", mu: float | None = None):
        super().__init__(body=body, mu=mu if mu is not None else mu_of(body))

    def option_values(self, inputs, label):
        """After a sphere-of-influence origin shift (the flight sets the input ``origin.body``)
        the central body is the new origin, with its Table I mass."""
        values = super().option_values(inputs, label)
        center = inputs.get("origin.body")
        if center is not None:
            from .nbody import _name_of

            body = _name_of(center)
            if body != self.body:
                values["mu"], values["body"] = mu_of(body), body
        return values

    def parameters(self, values):
        return (values["mu"],)

    def header(self, values):
        return {"mu": values["mu"], "radius": BODIES[values["body"]][2]}
