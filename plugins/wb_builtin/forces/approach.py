"""Closest and farthest approach as located events (MAESTRO's CRASH and KHIGH, CR-132910
l. 2955-3007; KCRASH 0/1/2, INPUT 1032).

A term without acceleration that owns two events on the relative state of a body (the
central body, or ``body`` from the case ephemeris): ``g = D . W`` with D = R - R_b,
W = V - V_b, which crosses zero upwards at a closest approach (d|D|/dt from - to +) and
downwards at a farthest one. The engine's locator finds the root on the step's own
interpolant (MAESTRO's CRASH iterated Newton on the sine of the path angle with states
from INTERP, at most 20 times, 10 s tolerance). ``stop``: ``none`` records both (KCRASH 1),
``closest`` ends the segment at the first closest approach (KCRASH 2), ``farthest`` at the
first farthest (KHIGH). Events only: its acceleration and Jacobian are zero.

Block: [tail offset, epoch, k_body (-1: the central body), 0]; with a body, the
ephemeris block of (central, body) follows.
"""

from __future__ import annotations

from workbench.constants import BODIES
from workbench.kernels.ephemeris import relative_state
from workbench.plugin import EV_RECORD, EV_STOP, EventDecl, ForceKernels, ForceTerm, Option, kernel


@kernel
def acceleration(t, y, u, p, o, d, od):
    return 0.0, 0.0, 0.0


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    return


@kernel
def radial_rate(t, y, p, o, d, od, i):
    """D . W (m^2/s): r dr/dt relative to the body."""
    if p[o + 2] < 0:
        return y[0] * y[3] + y[1] * y[4] + y[2] * y[5]
    b = relative_state(p, int(p[o]), 1, 0, p[o + 1] + t)
    return ((y[0] - b[0]) * (y[3] - b[3]) + (y[1] - b[1]) * (y[4] - b[4]) + (y[2] - b[2]) * (y[5] - b[5]))


@kernel
def stop(t, y, p, o, d, od, i):
    return 1


class Approach(ForceTerm):
    """Closest and farthest approach to the central body or a body of the ephemeris."""

    description = ("closest/farthest approach events (MAESTRO CRASH, KHIGH): D.W = 0 located, recorded or "
                   "ending the segment; no acceleration")
    options = (
        Option("body", str, "", choices=("",) + tuple(BODIES),
               description="the body approached; default the central body (others from model.ephemeris)"),
        Option("stop", str, "none", choices=("none", "closest", "farthest"),
               description="end the segment at the first closest (KCRASH 2) or farthest (KHIGH) approach"),
    )
    kernels = ForceKernels(acceleration, jacobian, depends=("r",))

    def contribute(self, ctx, label):
        c = super().contribute(ctx, label)
        central = ctx.case.central_body
        body = self.body if self.body and self.body != central else ""
        if body and ctx.ephemeris is None:
            raise ValueError(f"approach: the approach to {body} needs model.ephemeris (e.g. {{use: jpl-de}})")
        c.size = 4
        c.pack = lambda inputs, y0: [0.0, inputs.get("epoch", 0.0), 1.0 if body else -1.0, 0.0]
        if body:
            c.tail = lambda inputs, y0: ctx.ephemeris.window_block((central, body), inputs)
        name = body or central
        c.events = (
            EventDecl(f"closest approach to {name}", radial_rate, EV_STOP if self.stop == "closest" else EV_RECORD,
                      stop if self.stop == "closest" else None, direction=1, tag="closest-approach",
                      message=f"closest approach to {name}"),
            EventDecl(f"farthest approach to {name}", radial_rate, EV_STOP if self.stop == "farthest" else EV_RECORD,
                      stop if self.stop == "farthest" else None, direction=-1, tag="farthest-approach",
                      message=f"farthest approach to {name}"),
        )
        return c
