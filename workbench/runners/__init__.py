"""Runners: trajectory, level 1, level 2, sweeps and grids (and, later, mission modes).

``run(case, registry, observer, should_stop) -> Result``. Failure to converge is a
result, not an exception; bad input is an exception with a clear message. The observer
receives :class:`RunRecord` (the one-line summary) and, from level 2 and sweeps,
:class:`SweepPoint` (each solution, its YIELDS line) and :class:`SweepNote` (text).
"""

from .result import Result, RunRecord, SweepNote, SweepPoint
from .run import run

__all__ = ["Result", "RunRecord", "SweepNote", "SweepPoint", "run"]
