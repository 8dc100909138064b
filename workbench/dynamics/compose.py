"""From a case to the compiled dynamics of each stage: plugins asked for their
contributions, laid out, generated, compiled and cached.

A stage's structure is the case's formulation and force terms, the stage's control law and
propulsion (chosen from its steering, thrust-program and vehicle keys), the services they
use and the events (the plugins', the case's, the travel-angle counter and the mass
floor). Stages of the same structure share one compiled module within a process, and
across processes through the disk cache.

Control laws and propulsion are plugins of the kinds ``controls`` and ``propulsion``:

========================================  ================
stage                                     control plugin
========================================  ================
``steering: optimal``                     ``primer``
``steering: optimal`` + ``fixed_angles``  ``fixed-angles``
a smoothed throttle (the homotopy)        ``primer-smoothed``
``steering: specified``                   ``specified``
``steering: specified`` + ``alpha_table`` ``alfcoe``
``steering: inertial``                    ``inertial``
``steering: none``                        (no thrust)
========================================  ================

and the propulsion is ``solar-power`` (the electric spacecraft with ``solar: true``),
``constant-power`` (the electric spacecraft) or ``chemical`` (any other stage; the p A_e
loss where the stage has an exit area and the case an atmosphere).
"""

from __future__ import annotations

import importlib
import warnings
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .. import quantities as Q
from ..case.model import force_labels
from ..errors import WorkbenchError
from ..kernels.layout import C_U, D_HEADER, EV_STOP, IM, N_C, P_MU, P_OMEGA, P_RADIUS
from ..plugin import Contribution, StageContext
from ..registry import Registry
from . import codegen
from .structure import Structure, place

_NOTICES_SHOWN: set[str] = set()


class DynamicsNotice(UserWarning):
    """A compiled fallback replaces a kernel a plugin does not supply."""


def control_name(stage) -> str | None:
    if stage.steering == "none" or stage.thrust_input == "none":
        return None
    if stage.steering == "optimal":
        if stage.fixed_angles:
            return "fixed-angles"
        return "primer-smoothed" if stage.smoothing and stage.coast else "primer"
    if stage.steering == "inertial":
        return "inertial"
    return "alfcoe" if stage.alpha_table else "specified"


def propulsion_name(case, stage) -> str:
    if case.electric is not None:
        return "solar-power" if case.electric.solar else "constant-power"
    return "chemical"


@dataclass
class ForceUse:
    """A case force plugin instance with its addressable label."""

    name: str
    label: str
    plugin: object


class _Recorder(dict):
    """The inputs, noting which names a pack reads."""

    def __init__(self, inputs):
        super().__init__(inputs)
        self.keys = []

    def get(self, key, default=None):
        self.keys.append(key)
        return super().get(key, default)

    def __getitem__(self, key):
        self.keys.append(key)
        return super().__getitem__(key)

    def __contains__(self, key):
        self.keys.append(key)
        return super().__contains__(key)


@dataclass(frozen=True)
class EventInfo:
    """What a report needs of one event of a stage."""

    name: str
    tag: str
    kind: int
    user: int  # index of the case event, -1 for a plugin or core event
    message: str = ""


