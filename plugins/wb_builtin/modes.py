"""Built-in analysis modes (runners)."""

from __future__ import annotations

from workbench.runners.level1 import run_level1
from workbench.runners.run import run_trajectory


class TrajectoryMode:
    description = "one trajectory with the case's inputs (no boundary-value problem)"
    options = ()

    def applies(self, case):
        return case.mode == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        return run_trajectory(case, registry, observer, should_stop)


class Level1Mode:
    description = "level-1 boundary-value problem: vary inputs to match end conditions"
    options = ()

    def applies(self, case):
        return case.mode == "level1"

    def run(self, case, registry, observer=None, should_stop=None):
        return run_level1(case, registry, observer, should_stop)
