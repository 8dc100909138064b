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
class ForceModel(Protocol):
    """A force model contributes terms to the compiled equations of motion.

    ``configure`` writes the model's constants into the stage parameter vector
    (:mod:`workbench.kernels.layout`), which switches the corresponding compiled terms on.
    """

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]

    def configure(self, p: np.ndarray) -> None: ...


@runtime_checkable
class Integrator(Protocol):
    """Advances a :class:`workbench.engine.segment.Segment` in place; returns a status
    code (DONE, EVENT, MAX_STEPS, FAILED of :mod:`workbench.kernels.rk4_nbody`)."""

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
class Atmosphere(Protocol):
    """An atmosphere model for the ``aerodynamics`` force.

    ``kernel`` is the model code the compiled right-hand side understands
    (:data:`workbench.kernels.earth_forces.ATM_US1962`, ...): a new model is a kernel change,
    like a new force term. ``state(altitude)`` gives ``(T, p, rho, a)`` in K, Pa, kg/m^3,
    m/s for an altitude in m (scalar or array), for reports and checks.
    """

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]
    kernel: ClassVar[int]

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
