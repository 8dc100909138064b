"""A queued or running run of a case, and its execution in a worker thread.

Headless (no Textual): :func:`execute` calls the same runner API as ``workbench run``
(``run(case, registry, observer, should_stop)``) and turns every failure into a message,
so the UI never shows a traceback. Cancel is the runner's ``should_stop`` callback: the
best trajectory so far comes back in the result, as with Ctrl-C in the CLI.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..case.model import Case
from ..errors import WorkbenchError


# set once any run of this process has reported its first trajectory: the kernels are
# compiled (or loaded from numba's cache) by then
FIRST_RECORD = threading.Event()


@dataclass(frozen=True)
class Progress:
    fraction: float | None  # 0 .. 1, None when no total is known (an indeterminate bar)
    text: str


def _sweep_progress(sweep, points) -> Progress:
    """Points solved of points asked (manual), l_s of eq. (135) (multidimensional), or the
    way from the first to the last asked value of the swept quantity (automatic)."""
    last = points[-1]
    if sweep.scheme == "multidimensional" and last.homotopy is not None:
        return Progress(min(1.0, max(0.0, last.homotopy)), f"l_s {last.homotopy:.3g} of 1")
    if sweep.scheme == "manual":
        total = len(sweep.values)
        return Progress(min(1.0, len(points) / total) if total else None, f"points {len(points)} / {total}")
    q = sweep.quantities[0] if sweep.quantities else None
    if q and q in points[0].parameters and q in last.parameters and sweep.values:
        s0, s, end = points[0].parameters[q], last.parameters[q], sweep.values[-1][0]
        frac = (s - s0) / (end - s0) if end != s0 else 1.0
        return Progress(min(1.0, max(0.0, frac)), f"points {len(points)}, {q} {s:.6g} of {end:.6g} (SI)")
    return Progress(None, f"points {len(points)}")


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

    def progress(self) -> "Progress":
        """How far the run is, in what is known of it (never trajectories against MAXNUM,
        which a converging run stays far below): done when it ended; before the first
        one-line record, the kernels are loading or compiling; then points solved of
        points asked (sweeps, grids), the homotopy parameter l_s of a multidimensional
        sweep, level-2 evaluations (no total is known), or the level-1 error tau on a log
        scale from the first trajectory's to the tolerance."""
        if self.done:
            return Progress(1.0, "done" if self.status in ("converged", "completed") else self.status)
        if self.status == "queued":
            return Progress(0.0, "queued")
        if not self.records and not self.points:
            first = not FIRST_RECORD.is_set()
            return Progress(None, "compiling kernels (first run)" if first else "starting")
        sweep = self.case.sweep
        counted = [p.progress for p in self.points if getattr(p, "progress", None)]
        if counted:
            done, total = counted[-1]
            return Progress(done / total if total else None, f"points {done} / {total}")
        if self.case.mode == "level2":
            n = sum(1 for p in self.points if getattr(p, "kind", "") == "level2")
            return Progress(None, f"level-2 evaluations {n}")
        if sweep is not None and self.points:
            return _sweep_progress(sweep, self.points)
        if self.case.level1 is not None and self.records:
            tau0, tau, tol = self.records[0].error, self.records[-1].error, self.case.level1.tolerance
            frac = None
            if tau0 > tol > 0 and tau > 0 and math.isfinite(tau0) and math.isfinite(tau):
                frac = min(1.0, max(0.0, math.log(tau0 / tau) / math.log(tau0 / tol)))
            return Progress(frac, f"error tau {tau:.3g} (tolerance {tol:.3g})")
        return Progress(None, f"trajectories {self.trajectories}")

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
    from ..runners.result import RunRecord  # with the engine: loaded by the first run

    job.status, job.started = "running", time.perf_counter()

    def observer(item):
        # the runners report one-line records, and for sweeps and level 2 also solved
        # points and notes; sort by shape so a new kind of item cannot break a run
        if isinstance(item, RunRecord):
            FIRST_RECORD.set()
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
