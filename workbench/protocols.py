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
class Mode(Protocol):
    """An analysis mode (a runner): trajectory, level 1, later level 2, sweeps, missions."""

    description: ClassVar[str]
    options: ClassVar[tuple[Option, ...]]

    def applies(self, case) -> bool: ...

    def run(self, case, registry, observer: Callable | None = None,
            should_stop: Callable[[], bool] | None = None): ...
