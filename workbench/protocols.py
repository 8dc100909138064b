"""The plugin interfaces: one small ``typing.Protocol`` per kind.

Every plugin class carries ``name``, ``description`` and ``options`` (a tuple of
:class:`workbench.options.Option`) as class data, and is built with its validated options
as keyword arguments.
"""

from __future__ import annotations

from typing import Callable, ClassVar, Protocol, runtime_checkable

import numpy as np

from .options import Option


@runtime_checkable
class DynamicsPlugin(Protocol):
    """A force term, control law, propulsion model, formulation or service (atmosphere):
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
