"""Built-in analysis modes (runners)."""

from __future__ import annotations


# the runners (and the engine and kernels under them) load when a run needs them, not
# when the loader reads this plugin's options: `workbench validate` stays quick
def run_level1(*args, **kw):
    from workbench.runners.level1 import run_level1 as real

    return real(*args, **kw)


def run_level2(*args, **kw):
    from workbench.runners.level2 import run_level2 as real

    return real(*args, **kw)


def run_trajectory(*args, **kw):
    from workbench.runners.run import run_trajectory as real

    return real(*args, **kw)


def run_sweep(*args, **kw):
    from workbench.runners.sweep import run_sweep as real

    return real(*args, **kw)


class TrajectoryMode:
    description = "one trajectory with the case's inputs (no boundary-value problem)"
    options = ()

    def applies(self, case):
        return case.structure == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        return run_trajectory(case, registry, observer, should_stop)


class Level1Mode:
    description = "level-1 boundary-value problem: vary inputs to match end conditions"
    options = ()

    def applies(self, case):
        return case.structure == "level1"

    def run(self, case, registry, observer=None, should_stop=None):
        return run_level1(case, registry, observer, should_stop)


class Level2Mode:
    description = "level-2 optimization: extremize a criterion over parameters, level 1 re-solved at each"
    options = ()

    def applies(self, case):
        return case.structure == "level2"

    def run(self, case, registry, observer=None, should_stop=None):
        return run_level2(case, registry, observer, should_stop)


class SweepMode:
    description = "sweeps (manual, automatic, multidimensional) and grids of level-1 or level-2 solutions"
    options = ()

    def applies(self, case):
        return case.structure == "sweep"

    def run(self, case, registry, observer=None, should_stop=None):
        return run_sweep(case, registry, observer, should_stop)
