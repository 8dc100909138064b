"""The contract between the engine and integrator plugins.

An integrator advances a :class:`Segment` (a stage, or its part up to a stop event) in
place: it calls the stage's generated functions (``segment.dynamics.module``: ``rhs``,
``event``, ``apply``, ``event_gradient``) and writes accepted points to the
:class:`RecordBuffer`; it returns a status of :mod:`workbench.kernels.layout` (DONE,
EVENT, MAX_STEPS, FAILED). The counters carry steps, cutbacks and right-hand-side
evaluations across the segments of one flight. :func:`result` gives a segment's records
the shape of scipy's ``solve_ivp`` result.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..kernels import layout as L
from ..kernels.events import empty_records, no_event_gradient
from ..kernels.signatures import addresses


class RecordBuffer:
    """Preallocated arrays for the accepted points of a flight (reused between flights)."""

    def __init__(self, capacity: int = 20000, nd: int = 32):
        self.t, self.y, self.d, self.i, self.h = empty_records(capacity, nd)
        self.counters = np.zeros(L.N_COUNTERS, dtype=np.int64)
        self.floats = np.zeros(L.N_FLOATS)

    def ensure(self, nd: int) -> None:
        if self.d.shape[1] < nd:
            self.__init__(self.t.shape[0], nd)

    def reset(self) -> None:
        self.counters[:] = 0
        self.floats[:] = 0.0

    @property
    def n(self) -> int:
        return int(self.counters[L.C_NREC])


@dataclass
class Segment:
    dynamics: object  # workbench.dynamics.compose.StageDynamics
    y: np.ndarray  # state block and sensitivity columns (modified in place)
    t: float
    t_end: float
    p: np.ndarray  # read-only during the flight
    d: np.ndarray  # int64 discrete state (modified by event actions)
    k: int  # sensitivity columns
    records: RecordBuffer
    print_dt: float = 0.0
    t_print: float = 0.0
    max_steps: int = 100000
    work: np.ndarray = field(default=None)
    groups: tuple | None = None  # (grp_start, grp_len) of the error test, if not the dynamics' own

    def __post_init__(self):
        if self.work is None:
            self.work = self.dynamics.work

    @property
    def h(self) -> float:
        return float(self.records.floats[L.F_H])

    @h.setter
    def h(self, value: float):
        self.records.floats[L.F_H] = value

    def args(self):
        """The leading arguments every compiled integrator takes: the variational right-hand
        side and the event gradient only when the segment carries sensitivity columns."""
        dyn = self.dynamics
        m = dyn.module
        if self.k:
            rhs, grad = m.compiled("rhs_var"), m.compiled("event_gradient")
        else:
            rhs, grad = m.compiled("rhs"), no_event_gradient
        gs, gl = self.groups if self.groups is not None else (dyn.grp_start, dyn.grp_len)
        return (addresses(rhs, m.compiled("event"), m.compiled("apply"), grad), dyn.ev_kind, dyn.ev_dir, dyn.ev_enable,
                self.y, self.t, self.t_end, self.p, self.d, self.k, self.work, gs, gl)

    def buffers(self):
        r = self.records
        return (r.t, r.y, r.d, r.i, r.h, r.counters, r.floats)


@dataclass
class IntegrationResult:
    """A segment's outcome in the shape of scipy's ``solve_ivp`` result."""

    status: int  # 0: reached the end, 1: a stop event, -1: failed
    message: str
    t: np.ndarray  # (n,)
    y: np.ndarray  # (NY, n)
    t_events: list  # per event of the stage, the times it was located
    y_events: list  # and the states there
    nfev: int
    nsteps: int
    ncuts: int
    d: np.ndarray  # (n, nd) discrete state per record
    kind: np.ndarray  # (n,) record kinds (layout.REC_*)
    success: bool = True


STATUS_TEXT = {L.DONE: "the end of the interval was reached", L.EVENT: "a stop event occurred",
               L.MAX_STEPS: "step limit reached",
               L.FAILED: "integration failed (non-finite state or vanishing step)"}


def result(status: int, seg: Segment, first: int = 0) -> IntegrationResult:
    """The records from ``first`` on as a solve_ivp-shaped result."""
    r = seg.records
    n = r.n
    nev = len(seg.dynamics.ev_kind)
    kinds = r.i[first:n, L.RI_KIND]
    evs = r.i[first:n, L.RI_EVENT]
    t_events = [r.t[first:n][(kinds == L.REC_EVENT) & (evs == j)].copy() for j in range(nev)]
    y_events = [r.y[first:n][(kinds == L.REC_EVENT) & (evs == j)].copy() for j in range(nev)]
    code = 0 if status == L.DONE else 1 if status == L.EVENT else -1
    return IntegrationResult(code, STATUS_TEXT[status], r.t[first:n].copy(), r.y[first:n].T.copy(), t_events,
                             y_events, int(r.counters[L.C_FEV]), int(r.counters[L.C_STEPS]),
                             int(r.counters[L.C_CUTS]), r.d[first:n, :seg.dynamics.n_d].copy(), kinds.copy(),
                             success=code >= 0)
