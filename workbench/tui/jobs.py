"""A queued or running run of a case, and its execution in a worker thread.

Headless (no Textual): :func:`execute` calls the same runner API as ``workbench run``
(``run(case, registry, observer, should_stop)``) and turns every failure into a message,
so the UI never shows a traceback. Cancel is the runner's ``should_stop`` callback: the
best trajectory so far comes back in the result, as with Ctrl-C in the CLI.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..case.model import Case
from ..errors import WorkbenchError
from ..runners.result import RunRecord


@dataclass(eq=False)
class RunJob:
    id: int
    case: Case
    path: Path | None  # the case file (None for an unsaved case)
    text: str = ""  # the case text that was run
    status: str = "queued"  # queued, running, then the result's status, or failed
    records: list = field(default_factory=list)  # RunRecord: the one-line summary
    points: list = field(default_factory=list)  # sweep and level-2 solutions (SweepPoint)
    notes: list = field(default_factory=list)  # other observer items, as text
    result: object = None  # workbench.runners.Result
    error: str | None = None
    trajectories: int = 0
    started: float | None = None
    ended: float | None = None
    _stop: threading.Event = field(default_factory=threading.Event)

    @property
    def maxnum(self) -> int:
        return self.case.level1.maxnum if self.case.level1 else 1

    def progress(self) -> tuple[int, int, str]:
        """(done, total, what): points of a sweep when it says, else trajectories / MAXNUM."""
        counted = [p.progress for p in self.points if getattr(p, "progress", None)]
        if counted:
            return counted[-1][0], counted[-1][1], "points"
        return self.trajectories, self.maxnum, "trajectories"

    @property
    def tau(self) -> float | None:
        return self.records[-1].error if self.records else None

    @property
    def done(self) -> bool:
        return self.status not in ("queued", "running")

    @property
    def elapsed(self) -> float:
        if self.started is None:
            return 0.0
        return (self.ended or time.perf_counter()) - self.started

    def cancel(self) -> None:
        self._stop.set()
        if self.status == "queued":
            self.status = "cancelled"

    @property
    def cancel_requested(self) -> bool:
        return self._stop.is_set()

    def should_stop(self) -> bool:
        # The level-1 runner asks once before every trajectory it flies (finite-difference
        # perturbations included) and at the rare search steps that fly none, so the number
        # of questions is the live trajectory count, or a little above; the records' counts
        # and at the end the result's own count replace it.
        self.trajectories += 1
        return self._stop.is_set()


def execute(job: RunJob, runner: Callable, registry=None,
            on_record: Callable | None = None) -> RunJob:
    """Run the job's case in this thread; never raises."""
    job.status, job.started = "running", time.perf_counter()

    def observer(item):
        # the runners report one-line records, and for sweeps and level 2 also solved
        # points and notes; sort by shape so a new kind of item cannot break a run
        if isinstance(item, RunRecord):
            job.records.append(item)
            job.trajectories = max(job.trajectories, item.trajectories)  # exact at each record
        elif hasattr(item, "parameters"):
            job.points.append(item)
        else:
            job.notes.append(getattr(item, "text", str(item)))
        if on_record:
            on_record(job, item)

    try:
        result = runner(job.case, registry, observer, job.should_stop)
    except WorkbenchError as exc:
        job.status, job.error = "failed", str(exc)
    except Exception as exc:  # a bug in a plugin or the core: a message, not a traceback
        job.status, job.error = "failed", f"{type(exc).__name__}: {exc}"
    else:
        if job.cancel_requested and result.status not in ("converged", "completed"):
            result.status = "cancelled"  # as the CLI does after Ctrl-C
        job.result, job.status = result, result.status
        job.trajectories = result.trajectories
    job.ended = time.perf_counter()
    return job
