"""n-body perturbations from an ephemeris: eq. (27)'s second term for any list of bodies,
with sphere-of-influence origin shifts (l. 981, fig. 1(b)).

``a = -xmass sum_k mu_k [ (R - R_k) / |R - R_k|^3 + R_k / |R_k|^3 ]`` over the bodies k
other than the current central body, R_k the body's position about the central body from
the case's ephemeris (``model.ephemeris``: jpl-de or nbody-table1, evaluated in compiled code
from the data packed behind the block) at the absolute time epoch + t. The first part is the
direct attraction, the second the indirect term (the acceleration of the central body
toward the body). ``xmass`` is NBODY's mass scaling factor XMASS (Table III, COMMON 1063,
"usually from 0 to 1 ... to bring n-body effects in smoothly"): the homotopy from a
two-body solution.

Kernels: the acceleration, its Jacobian (the gravity gradients of the direct terms; the
indirect term does not depend on R), the Hessian of Lambda . a and the adjoint fast path, so
that the perturbations enter the adjoint equations of every body (NBODY kept only its first
KBODYS bodies, eq. (46b)).

Origin shifts: one event per body, ``|R - R_k| - r_soi,k`` (entering body k's sphere of
influence, Table I radii) and, for the current central body, ``r_soi - r`` (leaving it).
The event ends the segment; the flight (:mod:`workbench.engine.flight`) moves the origin to
the dominant body (a translation; no rotation of axes), re-centres the parameter data and
continues the stage, carrying the sensitivity columns through the shift.

Block: [tail offset, epoch, xmass, nb, k_center, shifts, 0, 0] + (mu_k, r_soi,k, 0) per body;
the ephemeris block of the nb bodies (in that order) follows p's fixed part.
"""

from __future__ import annotations

import math

from workbench.constants import BODIES, mu_of
from workbench.ephemerides import NBODY_INDEX
from workbench.kernels.ephemeris import relative_position, relative_state
from workbench.kernels.gravity import add_gradient, add_hessian, gradient_times, hessian_times
from workbench.plugin import EV_RECORD, EventDecl, ForceKernels, ForceTerm, Option, kernel

HEAD = 8
#: bodies the n-body force and origin shifts know (Table I, and the Moon for jpl-de)
NAMES = tuple(BODIES)


@kernel
def _body(t, p, o, k):
    """(R_k, V_k) about the current central body at flight time t."""
    return relative_state(p, int(p[o]), k, int(p[o + 4]), p[o + 1] + t)


@kernel
def _position(t, p, o, k):
    """R_k alone (the accelerations need no velocity of the bodies)."""
    return relative_position(p, int(p[o]), k, int(p[o + 4]), p[o + 1] + t)


@kernel
def acceleration(t, y, u, p, o, d, od):
    xm, nb, kc = p[o + 2], int(p[o + 3]), int(p[o + 4])
    ax = ay = az = 0.0
    for k in range(nb):
        if k == kc:
            continue
        mu = xm * p[o + HEAD + 3 * k]
        b = _position(t, p, o, k)
        dx, dy, dz = y[0] - b[0], y[1] - b[1], y[2] - b[2]
        d2 = dx * dx + dy * dy + dz * dz
        d3 = d2 * math.sqrt(d2)
        b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2]
        b3 = b2 * math.sqrt(b2)
        ax -= mu * (dx / d3 + b[0] / b3)
        ay -= mu * (dy / d3 + b[1] / b3)
        az -= mu * (dz / d3 + b[2] / b3)
    return ax, ay, az


@kernel
def vjp(t, y, u, L, p, o, d, od):
    """(da/dR)^T Lambda, summed over the bodies."""
    xm, nb, kc = p[o + 2], int(p[o + 3]), int(p[o + 4])
    h0 = h1 = h2 = 0.0
    for k in range(nb):
        if k != kc:
            b = _position(t, p, o, k)
            v = gradient_times(xm * p[o + HEAD + 3 * k], y[0] - b[0], y[1] - b[1], y[2] - b[2], L)
            h0, h1, h2 = h0 + v[0], h1 + v[1], h2 + v[2]
    return h0, h1, h2, 0.0, 0.0, 0.0, 0.0


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    xm, nb, kc = p[o + 2], int(p[o + 3]), int(p[o + 4])
    for k in range(nb):
        if k != kc:
            b = _position(t, p, o, k)
            add_gradient(xm * p[o + HEAD + 3 * k], y[0] - b[0], y[1] - b[1], y[2] - b[2], J)


@kernel
def hessian(t, y, u, L, p, o, d, od, H):
    xm, nb, kc = p[o + 2], int(p[o + 3]), int(p[o + 4])
    for k in range(nb):
        if k != kc:
            b = _position(t, p, o, k)
            add_hessian(xm * p[o + HEAD + 3 * k], y[0] - b[0], y[1] - b[1], y[2] - b[2], L, H)


