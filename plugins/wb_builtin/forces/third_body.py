"""A third body on a simple ephemeris: at rest, or on a uniform circular orbit about the
central body.

``a = -mu_b [ (R - R_b) / |R - R_b|^3 + R_b / |R_b|^3 ]``: the direct attraction and the
indirect term of the central body's acceleration toward the body (the classical
perturbing function of a third body, e.g. Battin, *An Introduction to the Mathematics and
Methods of Astrodynamics*, sec. 8.4). ``R_b(t) = rho (cos th, sin th cos i, sin th sin i)``
with ``th = phase + 2 pi t / period`` (``period = 0``: fixed). Jacobian, Hessian and the
adjoint fast path are those of a point mass at R_b (the indirect term does not depend on
R). The n-body perturbations from a JPL ephemeris are a separate term; this one serves
checks, benchmarks and quick studies. NBODY kept the bodies it integrated in its adjoint
equations, so this term stays in the reduced set.
"""

from __future__ import annotations

import math

from workbench.constants import BODIES, mu_of
from workbench.kernels.gravity import add_gradient, add_hessian, gradient_times
from workbench.plugin import ForceKernels, ForceTerm, Option, kernel


@kernel
def body_position(t, p, o):
    rho, period, phase, inc = p[o + 1], p[o + 2], p[o + 3], p[o + 4]
    th = phase + (2.0 * math.pi * t / period if period != 0.0 else 0.0)
    return rho * math.cos(th), rho * math.sin(th) * math.cos(inc), rho * math.sin(th) * math.sin(inc)


@kernel
def acceleration(t, y, u, p, o, d, od):
    mu = p[o]
    bx, by, bz = body_position(t, p, o)
    dx, dy, dz = y[0] - bx, y[1] - by, y[2] - bz
    d2 = dx * dx + dy * dy + dz * dz
    d3 = d2 * math.sqrt(d2)
    b2 = bx * bx + by * by + bz * bz
    b3 = b2 * math.sqrt(b2)
    return -mu * (dx / d3 + bx / b3), -mu * (dy / d3 + by / b3), -mu * (dz / d3 + bz / b3)


@kernel
def vjp(t, y, u, L, p, o, d, od):
    b = body_position(t, p, o)
    v = gradient_times(p[o], y[0] - b[0], y[1] - b[1], y[2] - b[2], L)
    return v[0], v[1], v[2], 0.0, 0.0, 0.0, 0.0


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    b = body_position(t, p, o)
    add_gradient(p[o], y[0] - b[0], y[1] - b[1], y[2] - b[2], J)


@kernel
def hessian(t, y, u, L, p, o, d, od, H):
    b = body_position(t, p, o)
    add_hessian(p[o], y[0] - b[0], y[1] - b[1], y[2] - b[2], L, H)


class ThirdBody(ForceTerm):
    """A third body at rest or on a uniform circular orbit about the central body."""

    description = "third-body perturbation, the body at rest or on a circular orbit (direct + indirect terms)"
    options = (
        Option("body", str, "sun", choices=tuple(BODIES), description="the body (Table I mass)"),
        Option("mu", float, None, "m^3/s^2", low=0.0, description="gravitational parameter; overrides the body's"),
        Option("distance", float, 1.495978730e11, "m", low=1.0, description="distance from the central body"),
        Option("period", float, 0.0, "s", description="period of its circular orbit (0: at rest)"),
        Option("phase", float, 0.0, "deg", description="argument of the body at t = 0"),
        Option("inclination", float, 0.0, "deg", description="inclination of its orbit to the x-y plane"),
    )
    kernels = ForceKernels(acceleration, jacobian, hessian, vjp, depends=("r", "t"))
    nbody_adjoint = True

    def __init__(self, body="sun", mu=None, distance=1.495978730e11, period=0.0, phase=0.0, inclination=0.0):
        super().__init__(body=body, mu=mu if mu is not None else mu_of(body), distance=distance, period=period,
                         phase=phase, inclination=inclination)

    def parameters(self, values):
        return (values["mu"], values["distance"], values["period"], values["phase"], values["inclination"])
