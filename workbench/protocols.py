"""The plugin interfaces: one small ``typing.Protocol`` per kind.

Every plugin class carries ``name``, ``description`` and ``options`` (a tuple of
:class:`workbench.options.Option`) as class data, and is built with its validated options
as keyword arguments.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable, ClassVar, Protocol, runtime_checkable

if TYPE_CHECKING:  # annotations only: numpy loads with the first flight, not with the plugin list
    import numpy as np

from .options import Option


@runtime_checkable
class DynamicsPlugin(Protocol):
    """A force term, control law, propulsion model or service (atmosphere):
    its part of a stage's dynamics as compiled kernels and data.

    ``contribute(ctx, label)`` returns a :class:`workbench.plugin.Contribution`: the
    kernels (:class:`~workbench.plugin.ForceKernels`, ``ControlKernels``,
    ``PropulsionKernels``, ``ServiceKernels``), the size of its parameter block and
    ``pack(inputs, y0)`` filling it per flight, its discrete state, events and
    quantities. The engine composes the contributions of a stage into one generated
    right-hand side (:mod:`workbench.dynamics.codegen`); built-in plugins take the same
    path. Force terms subclass :class:`workbench.plugin.ForceTerm`, which implements
    ``contribute`` from class data.
    """

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]

    def contribute(self, ctx, label: str): ...


@runtime_checkable
class Integrator(Protocol):
    """Advances a :class:`workbench.engine.segment.Segment` in place; returns a status
    code (:mod:`workbench.kernels.layout`). ``segment.args()`` is what every compiled
    integrator takes first: the stage's generated functions as one array of addresses,
    the state, parameters, discrete state and the event tables; the integrator knows no
    physics (see :mod:`workbench.kernels.erk` for the pattern)."""

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]

    def integrate(self, segment) -> int: ...


@runtime_checkable
class Solver(Protocol):
    """Solves a level-1 boundary-value problem.

    ``solve(problem, x0)`` drives ``problem.evaluate(x, partials)`` (which returns an
    evaluation with ``y``, ``G``, ``tau``) and returns a
    :class:`workbench.runners.level1.SolverOutcome`. It must stop when
    ``problem.should_stop()`` is true or ``problem.budget_left()`` is 0.
    """

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]

    def solve(self, problem, x0: np.ndarray): ...


@runtime_checkable
class Atmosphere(DynamicsPlugin, Protocol):
    """An atmosphere model for the ``aerodynamics`` force: a service whose kernel
    (``ServiceKernels(evaluate, 8)``) gives (T, p, rho, a) and their altitude derivatives
    once per right-hand-side evaluation, and ``state(altitude)`` giving ``(T, p, rho, a)``
    in K, Pa, kg/m^3, m/s for an altitude in m (scalar or array), for reports and checks.
    """

    def state(self, altitude): ...


@runtime_checkable
class Optimizer(Protocol):
    """Optimizes a level-2 criterion (TN D-7543, l. 1139-1181).

    ``optimize(l2)`` drives a :class:`workbench.runners.level2.Level2Problem`:
    ``l2.evaluate(z)`` (a level-2 evaluation with ``value`` = Gamma and ``score``, the form
    to minimize, or None where level 1 does not converge) or ``l2.score(z)``, with
    ``l2.z0()``, ``l2.initial_steps()`` (PERT2), ``l2.lower``/``l2.upper`` (bounds),
    ``l2.scales`` and ``l2.tolerance`` (|TOL2|), and returns a
    :class:`workbench.runners.level2.OptimizerOutcome`. MAXNUM and cancellation end it by
    exceptions the runner handles.
    """

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]

    def optimize(self, l2): ...


@runtime_checkable
class Mode(Protocol):
    """An analysis mode (a runner): trajectory, level 1, level 2, sweeps, later missions.

    The observer receives :class:`workbench.runners.result.RunRecord` (one-line records) and,
    from level 2 and sweeps, :class:`~workbench.runners.result.SweepPoint` (a solution: its
    YIELDS line) and :class:`~workbench.runners.result.SweepNote` (a line of text)."""

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]

    def applies(self, case) -> bool: ...

    def run(self, case, registry, observer: Callable | None = None,
            should_stop: Callable[[], bool] | None = None): ...


@runtime_checkable
class Formulation(Protocol):
    """The equations of motion: ``emit_rates(emit, indent, ref=None)`` writes the state rates
    into the generated right-hand side from the composed acceleration ``ax, ay, az`` and
    ``eps * mdot`` (``emit(code, indent)`` adds lines). ``cartesian`` says whether the state
    block is Cartesian (else the engine hands the force kernels a Cartesian copy, and
    ``ref`` names it); ``error_groups`` are the (start, length) vectors of the state block
    whose relative errors the step control measures.

    Optional members (the built-in ``orbit-elements``, ``encke``, ``elements``,
    ``method-table`` and ``averaged`` use them):

    * ``parameters()``: values of the formulation's block of ``p``; the generated right-hand
      side of a non-Cartesian formulation names its offset ``fo``.
    * non-Cartesian (``cartesian = False``): ``kernels.to_cartesian(t, ye, y, p, o, d)``
      writes the Cartesian copy y of the integration state ye; the engine calls
      ``enter(t, y, p, d)`` at a segment start (Cartesian y to the formulation's variables,
      in place), ``leave(t, y, p, d)`` before stage ends and origin shifts, and
      ``records_to_cartesian(t, Y, D, mu)`` on the flight's records (mu per record).
    * a state reset in flight (Encke's rectification, the method table's switches):
      ``reset_event_name`` declares one event of kind switch, located where
      ``kernels.reset_event(t, ye, y, p, o, d)`` turns positive; its compiled action
      ``kernels.reset(t, ye, y, p, o, d)`` rewrites ye (and d) in place and returns 0 to go
      on, or 1 to end the integrator's segment, which the engine restarts with
      ``groups_for(d)`` (the error test's groups, None for the structure's).
    * ``fly(model, inputs, sens) -> Flight``: a formulation that is no right-hand side the
      integrators can step (averaging) flies the stage itself."""

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]
    cartesian: ClassVar[bool]
    error_groups: ClassVar[tuple]

    def emit_rates(self, emit, indent: int, ref=None) -> None: ...


@runtime_checkable
class Ephemeris(Protocol):
    """Positions of solar-system bodies for EPHEM starts, moving targets and the n-body force:
    ``bodies`` (the names it knows) and ``body_data(body, t_start, t_end)``, the packed data
    its compiled evaluator reads for the flight's window (see :mod:`workbench.ephemerides`)."""

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]
    bodies: ClassVar[tuple[str, ...]]

    def body_data(self, body: str, t_start: float, t_end: float): ...


