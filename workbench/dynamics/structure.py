"""A stage's dynamics as placed data: which contributions, at which offsets.

:class:`Structure` is what the generated module depends on (its source is a function of
it alone, so its digest is the cache key); the parameter values are not part of it, so a
sweep or a Monte Carlo run never recompiles.

Parameter vector ``p``: the header (central-body constants, :mod:`workbench.kernels.layout`),
then each contribution's block in the order services, forces, propulsion, control, the
user events (target and arming threshold per event) and the core block (the mass floor).
Discrete vector ``d``: the header (revolutions of theta), the contributions' blocks, then
one enable flag per event.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..kernels.layout import D_HEADER, P_HEADER
from ..plugin import Contribution, EventDecl

ADJOINTS = ("full", "nbody")


@dataclass
class Placed:
    """A contribution at its offsets; ``ident`` names it in the generated module."""

    c: Contribution
    o: int
    od: int
    ident: str


@dataclass(frozen=True)
class UserEvent:
    """A case event on a catalogue quantity (NBODY's LOOKX/LOOKSW, l. 1472-1487)."""

    quantity: object  # the catalogue Quantity (with its kernel)
    owner: Placed | None
    stop: bool  # end-stage or end-flight: the segment ends there
    once: bool
    armed: object | None = None  # the arming Quantity, if any
    armed_owner: Placed | None = None
    name: str = ""


@dataclass
class EventSlot:
    """One event of the stage in the order the integrators see them."""

    decl: EventDecl | None  # None for the generated user and core events
    owner: Placed | None
    enable: int  # slot of d holding its enable flag
    kind: int
    direction: int
    name: str
    tag: str = ""
    message: str = ""
    user: int = -1  # index into Structure.user_events
    arming: int = -1  # user event this arms
    core: str = ""  # "theta" | "mass-floor"


@dataclass
class Structure:
    formulation: object  # a formulations plugin instance (Cowell)
    adjoints: str
    services: list[Placed] = field(default_factory=list)
    forces: list[Placed] = field(default_factory=list)
    propulsion: Placed | None = None
    control: Placed | None = None
    user_events: list[UserEvent] = field(default_factory=list)
    events: list[EventSlot] = field(default_factory=list)
    o_user: int = 0  # user event block: target, arming threshold per event
    o_core: int = 0  # core block: [mass floor, sensitivity column of the epoch (-1: none)]
    o_form: int = 0  # the formulation's block (its thresholds), if it has one
    n_p: int = 0
    n_d: int = 0

    @property
    def thrusting(self) -> bool:
        return self.control is not None and self.propulsion is not None

    @property
    def costates(self) -> bool:
        return self.control is not None and bool(self.control.c.kernels.costates)

    def adjoint_forces(self) -> list[Placed]:
        """The force terms of the adjoint equations: all of them, or NBODY's reduced set
        (the central body and the bodies it keeps, without the Earth and air terms, l. 462)."""
        if self.adjoints == "nbody":
            return [f for f in self.forces if f.c.nbody_adjoint]
        return list(self.forces)

    def placed(self) -> list[Placed]:
        out = list(self.services) + list(self.forces)
        out += [x for x in (self.propulsion, self.control) if x is not None]
        return out


def place(formulation, adjoints: str, services, forces, propulsion, control,
          user_events_spec) -> Structure:
    """Lay the contributions out in ``p`` and ``d`` and list the events.

    ``user_events_spec``: (quantity, owner index or None, stop, once, armed, armed owner)
    tuples, owners given as contributions (resolved to placed ones here)."""
    s = Structure(formulation, adjoints)
    o, od = P_HEADER, D_HEADER
    by_contribution = {}

    def put(c: Contribution, ident: str) -> Placed:
        nonlocal o, od
        pl = Placed(c, o, od, ident)
        o += c.size
        od += len(c.discrete)
        by_contribution[id(c)] = pl
        return pl

    for i, c in enumerate(services):
        s.services.append(put(c, f"s{i}"))
    for i, c in enumerate(forces):
        s.forces.append(put(c, f"f{i}"))
    if propulsion is not None:
        s.propulsion = put(propulsion, "prop")
    if control is not None:
        s.control = put(control, "ctl")
    s.o_user = o
    o += 2 * len(user_events_spec)
    s.o_core = o
    o += 2
    s.o_form = o
    o += len(getattr(formulation, "parameters", lambda: ())())
    s.n_p = o
    for q, owner, stop, once, armed, armed_owner, name in user_events_spec:
        s.user_events.append(UserEvent(q, by_contribution.get(id(owner)) if owner is not None else None,
                                       stop, once, armed,
                                       by_contribution.get(id(armed_owner)) if armed_owner is not None else None,
                                       name))
    # events in the order ties are resolved: propulsion, control, forces, user, core
    owners = [x for x in (s.propulsion, s.control) if x is not None] + s.forces + s.services
    slots: list[EventSlot] = []
    for pl in owners:
        for e in pl.c.events:
            slots.append(EventSlot(e, pl, -1, e.kind, e.direction, e.name, e.tag, e.message))
    from ..kernels.layout import EV_COUNTER, EV_RECORD, EV_STOP, EV_SWITCH

    for j, ue in enumerate(s.user_events):
        slots.append(EventSlot(None, ue.owner, -1, EV_STOP if ue.stop else EV_RECORD, 0, ue.name,
                               "user", user=j))
        if ue.armed is not None:
            slots.append(EventSlot(None, ue.armed_owner, -1, EV_COUNTER, 1, f"arming of {ue.name}",
                                   "arming", arming=j))
    slots.append(EventSlot(None, None, -1, EV_COUNTER, 0, "theta revolution", "theta", core="theta"))
    for name in getattr(formulation, "event_names", ()):  # e.g. the orbit elements' mode switch
        slots.append(EventSlot(None, None, -1, EV_RECORD, -1, name, "mode-switch", core="formulation"))
    reset = getattr(formulation, "reset_event_name", None)
    if reset:  # a state reset in flight (Encke's rectification): a switch whose action resets y
        slots.append(EventSlot(None, None, -1, EV_SWITCH, -1, reset, "formulation-reset",
                               core="formulation-reset"))
    if s.thrusting:
        slots.append(EventSlot(None, None, -1, EV_STOP, -1, "mass floor", "mass-floor",
                               "the vehicle mass reached zero (thrust too long or too strong)",
                               core="mass-floor"))
    for slot in slots:
        slot.enable = od
        od += 1
    s.events = slots
    s.n_d = od
    return s