@dataclass
class StageView:
    """The picklable part of a stage's dynamics that reading a flight needs: the generated
    module (re-imported from its source in another process), the owners' offsets, the
    services of the owned quantities, and the events."""

    source: str
    files: tuple
    owners: dict  # (kind, name) -> (o, od)
    services: dict  # (kind, name) -> {service name: (module, function, offset)}
    events: tuple  # EventInfo per event
    costates: bool
    n_d: int

    @property
    def module(self):
        return codegen.load(self.source, self.files)

    def offsets(self, decl) -> tuple[int, int]:
        """(o, od) of a quantity's owner in this stage; KeyError if the owner is absent."""
        if decl.owner is None:
            return 0, 0
        return self.owners[decl.owner]

    def summary(self, t: float, y: np.ndarray, p: np.ndarray, d: np.ndarray) -> np.ndarray:
        c = np.empty(N_C)
        m = self.module
        m.summary(t, np.ascontiguousarray(y), p, d, np.empty(m.WORK), c)
        return c

    def service_value(self, decl, name, t, y, p):
        mod, fn, o = self.services[decl.owner][name]
        return getattr(importlib.import_module(mod), fn)(t, y, p, o)

    def quantity(self, q, t, y, p, d, c=None) -> float:
        """A state quantity at a point (NaN where its owner is not part of this stage)."""
        decl = q.decl
        try:
            o, od = self.offsets(decl)
        except KeyError:
            return float("nan")
        y = np.ascontiguousarray(y)
        c = self.summary(t, y, p, d) if c is None else c
        args = [self.service_value(decl, n, t, y, p) for n in decl.services]
        return float(decl.value(t, y, c, p, o, d, od, *args))

    def thrust_direction(self, t, y, p, d) -> np.ndarray:
        return self.summary(t, y, p, d)[C_U:C_U + 3]


@dataclass
class StageDynamics:
    """The compiled dynamics of one stage and how to fill its vectors."""

    structure: Structure
    module: object
    view: StageView
    ev_kind: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    ev_dir: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    ev_enable: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    grp_start: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    grp_len: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    user_targets: tuple = ()  # per user event: (target, armed_above) in SI
    header_from: tuple = ()  # contributions defining the header (point mass, rotation)
    work: np.ndarray = None  # the integrators' workspace (scratch, reused by every flight)

    _memo: tuple = None  # (input names read, their values and the entry mass, p) of the last pack

    def __post_init__(self):
        self.work = np.zeros(self.module.WORK)

    @property
    def n_d(self) -> int:
        return self.structure.n_d

    def pack(self, inputs: Mapping[str, float], y0: np.ndarray) -> np.ndarray:
        """The parameter vector for a flight of this stage from its entry state.

        The blocks depend on the inputs the contributions read (recorded on the first call)
        and on the stage's entry mass (the mass floor): a level-1 iteration that changes
        only costates reuses the last vector (a copy; a flight only reads it)."""
        memo = self._memo
        if memo is not None:
            keys, key, p = memo
            if key == tuple(inputs.get(k) for k in keys) + (float(y0[IM]),):
                return p.copy()
        reader = _Recorder(inputs)
        p = self._pack(reader, y0)
        if not any(getattr(pl.c, "pack_uses_state", False) for pl in self.structure.placed()):
            keys = tuple(reader.keys)
            self._memo = (keys, tuple(inputs.get(k) for k in keys) + (float(y0[IM]),), p.copy())
        return p

    def _pack(self, inputs: Mapping[str, float], y0: np.ndarray) -> np.ndarray:
        s = self.structure
        p = np.zeros(s.n_p)
        head = {"mu": 0.0, "radius": 0.0, "omega": 0.0}
        for c in self.header_from:
            head.update(c.header(inputs) or {})
        p[P_MU], p[P_RADIUS], p[P_OMEGA] = head["mu"], head["radius"], head["omega"]
        for pl in s.placed():
            if pl.c.size:
                block = np.asarray(pl.c.pack(inputs, y0), dtype=float)
                if block.shape != (pl.c.size,):
                    raise WorkbenchError(f"plugin {pl.c.name}: parameter block of {block.shape} values, "
                                         f"declared {pl.c.size}")
                p[pl.o:pl.o + pl.c.size] = block
        for j, (target, armed) in enumerate(self.user_targets):
            p[s.o_user + 2 * j] = target
            p[s.o_user + 2 * j + 1] = armed
        p[s.o_core] = 1e-4 * y0[IM]  # the mass floor: all but 1e-4 of the stage's mass burnt
        p[s.o_core + 1] = -1.0  # no sensitivity column of the epoch (the flight sets it)
        form = tuple(getattr(s.formulation, "parameters", lambda: ())())
        p[s.o_form:s.o_form + len(form)] = form
        tails = [(pl, np.asarray(pl.c.tail(inputs, y0), dtype=float)) for pl in s.placed() if pl.c.tail is not None]
        if tails:  # variable-length data behind the fixed part; the structure (and code) stays the same
            at = p.size
            for pl, data in tails:
                p[pl.o] = float(at)
                at += data.size
            p = np.concatenate([p] + [d for _, d in tails])
        return p

    def discrete(self, d_prev: np.ndarray | None = None) -> np.ndarray:
        """A fresh discrete vector with the plugins' initial values (header carried over)."""
        s = self.structure
        d = np.zeros(s.n_d, dtype=np.int64)
        if d_prev is not None:
            d[:D_HEADER] = d_prev[:D_HEADER]
        for pl in s.placed():
            for k, v in enumerate(pl.c.discrete):
                d[pl.od + k] = v
        return d

    # reading points: the view's
    def offsets(self, decl):
        return self.view.offsets(decl)

    def summary(self, t, y, p, d):
        return self.view.summary(t, y, p, d)

    def quantity(self, q, t, y, p, d, c=None):
        return self.view.quantity(q, t, y, p, d, c)


