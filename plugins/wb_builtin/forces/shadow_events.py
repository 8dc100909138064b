"""Shadow and occultation crossings as located events (MAESTRO's SHADOW with KSADOW = 1 and
SADOUT, CR-132910 l. 7389-7413, 7560-7691; inventory 5.1).

A term without acceleration (like ``approach``) that owns, for each shadow body, the
entry and exit of the Sun's conical umbra and penumbra behind it, and optionally the
occultation of the vehicle by the central body as seen from another body (SHADOW's fifth
cone: the Sun replaced by the launch planet, e.g. the Earth behind the Moon). The event
function is the signed distance from the cone (:func:`workbench.kernels.cones.cone_distance`,
SHADOW's "distance to cone", negative inside): the engine locates its zero on the step's
interpolant where MAESTRO iterated Newton on D with INTERP states. Entries are the
downward crossings, exits the upward ones; each is recorded (EV_RECORD), tagged
``umbra``, ``penumbra`` or ``occultation``, named ``"<kind> <entry|exit> <body>"``.

Block: [tail offset, epoch, n_cones, 0] + (k_source, R_source, k_body, R_body, s) per cone
(indices into the ephemeris block of the central body, the Sun and the other bodies that
follows; s = +1 a converging cone, -1 the diverging penumbra).
"""

from __future__ import annotations

from workbench.constants import BODIES
from workbench.kernels.cones import cone_distance
from workbench.kernels.ephemeris import relative_position
from workbench.plugin import EV_RECORD, EventDecl, ForceKernels, ForceTerm, Option, kernel

from .approach import acceleration, jacobian  # events only: the approach term's zero kernels

HEAD = 4
CONE = 5
SUN_RADIUS = 6.957e8  # m (IAU 2015 nominal), as the solar-pressure term's umbra


@kernel
def cone(t, y, p, o, d, od, i):
    """D of cone i (m): > 0 outside, < 0 inside."""
    c = o + HEAD + CONE * (i // 2)
    e, ta = int(p[o]), p[o + 1] + t
    sx, sy, sz = relative_position(p, e, int(p[c]), 0, ta)  # the source (the Sun), about the centre
    bx, by, bz = relative_position(p, e, int(p[c + 2]), 0, ta)  # the shadow body (0 for the centre: zero)
    rx, ry, rz = y[0] - bx, y[1] - by, y[2] - bz
    sx, sy, sz = sx - bx, sy - by, sz - bz
    ds = (sx * sx + sy * sy + sz * sz) ** 0.5
    rb, s = p[c + 3], p[c + 4]
    return cone_distance(rx, ry, rz, -sx / ds, -sy / ds, -sz / ds, rb, (p[c + 1] - s * rb) / ds, s)


class ShadowEvents(ForceTerm):
    """Umbra, penumbra and occultation entries and exits (SHADOW), no acceleration."""

    description = ("shadow events, MAESTRO SHADOW (KSADOW 1): entry and exit of the Sun's conical umbra and "
                   "penumbra behind the central and listed bodies, and occultation by the central body, located")
    options = (
        Option("bodies", list, (), choices=tuple(BODIES),
               description="bodies casting the shadows besides the central body (e.g. earth for a lunar orbiter)"),
        Option("penumbra", bool, True, description="the penumbra's crossings too, not only the umbra's"),
        Option("occultation", str, "", choices=("",) + tuple(BODIES),
               description="the body from which the central body's occultation of the vehicle is seen (earth)"),
    )
    kernels = ForceKernels(acceleration, jacobian, depends=("r",))

    def __init__(self, **options):
        super().__init__(**options)
        self.bodies = tuple(self.bodies)

    def contribute(self, ctx, label):
        c = super().contribute(ctx, label)
        central = ctx.case.central_body
        if central == "sun":
            raise ValueError("shadow-events: the central body is the Sun, which casts no shadow of itself")
        if ctx.ephemeris is None:
            raise ValueError("shadow-events: needs the Sun's position from model.ephemeris (e.g. {use: jpl-de})")
        if self.occultation == central:
            raise ValueError(f"shadow-events: occultation: the central body ({central}) cannot hide the vehicle "
                             f"from itself; name another body (e.g. earth)")
        shadows = (central,) + tuple(b for b in self.bodies if b not in (central, "sun"))
        bodies = (central, "sun") + shadows[1:]
        if self.occultation and self.occultation not in bodies:
            bodies += (self.occultation,)
        cones = []  # (kind, source, body, s)
        for b in shadows:
            cones.append(("umbra", "sun", b, 1.0))
            if self.penumbra:
                cones.append(("penumbra", "sun", b, -1.0))
        if self.occultation:
            cones.append(("occultation", self.occultation, central, 1.0))

        def pack(inputs, y0):
            block = [0.0, inputs.get("epoch", 0.0), float(len(cones)), 0.0]
            for _, src, b, s in cones:
                r_src = SUN_RADIUS if src == "sun" else BODIES[src][2]
                block += [float(bodies.index(src)), r_src, float(bodies.index(b)), BODIES[b][2], s]
            return block

        c.size = HEAD + CONE * len(cones)
        c.pack = pack
        c.tail = lambda inputs, y0: ctx.ephemeris.window_block(bodies, inputs)
        c.events = tuple(EventDecl(f"{kind} {way} {b}", cone, EV_RECORD, None, direction=direction,
                                   index=2 * k + (way == "exit"), tag=kind, message=f"{kind} {way} of {b}")
                         for k, (kind, _, b, _) in enumerate(cones)
                         for way, direction in (("entry", -1), ("exit", 1)))
        return c
