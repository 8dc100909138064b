"""The one import path for plugin authors: options, protocols, outcomes, kernel and event
declarations, case-section declarations, layout constants and helpers.

Everything a plugin needs is importable from here (``from workbench.plugin import ...``);
the names in ``__all__`` are the stable plugin API of version :data:`API_VERSION`. A
plugin states the version it was written for as ``plugin_api = "1.0"`` (class data, or a
module-level name beside the class); the registry refuses one built for another major
version, or a newer minor one, naming both versions. Kinds and what each implements
(:mod:`workbench.protocols`, checked by the registry when a plugin is loaded):

==============  ===============================================================
forces          :class:`ForceTerm` subclass (kernels, options, ``parameters``)
controls,       :class:`DynamicsPlugin`: ``contribute(ctx, label)`` -> :class:`Contribution`
propulsion
formulations    :class:`Formulation`: ``emit_rates(emit, indent, ref=None)``
integrators     :class:`Integrator`: ``integrate(segment)``
solvers         :class:`Solver`: ``solve(problem, x0)`` -> :class:`SolverOutcome`
optimizers      :class:`Optimizer`: ``optimize(l2)`` -> :class:`OptimizerOutcome`
modes           :class:`Mode`: ``applies(case)``, ``run(case, registry, observer, should_stop)``
                -> :class:`Result`; optional ``section`` (a :class:`Section`: its case block)
atmospheres     :class:`Atmosphere`; ephemerides :class:`Ephemeris`
exporters       :class:`Exporter`: ``export(result, case, path)``
sections        a :class:`Section` (or a tuple): a case block without a mode of its own
quantities      a tuple of :class:`QuantityDecl`
==============  ===============================================================

A physics plugin contributes *numba kernels* (module-level ``@njit`` functions) and
declarations of the data they need. The engine composes the kernels of a case's
formulation, force terms, control law, propulsion, services and events into one
generated right-hand side per structure (:mod:`workbench.dynamics.codegen`), compiled
once and cached on disk; built-in and third-party plugins take exactly the same path.

Kernel argument conventions (all SI; ``y`` is the Cartesian state block of
:mod:`workbench.kernels.layout`, ``p`` the parameter vector, ``o`` the offset of the
plugin's own parameter block in it, ``d`` the integer discrete state and ``od`` the
offset of the plugin's discrete block):

force term (:class:`ForceKernels`)
    ``acceleration(t, y, u, p, o, d, od, *services) -> (ax, ay, az)``, with ``u`` the unit
    thrust direction as a 3-tuple (zeros while the engine is off) and ``services`` the
    tuples of the services the term asks for (an atmosphere state, ...). Optional:
    ``jacobian(t, y, u, p, o, d, od, *services, J)`` adding da/dz to ``J[0:3, 0:10]``
    for z = (R, V, m, u); ``hessian(t, y, u, lam, p, o, d, od, *services, H)`` adding
    d2(lam . a)/dz2 to ``H[0:10, 0:10]`` (the second-derivative terms the variational
    equations of the adjoints need); ``vjp(t, y, u, lam, p, o, d, od, *services)`` ->
    the 7-tuple d(lam . a)/d(R, V, m), a fast path for the adjoint equations;
    ``time_partial(t, y, u, lam, p, o, d, od)`` -> the 6-tuple d a/d epoch and
    d[(da/dR)^T lam]/d epoch of a term that reads an ephemeris at epoch + t (without it the
    epoch is not an integrated unknown); ``mass_rate(t, y, p, o, d, od)`` -> kg/s added to
    the mass rate, for a term that burns its own propellant (a function of t alone). A missing Jacobian or Hessian is replaced by
    compiled central differences (with a notice).
control law (:class:`ControlKernels`)
    ``direction(t, y, p, o, d, od) -> (ux, uy, uz)`` and optionally
    ``direction_jacobian(t, y, p, o, d, od, U)`` adding du/d(R, V, Lambda) to ``U[0:3, 0:9]``.
    The engine is on or off by a slot of ``d`` (``engine_slot``), always on, or throttled:
    ``throttle(t, y, p, o, d, od, h) -> (eps, deps_dh)`` with ``h`` the switching value
    ``(f Lambda.u + lambda_m mdot) / |mdot0|`` (kappa of eq. (47) at constant flow); the
    variational equations then carry ``d eps = deps_dh dh``.
propulsion (:class:`PropulsionKernels`)
    ``thrust(t, y, p, o, d, od) -> (f, mdot)``: thrust acceleration F/m (m/s^2) and flow
    rate (kg/s, <= 0) at full throttle; optionally ``jacobian(..., G)`` adding their
    gradients over q = (R, V, m, c, mdot0) to ``G[0:2, 0:9]``,
    ``hessian(..., wf, wm, H)`` adding ``wf d2f/dq2 + wm d2mdot/dq2`` to ``H[0:9, 0:9]``
    and ``vjp(..., wf, wm)`` -> the 9-tuple ``wf df/dq + wm dmdot/dq`` (the adjoint
    equations' fast path).
service (:class:`ServiceKernels`)
    ``evaluate(t, y, p, o) -> tuple`` computed once per right-hand-side evaluation and
    handed to every term that names the service (e.g. ``atmosphere``).
event (:class:`EventDecl`)
    ``function(t, y, p, o, d, od, i, *services) -> g``, ``action(t, y, p, o, d, od, i) -> flag``
    changing ``d`` (return 1 to end the segment), optional
    ``gradient(t, y, p, o, d, od, i, *services, g)`` writing dg/dy into ``g[0:NY]`` and, for
    an event that depends on t explicitly, dg/dt into ``g[NY]`` (left 0 otherwise).
quantity (:class:`QuantityDecl`)
    ``value(t, y, c, p, o, d, od, *services) -> float`` and optional ``gradient(..., g)``
    (dq/dy over the state block at fixed ``c``), with ``c`` the stage's summary at the
    point (layout ``C_*``: thrust direction, thrust and flow, thrust and surface
    accelerations).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, ClassVar, Mapping, Sequence

from .kernels.jit import njit  # deferred: numba loads when the first flight needs a kernel
from .kernels.layout import (C_F, C_MDOT, C_SURFACE, C_THRUST, C_U, N_C, D_HEADER, D_REVS, EV_COUNTER, EV_RECORD, EV_STOP, EV_SWITCH, IC, ILC, ILM,
                             ILR, ILV, IM, IMD, IR, IV, NQ, NY, NZ, P_HEADER, P_MU, P_OMEGA, P_RADIUS, Z_U)
from .options import Option
from .protocols import (Atmosphere, DynamicsPlugin, Ephemeris, Exporter, Formulation, Integrator, Mode, Optimizer,
                        Solver, contract_problems)
from .registry import API_VERSION
from .units import from_si, parse_value, to_si

# loaded on first use (they import the engine or the case loader, which import this module)
_LAZY = {
    "Key": "workbench.case.schema", "Section": "workbench.case.schema",
    "SolverOutcome": "workbench.runners.level1", "OptimizerOutcome": "workbench.runners.level2",
    "Result": "workbench.runners.result", "RunRecord": "workbench.runners.result",
    "SweepPoint": "workbench.runners.result", "SweepNote": "workbench.runners.result",
    "PluginError": "workbench.errors", "CaseError": "workbench.errors", "WorkbenchError": "workbench.errors",
}


if TYPE_CHECKING:  # the names loaded on first use, for linters and type checkers
    from .case.schema import Key, Section
    from .errors import CaseError, PluginError, WorkbenchError
    from .runners.level1 import SolverOutcome
    from .runners.level2 import OptimizerOutcome
    from .runners.result import Result, RunRecord, SweepNote, SweepPoint


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'workbench.plugin' has no attribute {name!r}")
    import importlib

    return getattr(importlib.import_module(module), name)


def run_structure(case, registry=None, observer=None, should_stop=None):
    """Run the case's own problem (its sweep, level 2, level 1 or one trajectory: the
    built-in mode of :attr:`Case.structure`): an analysis mode's first step when it
    analyses the solution of the case it is given."""
    from .registry import default_registry

    registry = registry or default_registry()
    return registry.get("modes", case.structure)().run(case, registry, observer, should_stop)


__all__ = [
    "API_VERSION", "Key", "Section", "Atmosphere", "DynamicsPlugin", "Ephemeris", "Exporter", "Formulation",
    "Integrator", "Mode", "Optimizer", "Solver", "contract_problems", "SolverOutcome", "OptimizerOutcome", "Result",
    "RunRecord", "SweepPoint", "SweepNote", "PluginError", "CaseError", "WorkbenchError", "run_structure",
    "parse_value", "to_si", "from_si",
    "kernel", "Option", "ForceKernels", "ControlKernels", "PropulsionKernels", "ServiceKernels", "EventDecl",
    "QuantityDecl", "Contribution", "ForceTerm", "StageContext",
    "IR", "IV", "IM", "ILV", "ILR", "ILM", "IC", "IMD", "ILC", "NY", "NZ", "Z_U", "NQ",
    "P_MU", "P_RADIUS", "P_OMEGA", "P_HEADER", "D_REVS", "D_HEADER",
    "EV_SWITCH", "EV_RECORD", "EV_STOP", "EV_COUNTER", "C_U", "C_F", "C_MDOT", "C_THRUST", "C_SURFACE", "N_C",
]

#: what a term's acceleration may depend on, for the sparsity of the generated products
DEPENDS = ("r", "v", "m", "u", "t")


def kernel(fn=None, **options):
    """``@kernel``: numba's ``njit`` with the disk cache and IEEE arithmetic (a division by
    zero gives inf or NaN, which the integrators report as a failed step, instead of
    raising inside compiled code)."""
    def wrap(f):
        return njit(cache=True, error_model="numpy", **options)(f)
    return wrap(fn) if fn is not None else wrap


@dataclass(frozen=True)
class ForceKernels:
    acceleration: Callable
    jacobian: Callable | None = None
    hessian: Callable | None = None
    vjp: Callable | None = None
    depends: tuple[str, ...] = ("r",)
    services: tuple[str, ...] = ()
    # (t, y, u, lam, p, o, d, od) -> 6-tuple: d a/d epoch and d[(da/dR)^T lam]/d epoch, for a
    # term that reads the planets at epoch + t (the epoch's sensitivity column)
    time_partial: Callable | None = None
    # (t, y, p, o, d, od) -> kg/s added to m' (<= 0): a term that burns its own propellant (a
    # thrust table); a function of t alone (its state derivatives are taken as zero)
    mass_rate: Callable | None = None


@dataclass(frozen=True)
class ControlKernels:
    direction: Callable
    direction_jacobian: Callable | None = None
    depends: tuple[str, ...] = ("lambda",)  # of r, v, lambda, t
    engine_slot: int | None = None  # local slot of d holding the engine flag (None: always on)
    costates: bool = False  # integrate the adjoint equations on this stage
    # a continuous throttle instead of the engine flag: (t, y, p, o, d, od, h) -> (eps, d eps/dh)
    throttle: Callable | None = None


@dataclass(frozen=True)
class PropulsionKernels:
    thrust: Callable
    jacobian: Callable | None = None
    hessian: Callable | None = None
    vjp: Callable | None = None  # (t, y, p, o, d, od, wf, wm) -> wf grad f + wm grad mdot over q
    depends: tuple[str, ...] = ("m",)  # of r, v, m, c, mdot0


@dataclass(frozen=True)
class ServiceKernels:
    evaluate: Callable
    size: int  # length of the tuple it returns


@dataclass(frozen=True)
class EventDecl:
    """An event a plugin owns. ``kind``: EV_SWITCH (the function is > 0 when the discrete
    state must change; located; the right-hand side jumps), EV_RECORD, EV_STOP (a zero
    crossing in ``direction``), EV_COUNTER (a crossing handled at the step end without
    location). ``tag`` groups events for reports (``engine-switch``, ``power-zone``, ...)."""

    name: str
    function: Callable
    kind: int = EV_SWITCH
    action: Callable | None = None
    gradient: Callable | None = None
    direction: int = 0
    index: int = 0  # the i handed to the kernels (one kernel can serve several events)
    enabled: bool = True
    tag: str = ""
    message: str = ""  # for stop events: why the segment ended
    services: tuple[str, ...] = ()
    # a stop event tagged "impulse": (t, y, k, p, o) changes the state y (and its k
    # sensitivity columns) in place where it stopped, then the stage goes on (an impulsive
    # burn: Delta-v and the rocket equation's mass)
    jump: Callable | None = None


@dataclass(frozen=True)
class QuantityDecl:
    """A trajectory quantity: a compiled value (and optional gradient) of the state.

    ``owner`` names the plugin whose blocks the kernels read, as (kind, name), e.g.
    ``("forces", "aerodynamics")``; None for functions of the state and header alone."""

    name: str
    value: Callable
    si_unit: str
    unit: str
    description: str
    gradient: Callable | None = None
    owner: tuple[str, str] | None = None
    services: tuple[str, ...] = ()
    nbody: str = ""
    scale: float = 1.0
    path_angle: bool = False
    aliases: tuple[str, ...] = ()


@dataclass
class StageContext:
    """What a plugin may look at when it contributes to a stage's dynamics."""

    case: Any
    stage: Any  # the StageSpec, None for case-level contributions
    services: Mapping[str, "Contribution"] = field(default_factory=dict)
    ephemeris: Any = None  # the case's ephemeris plugin instance (model.ephemeris), if it has one