def _view(s: Structure, source: str, files, owners_by_name) -> StageView:
    owners, services = {}, {}
    for key, c in owners_by_name.items():
        pl = next(pl for pl in s.placed() if pl.c is c)
        owners[key] = (pl.o, pl.od)
        svc = {}
        for name, sc in c.services.items():
            spl = next(x for x in s.services if x.c is sc)
            fn = getattr(sc.kernels.evaluate, "py_func", sc.kernels.evaluate)
            svc[name] = (fn.__module__, fn.__name__, spl.o)
        services[key] = svc
    events = tuple(EventInfo(e.name, e.tag, e.kind, e.user, e.message) for e in s.events)
    return StageView(source, tuple(sorted(files)), owners, services, events, s.costates, s.n_d)


class Composer:
    """Builds the stage dynamics of a case (plugins from the registry)."""

    def __init__(self, case, registry: Registry):
        self.case = case
        self.registry = registry
        self.formulation = registry.get("formulations", case.formulation.name)(**case.formulation.options)
        self.forces: list[ForceUse] = []
        for use, label in zip(case.forces, force_labels(case.forces)):
            plugin = registry.get("forces", use.name)(**use.options)
            self.forces.append(ForceUse(use.name, label, plugin))
        self._services: dict[tuple[str, str], Contribution] = {}
        self._stages: dict = {}
        # the case's ephemeris (model.ephemeris): departure states, arrival targets, n-body data
        eph = getattr(case, "ephemeris", None)
        self.ephemeris = registry.get("ephemerides", eph.name)(**eph.options) if eph is not None else None

    # -- services -------------------------------------------------------------------------
    def service(self, kind: str, name: str) -> Contribution:
        key = (kind, name)
        if key not in self._services:
            self._services[key] = self.registry.get(kind, name)().contribute()
        return self._services[key]

    def atmosphere(self) -> Contribution | None:
        """The case's atmosphere (the ``aerodynamics`` force's), if any."""
        for f in self.forces:
            uses = getattr(f.plugin, "service_uses", lambda: {})()
            if "atmosphere" in uses:
                return self.service(*uses["atmosphere"])
        return None

    def atmosphere_plugin(self):
        for f in self.forces:
            uses = getattr(f.plugin, "service_uses", lambda: {})()
            if "atmosphere" in uses:
                return self.registry.get(*uses["atmosphere"])()
        return None

    def force_option(self, plugin_name: str, option: str, inputs: Mapping[str, float]):
        """The value of a force's option with the addressable inputs applied (None if absent)."""
        for f in self.forces:
            if f.name == plugin_name:
                return f.plugin.option_values(inputs, f.label)[option]
        return None

    # -- one stage ------------------------------------------------------------------------
    def stage(self, stage) -> StageDynamics:
        """The compiled dynamics of a stage (cached per structure within this composer)."""
        key = stage.index
        if key in self._stages:
            return self._stages[key]
        case = self.case
        services_needed: dict[str, Contribution] = {}
        for f in self.forces:
            for n, (kind, name) in getattr(f.plugin, "service_uses", lambda: {})().items():
                services_needed[n] = self.service(kind, name)
        ctx = StageContext(case, stage, services_needed, self.ephemeris)
        forces, header_from, owners_by_name = [], [], {}
        for f in self.forces:
            c = f.plugin.contribute(ctx, f.label)
            c.name = f.name
            header_from.append(c)
            if c.kernels is not None:
                forces.append(c)
                owners_by_name[("forces", f.name)] = c
        control = propulsion = None
        cname = control_name(stage)
        if cname is not None:
            control = self.registry.get("controls", cname)().contribute(ctx)
            owners_by_name[("controls", cname)] = control
            pname = propulsion_name(case, stage)
            propulsion = self.registry.get("propulsion", pname)().contribute(ctx)
            owners_by_name[("propulsion", pname)] = propulsion
            atm = self.atmosphere()
            if pname == "chemical" and atm is not None and f"stage[{stage.index}].exit_area" in case.inputs:
                from wb_builtin.forces import back_pressure  # the chemical engine's own term

                forces.append(back_pressure.contribution(stage.index, atm))
        # the services every contribution needs, each once
        services: list[Contribution] = []
        for c in forces:
            for svc in c.services.values():
                if all(svc is not x for x in services):
                    services.append(svc)
        user = []
        targets = []
        for e in case.events:
            q = Q.get(e.quantity)
            owner = self._owner(q, owners_by_name, e.quantity, e.line)
            armed = Q.get(e.armed_quantity) if e.armed_quantity else None
            armed_owner = self._owner(armed, owners_by_name, e.armed_quantity, e.line) if armed else None
            user.append((q, owner, e.action != "continue", e.once, armed, armed_owner, e.quantity))
            targets.append((e.target, e.armed_above if e.armed_quantity else 0.0))
        s = place(self.formulation, case.adjoints, services, forces, propulsion, control, user)
        if s.costates and not getattr(self.formulation, "supports_costates", False):
            raise WorkbenchError(f"model.formulation: {case.formulation.name} has no adjoint equations; optimal "
                                 "steering needs cowell")
        source, notices, files = codegen.generate(s)
        for n in notices:
            if n.split(":")[0] + ": no Jacobian" in n and n not in _NOTICES_SHOWN:
                _NOTICES_SHOWN.add(n)
                warnings.warn(f"notice: {n}", DynamicsNotice, stacklevel=3)
        module = codegen.load(source, files)
        groups = self.formulation.error_groups
        sd = StageDynamics(
            structure=s, module=module, view=_view(s, source, files, owners_by_name),
            ev_kind=np.array([e.kind for e in s.events], dtype=np.int64),
            ev_dir=np.array([e.direction for e in s.events], dtype=np.int64),
            ev_enable=np.array([e.enable for e in s.events], dtype=np.int64),
            grp_start=np.array([g[0] for g in groups], dtype=np.int64),
            grp_len=np.array([g[1] for g in groups], dtype=np.int64),
            user_targets=tuple(targets), header_from=tuple(c for c in header_from if c.header is not None))
        self._stages[key] = sd
        return sd

    def _owner(self, q, owners_by_name, name, line):
        if q.kind != "state":
            raise WorkbenchError(f"events: {name} is not a trajectory quantity (kind {q.kind})")
        owner = q.decl.owner
        if owner is None:
            return None
        if owner not in owners_by_name:
            raise WorkbenchError(f"events: the quantity {name} needs the {owner[0][:-1]} plugin {owner[1]!r}, "
                                 "which this stage does not use")
        return owners_by_name[owner]


def stop_event_index(sd: StageDynamics, j: int) -> int:
    """The case-event index of global event j of a stage (-1 for a plugin or core event)."""
    slot = sd.structure.events[j]
    return slot.user if slot.kind == EV_STOP else -1