@kernel
def time_partial(t, y, u, L, p, o, d, od):
    """The explicit epoch derivatives: with D = R - R_k and the bodies moving at V_k,
    da/d epoch = sum [G(R_k) - G(D)] V_k (G the point-mass gravity gradient) and
    d[(da/dR)^T L]/d epoch = -sum H_D(L) V_k (the Hessian of L . a_direct)."""
    xm, nb, kc = p[o + 2], int(p[o + 3]), int(p[o + 4])
    a0 = a1 = a2 = l0 = l1 = l2 = 0.0
    for k in range(nb):
        if k != kc:
            mu = xm * p[o + HEAD + 3 * k]
            b = _body(t, p, o, k)
            v = (b[3], b[4], b[5])
            gi = gradient_times(mu, b[0], b[1], b[2], v)
            gd = gradient_times(mu, y[0] - b[0], y[1] - b[1], y[2] - b[2], v)
            h = hessian_times(mu, y[0] - b[0], y[1] - b[1], y[2] - b[2], L, v)
            a0, a1, a2 = a0 + gi[0] - gd[0], a1 + gi[1] - gd[1], a2 + gi[2] - gd[2]
            l0, l1, l2 = l0 - h[0], l1 - h[1], l2 - h[2]
    return a0, a1, a2, l0, l1, l2


@kernel
def soi_event(t, y, p, o, d, od, i):
    """> 0 while the origin is right for body i; falls through 0 where it must shift:
    entering body i's sphere of influence, or leaving the central body's."""
    rs = p[o + HEAD + 3 * i + 1]
    if i == int(p[o + 4]):
        return rs - math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    b = _position(t, p, o, i)
    dx, dy, dz = y[0] - b[0], y[1] - b[1], y[2] - b[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz) - rs


@kernel
def soi_action(t, y, p, o, d, od, i):
    """End the segment: the flight shifts the origin and goes on."""
    return 1


@kernel
def q_distance(t, y, c, p, o, d, od, i):
    b = _position(t, p, o, i)
    dx, dy, dz = y[0] - b[0], y[1] - b[1], y[2] - b[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz)


class NBody(ForceTerm):
    """Point-mass perturbations of a list of bodies from the case's ephemeris, eq. (27)."""

    description = ("n-body perturbations (direct + indirect, eq. (27)) from the case's ephemeris, in the state and "
                   "adjoint equations; XMASS homotopy factor; sphere-of-influence origin shifts")
    options = (
        Option("bodies", list, (), choices=NAMES, description="perturbing bodies (Table I names, and moon with jpl-de)",
               required=True),
        Option("xmass", float, 1.0, "1", low=0.0, description="mass scaling factor XMASS of every perturbation "
               "(0: two-body, 1: full; Table III, COMMON 1063)"),
        Option("origin_shifts", bool, False, description="shift the origin to the dominant body at every "
               "sphere-of-influence crossing (Table I radii; l. 981, fig. 1(b))"),
    )
    kernels = ForceKernels(acceleration, jacobian, hessian, vjp, depends=("r", "t"), time_partial=time_partial)
    nbody_adjoint = True

    def __init__(self, bodies=(), xmass=1.0, origin_shifts=False):
        super().__init__(bodies=tuple(bodies), xmass=xmass, origin_shifts=origin_shifts)
        bad = [b for b in self.bodies if b not in NAMES]
        if bad or not self.bodies:
            raise ValueError(f"bodies: unknown {', '.join(map(repr, bad)) or 'empty list'} (valid: {', '.join(NAMES)})")
        if len(set(self.bodies)) != len(self.bodies):
            raise ValueError("bodies: a body is listed twice")

    # the list of the block: the case's central body first, then the perturbing bodies
    def body_list(self, central: str) -> tuple[str, ...]:
        return (central,) + tuple(b for b in self.bodies if b != central)

    def events(self, central: str = "sun"):
        if not self.origin_shifts:
            return ()
        return tuple(EventDecl(f"sphere of influence of {b}", soi_event, EV_RECORD, soi_action, direction=-1,
                               index=k, tag="origin-shift") for k, b in enumerate(self.body_list(central)))

    def contribute(self, ctx, label):
        c = super().contribute(ctx, label)
        central = ctx.case.central_body
        bodies = self.body_list(central)
        ephemeris = ctx.ephemeris

        def pack(inputs, y0):
            values = self.option_values(inputs, label)
            center = inputs.get("origin.body")
            kc = bodies.index(_name_of(center)) if center is not None else 0
            block = [0.0, inputs.get("epoch", 0.0), values["xmass"], float(len(bodies)), float(kc),
                     1.0 if self.origin_shifts else 0.0, 0.0, 0.0]
            for b in bodies:
                block += [mu_of(b), BODIES[b][1], float(NBODY_INDEX.get(b, 0))]
            return block

        def tail(inputs, y0):
            return ephemeris.window_block(bodies, inputs)

        c.size = HEAD + 3 * len(bodies)
        c.pack = pack
        c.tail = tail
        c.events = self.events(central)
        c.services = {}
        return c


def _name_of(index: float) -> str:
    """The body of an ``origin.body`` input (NBODY's NUMBOD index; 12 is the Moon)."""
    k = int(round(index))
    for name, i in NBODY_INDEX.items():
        if i == k:
            return name
    if k == 12:
        return "moon"
    raise KeyError(f"origin.body: no body with index {k}")