@dataclass
class Contribution:
    """One plugin instance's part of a stage's dynamics.

    The structural fields (kernels, sizes, events, flags) key the generated module;
    ``pack`` gives the parameter block per flight from the inputs (SI, by quantity name)
    and the state where the stage starts."""

    role: str  # force | control | propulsion | service
    name: str
    kernels: Any
    size: int = 0
    pack: Callable[[Mapping[str, float], Any], Sequence[float]] = lambda inputs, y0: ()
    discrete: tuple[int, ...] = ()  # initial values of its discrete block
    events: tuple[EventDecl, ...] = ()
    initialize: Callable | None = None  # (t, y, p, o, d, od) at the start of the stage
    nbody_adjoint: bool = False  # kept in NBODY's reduced adjoint equations (l. 462)
    flags: tuple = ()
    header: Callable[[Mapping[str, float]], Mapping[str, float]] | None = None  # mu, radius, omega
    services: Mapping[str, "Contribution"] = field(default_factory=dict)
    label: str = ""  # the addressable prefix of its options, e.g. "forces.oblate-earth"
    # variable-length data per flight (an ephemeris window, a table): appended after p's fixed
    # part, its offset written into the block's first slot p[o] (the kernels read int(p[o]))
    tail: Callable[[Mapping[str, float], Any], Sequence[float]] | None = None
    category: str = "gravity"  # force terms: gravity | thrust | surface (for the summary c)
    pack_uses_state: bool = False  # pack reads the stage's entry state (not only the inputs)