@runtime_checkable
class Exporter(Protocol):
    """Writes a run's result to a file in some format (a case names it in ``output.export``).

    ``suffix`` is the file's usual ending; ``export(result, case, path)`` writes ``path``
    from the :class:`workbench.runners.result.Result` (its ``final_flight`` holds the
    records of the trajectory) and the case it ran."""

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]
    suffix: ClassVar[str]

    def export(self, result, case, path) -> None: ...


#: the protocol of each registry kind (``sections`` holds declarations, not classes)
BY_KIND = {"forces": DynamicsPlugin, "controls": DynamicsPlugin, "propulsion": DynamicsPlugin,
           "formulations": Formulation, "integrators": Integrator, "solvers": Solver, "optimizers": Optimizer,
           "modes": Mode, "atmospheres": Atmosphere, "ephemerides": Ephemeris, "exporters": Exporter}


def contract_problems(kind: str, obj) -> list[str]:
    """What keeps ``obj`` from being a plugin of ``kind``: missing class data, missing methods,
    methods that cannot take the protocol's arguments (empty when it conforms)."""
    import inspect

    if kind == "sections":
        from .case.schema import Section

        items = obj if isinstance(obj, (tuple, list)) else (obj,)
        return [f"expected a workbench.plugin.Section (or a tuple of them), got {type(x).__name__}"
                for x in items if not isinstance(x, Section)]
    proto = BY_KIND.get(kind)
    if proto is None:
        return []
    if not isinstance(obj, type):
        return [f"expected a class, got {type(obj).__name__}"]
    out = []
    for name in {n for base in proto.__mro__ for n in getattr(base, "__annotations__", {})}:
        if not hasattr(obj, name):
            out.append(f"missing class attribute {name!r}")
    options = getattr(obj, "options", ())
    if not isinstance(options, (tuple, list)) or not all(isinstance(o, Option) for o in options):
        out.append("options must be a tuple of workbench.plugin.Option")
    for base in reversed(proto.__mro__):
        for name, member in vars(base).items():
            if name.startswith("_") or not callable(member) or base in (Protocol, object):
                continue
            if name in ("description", "options"):
                continue
            impl = getattr(obj, name, None)
            if impl is None or not callable(impl):
                out.append(f"missing method {name}{inspect.signature(member)}")
                continue
            wanted = [p for p in inspect.signature(member).parameters.values()
                      if p.name != "self" and p.default is inspect.Parameter.empty]
            try:
                inspect.signature(impl).bind(*([None] * (len(wanted) + 1)))  # self and the protocol's arguments
            except TypeError:
                out.append(f"{name}{inspect.signature(impl)} cannot take the protocol's arguments "
                           f"{name}{inspect.signature(member)}")
            except ValueError:  # a compiled callable without a signature: taken as it is
                pass
    return out
