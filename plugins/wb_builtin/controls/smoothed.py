"""Primer steering with a smoothed throttle: the homotopy's route to the bang-bang engine.

Fuel-optimal steering switches the engine at the zeros of kappa (eqs. (47)-(49)); from a
poor costate guess the switches make the shooting function discontinuous in slope and its
basin small. The smoothed problem (Bertrand and Epenoy 2002; Jiang, Baoyin and Li 2012)
maximizes

    nu0 [ m(t_f) - epsilon int |mdot0| P(u) dt ],   0 <= u <= 1,

with the throttle u and a penalty P: logarithmic, P = -ln(u (1 - u)), or quadratic,
P = u^2 - u (at epsilon = 1 the quadratic problem is energy-optimal, u^2). The thrust still
points along the primer Lambda (eq. (48)); the throttle maximizes the Hamiltonian's
u-dependent part |mdot0| (u h - nu0 epsilon P(u)) with the switching value
h = (f lambda + lambda_m mdot) / |mdot0| (kappa of eq. (47) at constant flow):

* logarithmic: u = 2 epsilon / (2 epsilon - k + sqrt(k^2 + 4 epsilon^2)), k = h / nu0;
* quadratic: u = (k + epsilon) / (2 epsilon), clipped to [0, 1].

Both tend to the bang-bang law (u = 1 for kappa > 0, 0 for kappa < 0) as epsilon -> 0. The
penalty depends on the state only through the constant |mdot0|, whose adjoint is not
carried, so the adjoint equations are those of eq. (46) with the engine factor u (the
generated right-hand side's, unchanged); the transversality condition of the free final
mass is lambda_m(t_f) = nu0. epsilon and nu0 are inputs (``smoothing.epsilon``,
``smoothing.multiplier``) in the control's parameter block: a continuation in epsilon never
recompiles.
"""

from __future__ import annotations

import math

from workbench.plugin import ILM, ControlKernels, Contribution, QuantityDecl, kernel

from .primer import direction, direction_jacobian

LAWS = ("log", "quadratic")
EXCESS = "smoothing.mass_costate_excess"


@kernel
def throttle_log(t, y, p, o, d, od, h):
    """(u, du/dh) of the logarithmic smoothing; p[o] = epsilon, p[o + 1] = nu0."""
    e, nu = p[o], p[o + 1]
    k = h / nu
    if not e > 0.0:  # the bang-bang limit
        return (1.0 if k > 0.0 else (0.5 if k == 0.0 else 0.0)), 0.0
    r = math.sqrt(k * k + 4.0 * e * e)
    # r - k without cancellation for k > 0: 4 e^2 / (r + k)
    rk = 4.0 * e * e / (r + k) if k > 0.0 else r - k
    den = 2.0 * e + rk
    u = 2.0 * e / den
    return u, 2.0 * e * rk / (r * den * den) / nu


@kernel
def throttle_quadratic(t, y, p, o, d, od, h):
    """(u, du/dh) of the quadratic smoothing, clipped to [0, 1]."""
    e, nu = p[o], p[o + 1]
    k = h / nu
    if not e > 0.0:
        return (1.0 if k > 0.0 else (0.5 if k == 0.0 else 0.0)), 0.0
    u = (k + e) / (2.0 * e)
    if u <= 0.0:
        return 0.0, 0.0
    if u >= 1.0:
        return 1.0, 0.0
    return u, 0.5 / (e * nu)


@kernel
def q_mass_costate_excess(t, y, c, p, o, d, od):
    """lambda_m - nu0: the transversality condition of the free final mass, 0 at t_f."""
    return y[ILM] - p[o + 1]


@kernel
def g_mass_costate_excess(t, y, c, p, o, d, od, g):
    for i in range(g.shape[0]):
        g[i] = 0.0
    g[ILM] = 1.0


QUANTITIES = (
    QuantityDecl(EXCESS, q_mass_costate_excess, "1", "1", "lambda_m - nu0 with the smoothed throttle: the "
                 "transversality condition of the free final mass (0 at t_f)", gradient=g_mass_costate_excess,
                 owner=("controls", "primer-smoothed")),
)


class SmoothedPrimer:
    """Primer steering (eq. (48)) with the throttle of the smoothed fuel-optimal problem;
    the stage's ``smoothing`` ("log" or "quadratic") selects the penalty. Parameter block:
    epsilon (input ``smoothing.epsilon``, default 1) and nu0 (``smoothing.multiplier``,
    default 1)."""

    description = "primer steering with a smoothed throttle (log or quadratic penalty, parameter epsilon)"
    options = ()

    def contribute(self, ctx, label=""):
        law = getattr(ctx.stage, "smoothing", "") or "log"
        kernels = ControlKernels(direction, direction_jacobian, depends=("lambda",), costates=True,
                                 throttle=throttle_quadratic if law == "quadratic" else throttle_log)

        def pack(inputs, y0):
            return (inputs.get("smoothing.epsilon", 1.0), inputs.get("smoothing.multiplier", 1.0))

        return Contribution("control", "primer-smoothed", kernels, size=2, pack=pack, flags=(law,))
