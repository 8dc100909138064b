"""Optimal steering along the primer vector, with coast arcs by the switching function.

TN D-7543: thrust along T = Lambda / lambda (eq. (48)); the switching function
kappa = c lambda / m - lambda_m (eq. (47)) decides the engine, on while kappa > 0 and
off while kappa < 0 (eqs. (49a)-(49b)), a tie at the start of an arc broken by the sign
of kappa' = -c (Lambda . Lambda_r) / (m lambda) (eq. (84), l. 516-517). The switches are
located events; the adjoint equations come from the composed Jacobian (the generated
right-hand side), so the steering is optimal for whatever force terms the case uses.
"""

from __future__ import annotations

import math

from workbench.kernels.layout import IC, ILM, ILR, ILV, IM
from workbench.plugin import EV_SWITCH, ControlKernels, Contribution, EventDecl, kernel


@kernel
def kappa(y):
    """Switching function kappa = c lambda / m - lambda_m, eq. (47)."""
    lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
    return y[IC] * lam / y[IM] - y[ILM]


@kernel
def kappa_dot(y):
    """Rate of the switching function, eq. (84): -c (Lambda . Lambda_r) / (m lambda)."""
    lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
    dot = y[ILV] * y[ILR] + y[ILV + 1] * y[ILR + 1] + y[ILV + 2] * y[ILR + 2]
    return -y[IC] * dot / (y[IM] * lam)


@kernel
def kappa_gradient(y, sign, g):
    """sign * d kappa / dy into g (over the state block)."""
    for i in range(g.shape[0]):
        g[i] = 0.0
    lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
    c, m = y[IC], y[IM]
    for i in range(3):
        g[ILV + i] = sign * c * y[ILV + i] / (lam * m)
    g[IM] = -sign * c * lam / (m * m)
    g[ILM] = -sign
    g[IC] = sign * lam / m


@kernel
def engine_from_kappa(y):
    """Engine state at the start of an arc, eq. (49); at kappa = 0 the sign of kappa'."""
    k = kappa(y)
    if k > 0.0:
        return 1
    if k < 0.0:
        return 0
    return 1 if kappa_dot(y) > 0.0 else 0


@kernel
def direction(t, y, p, o, d, od):
    lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
    return y[ILV] / lam, y[ILV + 1] / lam, y[ILV + 2] / lam


@kernel
def direction_jacobian(t, y, p, o, d, od, U):
    """dT/dLambda = (I - T T^T) / lambda (columns 6-8 of U)."""
    lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
    for i in range(3):
        ui = y[ILV + i] / lam
        for j in range(3):
            v = -ui * y[ILV + j] / lam
            if i == j:
                v += 1.0
            U[i, 6 + j] += v / lam


@kernel
def switching(t, y, p, o, d, od, i):
    """> 0 when the engine state is wrong: kappa while off, -kappa while on (slot od)."""
    k = kappa(y)
    return k if d[od] == 0 else -k


@kernel
def switching_gradient(t, y, p, o, d, od, i, g):
    kappa_gradient(y, 1.0 if d[od] == 0 else -1.0, g)


@kernel
def toggle_engine(t, y, p, o, d, od, i):
    d[od] = 1 - d[od]
    return 0


@kernel
def initialize(t, y, p, o, d, od):
    d[od] = engine_from_kappa(y)


KAPPA_EVENT = EventDecl("engine switch (kappa = 0)", switching, EV_SWITCH, toggle_engine, switching_gradient,
                        tag="engine-switch")


class Primer:
    """Optimal steering along the primer vector Lambda, eq. (48); with ``coast`` the engine
    follows the sign of the switching function kappa, eqs. (47)-(49), switching at the
    located zeros of kappa (NBODY's trajectory interrupt, l. 962-977)."""

    description = "optimal primer steering, eq. (48); engine switching at kappa = 0, eqs. (47)-(49)"
    options = ()

    def contribute(self, ctx, label=""):
        coast = bool(ctx.stage.coast)
        kernels = ControlKernels(direction, direction_jacobian, depends=("lambda",),
                                 engine_slot=0 if coast else None, costates=True)
        return Contribution("control", "primer", kernels, size=0,
                            discrete=(1,) if coast else (), events=(KAPPA_EVENT,) if coast else (),
                            initialize=initialize if coast else None, flags=(coast,))
