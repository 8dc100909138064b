"""Impulsive thrust: MAESTRO's impulsive engine (MOTORS with KFMOD = 2, the impulse DV added
along the attitude at ignition TIG; CR-132910 l. 5132-5168, inputs DV 430-432, l. 856-869).

At ``time`` (seconds after the flight's start) the velocity jumps by ``delta_v`` along the
attitude -- a fixed inertial unit vector, or the velocity or anti-velocity direction just
before the impulse -- and the mass by the rocket equation, ``m+ = m- exp(-delta_v / c)``
with c = g0 Isp (MCBURN's delta m = m0 (1 - e^{-delta v / c}), l. 4416-4448). The impulse
is a declared discontinuity: a stop event at ``time`` ends the integration there (the
record before the jump), the flight applies the jump and restarts the integrator (the
record after it), as TIMEC restarts at its discontinuity times (l. 8365). The term adds no
acceleration. Sensitivity columns carry the jump's derivative: d m+ / d m- = exp(-delta_v /
c), d V+ / d V- = I +- delta_v (I - e e^T) / |V| for an impulse along +-V.

Block: [time, delta_v, c, mode, ux, uy, uz].
"""

from __future__ import annotations

import math

import numpy as np

from workbench.kernels.layout import IM, IV, NY
from workbench.plugin import EV_STOP, EventDecl, ForceKernels, ForceTerm, Option, kernel

from . import attitude
from .approach import acceleration, jacobian  # the zero kernels of a term that only stops

G0 = 9.80665  # m/s^2, standard gravity (c = g0 Isp)


@kernel
def at_time(t, y, p, o, d, od, i):
    return t - p[o]


@kernel
def at_time_gradient(t, y, p, o, d, od, i, g):
    """dg/dy = 0, dg/dt = 1: the impulse's time does not move with the state."""
    for i in range(NY):
        g[i] = 0.0
    g[NY] = 1.0


def apply_impulse(t, y, k, p, o):
    """The jump at the impulse (Python: it runs once per impulse), on y's state block and
    its k sensitivity columns."""
    dv, c, mode = p[o + 1], p[o + 2], int(p[o + 3])
    v = y[IV:IV + 3].copy()
    vn = float(np.linalg.norm(v))
    if mode == 0:
        e = np.array(p[o + 4:o + 7])
    else:
        e = (1.0 if mode == 1 else -1.0) * v / vn
    ratio = math.exp(-dv / c)
    y[IV:IV + 3] = v + dv * e
    y[IM] *= ratio
    for j in range(k):
        col = y[NY * (1 + j): NY * (2 + j)]
        if mode != 0:  # V+ = V +- dv V/|V|
            sgn = 1.0 if mode == 1 else -1.0
            col[IV:IV + 3] += sgn * dv * (col[IV:IV + 3] - e * (e @ col[IV:IV + 3])) / vn
        col[IM] *= ratio


class ImpulsiveThrust(ForceTerm):
    """MAESTRO's impulsive engine: a Delta-v at a given time, the mass by the rocket equation."""

    description = ("impulsive thrust, MAESTRO MOTORS (KFMOD 2): delta_v along the attitude (or +-V) at a given "
                   "time, m+ = m- exp(-delta_v / (g0 Isp)); the impulse is a located stop and restart")
    options = (
        Option("time", float, None, "s", low=0.0, required=True,
               description="time of the impulse after the flight's start (TIG; > 0)"),
        Option("delta_v", float, 0.0, "m/s", low=0.0, description="impulse magnitude (DV)"),
        Option("isp", float, 300.0, "s", low=1e-9, description="specific impulse of the engine (c = g0 Isp)"),
    ) + attitude.options("impulse")
    kernels = ForceKernels(acceleration, jacobian, depends=("r",))
    category = "thrust"

    def __init__(self, **options):
        super().__init__(**options)
        if self.time is not None and not self.time > 0.0:
            # at the start itself the stop event could not cross zero: it would never fire
            raise ValueError(f"time: the impulse must come after the flight's start (> 0 s), got {self.time}")

    def parameters(self, values):
        t = values["time"] if values["time"] is not None else 0.0
        return [t, values["delta_v"], G0 * values["isp"]] + attitude.block(values, "impulsive-thrust")

    def events(self):
        return (EventDecl("impulse", at_time, EV_STOP, gradient=at_time_gradient, direction=1, tag="impulse",
                          message="impulse", jump=apply_impulse),)