class ForceTerm:
    """Base class of force plugins: options as class data, one :class:`ForceKernels`.

    Subclasses set ``description``, ``options``, ``kernels`` and implement
    :meth:`parameters` (the block from the option values, SI); optionally ``discrete``,
    :meth:`events`, ``initialize``, ``services`` (service name -> plugin kind and option
    naming the instance) and ``nbody_adjoint``. Every float option is addressable as the
    input quantity ``forces.<name>.<option>`` (``forces.<name>[k].<option>`` for the k-th
    of several instances): level 1 and 2, sweeps and dispersions can vary it.
    """

    description: ClassVar[str] = ""
    options: ClassVar[tuple[Option, ...]] = ()
    kernels: ClassVar[ForceKernels]
    discrete: ClassVar[tuple[int, ...]] = ()
    nbody_adjoint: ClassVar[bool] = False
    category: ClassVar[str] = "gravity"  # or "surface" (drag, lift, radiation pressure), "thrust"
    initialize: ClassVar[Callable | None] = None

    def __init__(self, **options):
        known = {o.name: o for o in self.options}
        for o in self.options:
            setattr(self, o.name, options.get(o.name, o.default))
        unknown = set(options) - set(known)
        if unknown:
            raise TypeError(f"unknown options {sorted(unknown)}")

    def option_values(self, inputs: Mapping[str, float], label: str) -> dict:
        """Option values with the addressable inputs ``<label>.<option>`` applied."""
        keys = self.__dict__.get("_keys")
        if keys is None or keys[0] != label:  # the input names, built once (a flight asks each time)
            keys = self._keys = (label, tuple((o.name, f"{label}.{o.name}" if o.type is float else None)
                                              for o in self.options))
        out = {}
        for name, key in keys[1]:
            v = getattr(self, name)
            out[name] = inputs.get(key, v) if key is not None else v
        return out

    def parameters(self, values: Mapping[str, Any]) -> Sequence[float]:
        return ()

    def events(self) -> tuple[EventDecl, ...]:
        return ()

    def header(self, values: Mapping[str, Any]) -> Mapping[str, float] | None:
        """Central-body constants (``mu``, ``radius``, ``omega``) this term defines."""
        return None

    def service_uses(self) -> Mapping[str, tuple[str, str]]:
        """Services the kernels take, name -> (plugin kind, plugin name)."""
        return {}

    def contribute(self, ctx: StageContext, label: str) -> Contribution:
        size = len(self.parameters(self.option_values({}, label)))
        return Contribution(
            role="force", name=type(self).__name__, kernels=self.kernels, size=size,
            pack=lambda inputs, y0: self.parameters(self.option_values(inputs, label)),
            # from the class: a numba dispatcher read through an instance binds as a method
            discrete=tuple(self.discrete), events=self.events(), initialize=type(self).initialize,
            nbody_adjoint=self.nbody_adjoint,
            header=(lambda inputs: self.header(self.option_values(inputs, label))),
            services={name: ctx.services[name] for name in (self.kernels.services if self.kernels else ())},
            label=label, category=self.category)
