"""Runners: trajectory, level 1 (and, later, level 2, sweeps and mission modes).

``run(case, registry, observer, should_stop) -> Result``. Failure to converge is a
result, not an exception; bad input is an exception with a clear message.
"""

from .result import Result, RunRecord
from .run import run

__all__ = ["Result", "RunRecord", "run"]
